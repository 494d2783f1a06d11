#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/text_escape.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace aerobat::apps {
namespace {

TEST(JsonText, NestedObjectsAndArraysKeepTheirKeyOrder) {
  Json j;
  j["mission"] = "hallway";
  j["seed"] = 3;
  j["success"] = true;
  j["tasks"]["sim"]["cycles"] = 10ULL;
  j["list"] = Json::array({1.5, 2, nullptr});
  EXPECT_EQ(
      jsonText(j),
      R"({"mission":"hallway","seed":3,"success":true,"tasks":{"sim":{"cycles":10}},"list":[1.5,2,null]})");
}

TEST(JsonText, EscapesAndNonFinite) {
  Json j;
  j["s"] = "a\"b\\c\n\x01";
  j["nan"] = std::nan("");
  j["inf"] = std::numeric_limits<double>::infinity();
  j["-inf"] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(jsonText(j), R"({"s":"a\"b\\c\n\u0001","nan":null,"inf":null,"-inf":null})");
}

std::string quoted(const std::string& s) {
  return jsonText(Json(s));
}

TEST(JsonText, InvalidUtf8BecomesReplacementCharactersAndValidUtf8StaysAsIs) {
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(quoted("a\xff"
                   "b"),
            "\"a" + fffd + "b\"");
  EXPECT_EQ(quoted("\xC3"), "\"" + fffd + "\"");                        // truncated sequence
  EXPECT_EQ(quoted("\xC0\xAF"), "\"" + fffd + fffd + "\"");             // overlong '/'
  EXPECT_EQ(quoted("\xED\xA0\x80"), "\"" + fffd + fffd + fffd + "\"");  // a surrogate
  EXPECT_EQ(quoted("h\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9B\xA9 \x7f"),
            "\"h\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9B\xA9 \x7f\"");
  EXPECT_EQ(quoted(std::string("a\0b\x1f", 4)), R"("a\u0000b\u001f")");
  // The same substitution as the SVG and CSV writers' (text_escape.hpp).
  for (const char* bad : {"\xF0\x9F\x9B", "x\xE2\x28\xA1y", "\xF8\x88\x80\x80\x80", "\x80\x80", "ok\xC3"}) {
    EXPECT_EQ(quoted(bad), Json(validUtf8(bad)).dump()) << bad;
  }
}

TEST(JsonText, DoublesRoundTrip) {
  for (const double v : {0.1, 1.0 / 3.0, 2.5e-300, 123456.789, -0.0, 1e21}) {
    EXPECT_EQ(Json::parse(jsonText(Json(v))).get<double>(), v);
  }
}

}  // namespace
}  // namespace aerobat::apps
