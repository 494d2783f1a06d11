// report.svg stays well-formed XML whatever text the mission and the run put in it.
#include "aerobat/apps/report_svg.hpp"

#include <gtest/gtest.h>

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

TEST(ReportSvg, UserTextIsEscapedIntoWellFormedXml) {
  ReportData d;
  d.title = "a\x01z <&'\"> \xff\xfe \xEF\xBF\xBE end\x7f";
  d.notes = {"note \x1b[31m red", "h\xC3\xA9 ok"};
  d.estimator = "ukf'\x02";
  TaskTiming t;
  t.name = "pl<an>";
  t.deadline_us = 1000.0;
  t.cycles = 1;
  d.tasks.push_back(t);
  const std::string svg = renderReportSvg(d);
  EXPECT_TRUE(test::isValidUtf8(svg));
  EXPECT_FALSE(test::hasXmlForbiddenChar(svg));
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_NE(svg.find(">a" + fffd + "z &lt;&amp;&apos;&quot;&gt; " + fffd + fffd + " " + fffd + " end\x7f</text>"),
            std::string::npos)
      << svg.substr(0, 600);
  EXPECT_NE(svg.find(">note " + fffd + "[31m red</text>"), std::string::npos);
  EXPECT_NE(svg.find(">h\xC3\xA9 ok</text>"), std::string::npos);
  EXPECT_NE(svg.find("(ukf&apos;" + fffd + ")"), std::string::npos);
  EXPECT_NE(svg.find(">pl&lt;an&gt;</text>"), std::string::npos);
}

}  // namespace
}  // namespace aerobat::apps
