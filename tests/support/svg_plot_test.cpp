// svg_plot: the Pareto front, axis ticks, where points land, log axes with a zero lane,
// escaping, and that every document is well-formed XML with one <circle> per point.

#include "support/svg_plot.hpp"
#include "tests/support/well_formed_xml.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace passplan {
namespace {

using testing::check_xml;

TEST(ParetoFront, KeepsExactlyThePointsNoOtherDominates) {
    // (1, 5) (2, 3) (3, 3) (2, 4) (4, 1) (5, 1) (0.5, 9)
    const std::vector<std::pair<double, double>> points{{1, 5}, {2, 3}, {3, 3}, {2, 4}, {4, 1}, {5, 1}, {0.5, 9}};
    EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{6, 0, 1, 4}));
}

TEST(ParetoFront, OfEqualPointsKeepsTheFirst) {
    const std::vector<std::pair<double, double>> points{{2, 2}, {1, 1}, {1, 1}, {1, 2}};
    EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{1}));
    EXPECT_TRUE(pareto_front({}).empty());
}

TEST(AxisTicks, LinearTicksAreWholeOneTwoFiveSteps) {
    EXPECT_EQ(axis_ticks(0, 10, false), (std::vector<double>{0, 2, 4, 6, 8, 10}));
    EXPECT_EQ(axis_ticks(0.3, 4.2, false), (std::vector<double>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(axis_ticks(-3, 12, false), (std::vector<double>{-5, 0, 5, 10, 15}));
    const std::vector<double> small = axis_ticks(0, 0.5, false);
    ASSERT_EQ(small.size(), 6u);
    EXPECT_DOUBLE_EQ(small[1], 0.1);
    EXPECT_DOUBLE_EQ(small[5], 0.5);
}

TEST(AxisTicks, LogTicksAreDecades) {
    EXPECT_EQ(axis_ticks(3, 250, true), (std::vector<double>{1, 10, 100, 1000}));
    EXPECT_EQ(axis_ticks(1, 1000, true), (std::vector<double>{1, 10, 100, 1000}));
    EXPECT_EQ(axis_ticks(0.5, 0.5, true), (std::vector<double>{0.1, 1}));
    // More than ten decades: every other one.
    EXPECT_EQ(axis_ticks(1e-6, 1e6, true).size(), 7u);
}

TEST(RenderSvg, PointsLandWhereTheAxesSay) {
    Plot plot;
    plot.title = "t";
    plot.points = {{0, 0, "origin", 0}, {10, 10, "corner", 1}, {5, 5, "middle", 2}};
    const std::string svg = render_svg(plot);
    // The plot area is 590 × 488 pixels from (80, 48); the axes run over [0, 10].
    EXPECT_NE(svg.find("<circle cx=\"80.00\" cy=\"536.00\" r=\"4\" fill=\"#1f77b4\"><title>origin</title></circle>"),
              std::string::npos)
        << svg;
    EXPECT_NE(svg.find("<circle cx=\"670.00\" cy=\"48.00\" r=\"4\" fill=\"#ff7f0e\"><title>corner</title></circle>"),
              std::string::npos);
    EXPECT_NE(svg.find("<circle cx=\"375.00\" cy=\"292.00\" r=\"4\" fill=\"#2ca02c\"><title>middle</title></circle>"),
              std::string::npos);
    const auto check = check_xml(svg);
    EXPECT_EQ(check.problem, "");
    EXPECT_EQ(check.elements.at("circle"), 3);
}

TEST(RenderSvg, LogAxisDrawsZeroOnItsOwnTickBelowTheSmallestDecade) {
    Plot plot;
    plot.y.log_scale = true;
    plot.x.label = "passes";
    plot.y.label = "error (LSB)";
    plot.points = {{0, 0, "", 0}, {10, 1, "", 0}, {10, 100, "", 0}};
    const std::string svg = render_svg(plot);
    // Decades 1, 10, 100 plus the zero lane: 3 units of 488/3 pixels each.
    EXPECT_NE(svg.find("<circle cx=\"80.00\" cy=\"536.00\""), std::string::npos) << svg;       // 0: the lane
    EXPECT_NE(svg.find("<circle cx=\"670.00\" cy=\"373.33\""), std::string::npos) << svg;      // 1
    EXPECT_NE(svg.find("<circle cx=\"670.00\" cy=\"48.00\""), std::string::npos) << svg;       // 100
    EXPECT_NE(svg.find("text-anchor=\"end\">0</text>"), std::string::npos);
    EXPECT_NE(svg.find(">error (LSB) (log scale)</text>"), std::string::npos);
    EXPECT_EQ(check_xml(svg).problem, "");
}

TEST(RenderSvg, LinesLegendAndEscapingStayWellFormed) {
    Plot plot;
    plot.title = "AB + CD <&> \"quoted\"";
    plot.x.log_scale = true;
    plot.lines.push_back({{{1, 2}, {10, 3}, {100, 1}}, 3, true, false, "bound of 'x < y'"});
    plot.lines.push_back({{{1, 1}, {100, 0.5}}, 4, false, true, ""});
    plot.points = {{1, 2, "a & b", 3}};
    plot.legend = {{"measured", 3, false, false}, {"bound", 3, true, true}};
    const std::string svg = render_svg(plot);
    EXPECT_NE(svg.find("<title>AB + CD &lt;&amp;&gt; &quot;quoted&quot;</title>"), std::string::npos);
    EXPECT_NE(svg.find("<polyline points=\"80.00,243.20 375.00,48.00 "), std::string::npos) << svg;
    EXPECT_NE(svg.find("stroke-dasharray=\"6 4\"><title>bound of &apos;x &lt; y&apos;</title></polyline>"),
              std::string::npos);
    const auto check = check_xml(svg);
    EXPECT_EQ(check.problem, "");
    EXPECT_EQ(check.elements.at("polyline"), 2);
    EXPECT_EQ(check.elements.at("circle"), 2); // the point and one legend marker
    EXPECT_EQ(check.elements.at("svg"), 1);
    EXPECT_EQ(render_svg(plot), svg); // deterministic
}

TEST(RenderSvg, AnEmptyPlotIsStillADocument) {
    const auto check = check_xml(render_svg(Plot{}));
    EXPECT_EQ(check.problem, "");
    EXPECT_EQ(check.elements.count("circle"), 0u);
}

TEST(CheckXml, RejectsWhatIsNotWellFormed) {
    EXPECT_NE(check_xml("<a><b></a></b>").problem, "");
    EXPECT_NE(check_xml("<a x=1/>").problem, "");
    EXPECT_NE(check_xml("<a>&nbsp;</a>").problem, "");
    EXPECT_NE(check_xml("<a/><b/>").problem, "");
    EXPECT_EQ(check_xml("<a x=\"1\"><b/>&amp;</a>").problem, "");
}

} // namespace
} // namespace passplan
