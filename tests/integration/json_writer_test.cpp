#include "aerobat/apps/json_writer.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace aerobat::apps {
namespace {

TEST(JsonWriter, NestedObjectsAndArrays) {
  JsonWriter w;
  w.beginObject().field("mission", "hallway").field("seed", 3).field("success", true);
  w.key("tasks").beginObject().key("sim").beginObject().field("cycles", 10ULL).endObject().endObject();
  w.key("list").beginArray().value(1.5).value(2).null().endArray();
  w.endObject();
  EXPECT_EQ(w.str(),
            R"({"mission":"hallway","seed":3,"success":true,"tasks":{"sim":{"cycles":10}},"list":[1.5,2,null]})");
}

TEST(JsonWriter, EscapesAndNonFinite) {
  JsonWriter w;
  w.beginObject().field("s", "a\"b\\c\n\x01").field("nan", std::nan("")).endObject();
  EXPECT_EQ(w.str(), R"({"s":"a\"b\\c\n\u0001","nan":null})");
}

TEST(JsonWriter, InvalidUtf8BecomesReplacementCharactersAndValidUtf8StaysAsIs) {
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(JsonWriter::quote("a\xff" "b"), "\"a" + fffd + "b\"");
  EXPECT_EQ(JsonWriter::quote("\xC3"), "\"" + fffd + "\"");                       // truncated sequence
  EXPECT_EQ(JsonWriter::quote("\xC0\xAF"), "\"" + fffd + fffd + "\"");            // overlong '/'
  EXPECT_EQ(JsonWriter::quote("\xED\xA0\x80"), "\"" + fffd + fffd + fffd + "\"");  // a surrogate
  EXPECT_EQ(JsonWriter::quote("h\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9B\xA9 \x7f"), "\"h\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9B\xA9 \x7f\"");
  EXPECT_EQ(JsonWriter::quote(std::string("a\0b\x1f", 4)), R"("a\u0000b\u001f")");
}

TEST(JsonWriter, DoublesRoundTrip) {
  JsonWriter w;
  w.value(0.1);
  EXPECT_EQ(std::stod(w.str()), 0.1);
}

}  // namespace
}  // namespace aerobat::apps
