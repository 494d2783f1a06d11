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

TEST(JsonWriter, DoublesRoundTrip) {
  JsonWriter w;
  w.value(0.1);
  EXPECT_EQ(std::stod(w.str()), 0.1);
}

}  // namespace
}  // namespace aerobat::apps
