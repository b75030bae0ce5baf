// The shared plot style (hybridgait/pictures/plot.h): tick labels that tell ticks apart and do not
// collide, axis labels with units, a legend that wraps inside the plot, line styles that differ in
// more than colour (so they survive greyscale printing), and the branch plot drawn with them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "hybridgait/pictures/branch_plot.h"
#include "hybridgait/pictures/plot.h"
#include "hybridgait/results/branch_output.h"

namespace hybridgait::plot {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(Plot, TickLabelsUseTheFewestDigitsThatTellTicksApart) {
  EXPECT_THAT(TickLabels({0.002, 0.004, 0.006}), ElementsAre("0.002", "0.004", "0.006"));
  EXPECT_THAT(TickLabels({3.84, 3.86, 3.88}), ElementsAre("3.84", "3.86", "3.88"));
  EXPECT_THAT(TickLabels({0, 5, 10}), ElementsAre("0", "5", "10"));
  const std::vector<double> ticks = NiceTicks(2.0412, 2.0678, 6);
  const std::vector<std::string> labels = TickLabels(ticks);
  for (size_t i = 1; i < labels.size(); ++i) EXPECT_NE(labels[i], labels[i - 1]);
}

TEST(Plot, NiceTicksCoverTheRangeInSteps125) {
  EXPECT_THAT(NiceTicks(0, 1, 6), ElementsAre(0, 0.2, 0.4, 0.6000000000000001, 0.8, 1));
  const std::vector<double> t = NiceTicks(0.0013, 0.0172, 6);
  ASSERT_GE(t.size(), 3u);
  EXPECT_GE(t.front(), 0.0013);
  EXPECT_LE(t.back(), 0.0172);
}

TEST(Plot, AxisLabelShowsTheUnit) {
  EXPECT_EQ(AxisLabel("slope", "rad"), "slope [rad]");
  EXPECT_EQ(AxisLabel("stride_time", ""), "stride_time");
}

TEST(Plot, XmlEscapeEscapesMarkup) { EXPECT_EQ(XmlEscape("a<b & 'c'"), "a&lt;b &amp; &#39;c&#39;"); }

// The x tick labels of a narrow panel over a range with long labels: none overlaps the next.
TEST(Plot, XTickLabelsDoNotCollide) {
  for (const double width : {120.0, 200.0, 300.0}) {
    Range x, y;
    x.Add(0.0123456);
    x.Add(0.0223456);
    x.Pad();
    y.Add(0);
    y.Add(1);
    y.Pad();
    std::ostringstream os;
    Panel(40, 10, width, 100, x, y).Frame(os, "slope [rad]", "y");
    const std::string svg = os.str();
    const std::regex label("<text x='([0-9.e+-]+)' y='[0-9.]+' text-anchor='middle'>([^<]+)</text>");
    std::vector<std::pair<double, std::string>> labels;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator();
         ++it) {
      if ((*it)[2] != "slope [rad]") labels.emplace_back(std::stod((*it)[1]), (*it)[2]);
    }
    ASSERT_GE(labels.size(), 2u) << svg;
    for (size_t i = 1; i < labels.size(); ++i) {
      const double half_widths = 0.5 * Style::kCharWidth * Style::kTickFont *
                                 static_cast<double>(labels[i].second.size() +
                                                     labels[i - 1].second.size());
      EXPECT_GT(labels[i].first - labels[i - 1].first, half_widths)
          << labels[i - 1].second << " and " << labels[i].second << " at width " << width;
    }
    EXPECT_THAT(svg, HasSubstr(">slope [rad]</text>"));
  }
}

TEST(Plot, LegendWrapsInsideItsWidth) {
  std::ostringstream os;
  Legend legend(os, 10, 20, 150);
  legend.AddLine(Line::kStable, "stable");
  legend.AddLine(Line::kUnstable, "unstable");
  legend.AddLine(Line::kUnknown, "no stability information");
  EXPECT_GT(legend.bottom(), 20 + 2 * Style::kLabelFont);  // wrapped onto a second row
  const std::regex x("x2?='([0-9.]+)'");
  const std::string svg = os.str();
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), x); it != std::sregex_iterator(); ++it) {
    EXPECT_LE(std::stod((*it)[1]), 150.0);
  }
}

TEST(Plot, LineStylesDifferInMoreThanColour) {
  const std::string stable = StrokeOf(Line::kStable), unstable = StrokeOf(Line::kUnstable),
                    unknown = StrokeOf(Line::kUnknown);
  EXPECT_EQ(stable.find("dasharray"), std::string::npos);
  EXPECT_THAT(unstable, HasSubstr("dasharray"));
  EXPECT_THAT(unknown, HasSubstr("dasharray"));
  auto dashes = [](const std::string& s) { return s.substr(s.find("dasharray")); };
  EXPECT_NE(dashes(unstable), dashes(unknown));
}

TEST(Plot, BranchPlotFitsAColumnWithUnitsAndALegend) {
  Branch b;
  b.parameter = "slope";
  b.state_names = {"theta"};
  b.output_names = {"stride_time"};
  for (int k = 0; k < 5; ++k) {
    BranchPoint p;
    p.parameter = 0.002 + 0.001 * k;
    p.data.outputs = Eigen::VectorXd::Constant(1, 3 + 0.1 * k);
    p.data.state = Eigen::VectorXd::Constant(1, 0.2);
    p.has_multipliers = true;
    p.multipliers = Eigen::VectorXcd::Constant(1, 0.5 + 0.2 * k);
    p.stable = k < 3;
    p.arclength = k;
    b.points.push_back(p);
  }
  BranchPlotOptions o;
  o.x_unit = "rad";
  const std::string svg = BranchToSvg(b, o);
  EXPECT_THAT(svg, HasSubstr("width='" + std::to_string(Style::kWidth) + "'"));
  EXPECT_THAT(svg, HasSubstr(">slope [rad]</text>"));
  EXPECT_THAT(svg, HasSubstr(">stable</text>"));
  EXPECT_THAT(svg, HasSubstr(">unstable</text>"));
  EXPECT_THAT(svg, HasSubstr(StrokeOf(Line::kStable)));
  EXPECT_THAT(svg, HasSubstr(StrokeOf(Line::kUnstable)));
}

}  // namespace
}  // namespace hybridgait::plot
