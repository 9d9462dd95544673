// plot.h: where points land on the page (against the layout's own numbers: a 960 px page, the
// plot area 84 .. 936 px across and 190 px high, the first panel's area at y 100 under a
// one-row legend), the axes' ticks, what is left out, and text escaped.
#include "plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace lifeline::plot {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kAreaTop = 100, kAreaBottom = 290, kAreaLeft = 84, kAreaRight = 936;

Figure one_panel(Scale scale, std::vector<Point> points) {
  Figure f;
  f.title = "T";
  f.x_min = 0;
  f.x_max = 10;
  f.x_label = "time [s]";
  Panel p;
  p.name = "v";
  p.what = "a value";
  p.y = scale;
  p.empty_note = "nothing to show";
  Line line;
  line.color = palette(0);
  line.points = std::move(points);
  p.lines.push_back(line);
  f.panels.push_back(p);
  return f;
}

// The polyline's points, in order.
std::vector<Point> polyline(const std::string& svg) {
  const auto start = svg.find("points=\"");
  EXPECT_NE(start, std::string::npos);
  const std::string text = svg.substr(start + 8, svg.find('"', start + 8) - start - 8);
  std::vector<Point> out;
  const std::regex xy(R"(([-0-9.]+),([-0-9.]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), xy); it != std::sregex_iterator();
       ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
  return out;
}

// Coordinates are written to a tenth of a pixel.
#define EXPECT_PX(actual, expected) EXPECT_NEAR(actual, expected, 0.05)

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

TEST(Plot, DecadesSpanTheValuesAndPlaceThemByTheirLogarithm) {
  const std::string svg = plot::svg(one_panel(Scale::decades, {{0, 1e-3}, {5, 1e-2}, {10, 1e-1}}));
  const auto p = polyline(svg);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_PX(p[0].x, kAreaLeft);
  EXPECT_PX(p[1].x, (kAreaLeft + kAreaRight) / 2);
  EXPECT_PX(p[2].x, kAreaRight);
  EXPECT_PX(p[0].y, kAreaBottom);  // 10^-3: the floor
  EXPECT_PX(p[1].y, (kAreaTop + kAreaBottom) / 2);
  EXPECT_PX(p[2].y, kAreaTop);  // 10^-1: the top
  for (int d : {-3, -2, -1})
    EXPECT_THAT(svg, HasSubstr("10<tspan dy=\"-6\" font-size=\"9\">" + std::to_string(d) + "<"));
  EXPECT_THAT(svg, Not(HasSubstr("font-size=\"9\">0<")));
  EXPECT_THAT(svg, Not(HasSubstr("nothing to show")));
}

TEST(Plot, DecadesPutZeroOnTheFloorLeaveNaNOutAndSayWhenNothingIsPositive) {
  auto svg = plot::svg(one_panel(Scale::decades, {{0, 0.0}, {2, NAN}, {4, 1e-5}, {6, 1e-4}}));
  auto p = polyline(svg);
  ASSERT_EQ(p.size(), 3u);  // the NaN is left out
  EXPECT_PX(p[0].y, kAreaBottom);
  EXPECT_PX(p[1].y, kAreaBottom);
  EXPECT_PX(p[2].y, kAreaTop);

  svg = plot::svg(one_panel(Scale::decades, {{0, 0.0}, {10, 0.0}}));
  EXPECT_THAT(svg, HasSubstr(">nothing to show</text>"));
  p = polyline(svg);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_PX(p[1].y, kAreaBottom);
}

TEST(Plot, DecadesAreAtMostSixteen) {
  const auto svg = plot::svg(one_panel(Scale::decades, {{0, 1e-30}, {10, 1.0}}));
  EXPECT_EQ(count(svg, "font-size=\"9\">"), 9);  // 17 lines, every other labelled
  EXPECT_THAT(svg, HasSubstr("font-size=\"9\">-16<"));
  EXPECT_THAT(svg, Not(HasSubstr("font-size=\"9\">-17<")));
}

TEST(Plot, LinearAxisTicksAtAStepOfOneTwoOrFive) {
  const auto svg = plot::svg(one_panel(Scale::linear, {{0, 0.1}, {10, 0.93}}));
  const auto p = polyline(svg);
  ASSERT_EQ(p.size(), 2u);
  // 0.1 .. 0.93 in steps of 0.2: an axis from 0 to 1.
  EXPECT_PX(p[0].y, kAreaBottom - 0.1 * (kAreaBottom - kAreaTop));
  EXPECT_NEAR(p[1].y, kAreaBottom - 0.93 * (kAreaBottom - kAreaTop), 0.05);
  for (const char* tick : {">0<", ">0.2<", ">0.4<", ">0.6<", ">0.8<", ">1<"})
    EXPECT_THAT(svg, HasSubstr(std::string("text-anchor=\"end\"") + tick));
}

TEST(Plot, TheXAxisTicksAndTheMarkLandWhereTheirValuesAre) {
  Figure f = one_panel(Scale::linear, {{0, 0}, {10, 1}});
  f.panels[0].lines[0].mark = Point{10, 1};
  const auto svg = plot::svg(f);
  for (int t = 0; t <= 10; ++t)
    EXPECT_THAT(svg, HasSubstr("text-anchor=\"middle\">" + std::to_string(t) + "</text>"));
  EXPECT_THAT(svg, HasSubstr("<circle cx=\"936.0\" cy=\"100.0\""));
  EXPECT_THAT(svg, HasSubstr(">time [s]</text>"));
}

TEST(Plot, LegendRowsWrapAndPushThePanelsDown) {
  Figure f = one_panel(Scale::linear, {{0, 0}, {10, 1}});
  f.legend.push_back({std::string(60, 'a'), palette(0)});
  const auto one_row = plot::svg(f);
  EXPECT_THAT(one_row, HasSubstr("height=\"332.0\""));     // 74 + 250 + 8: the panel under one row
  f.legend.push_back({std::string(60, 'b'), palette(1)});  // 464 px each: no room on the row
  const auto two_rows = plot::svg(f);
  EXPECT_THAT(two_rows, HasSubstr("height=\"350.0\""));
  EXPECT_THAT(two_rows, HasSubstr("<text x=\"114.0\" y=\"68.0\">bbbb"));
  EXPECT_PX(polyline(two_rows)[1].y, kAreaTop + 18);
}

TEST(Plot, TextIsEscapedAndColoursCycle) {
  Figure f = one_panel(Scale::linear, {});
  f.title = "a < b & \"c\"";
  f.panels[0].name = "x>y";
  const auto svg = plot::svg(f);
  EXPECT_THAT(svg, HasSubstr(">a &lt; b &amp; &quot;c&quot;</text>"));
  EXPECT_THAT(svg, HasSubstr("<tspan font-weight=\"bold\">x&gt;y</tspan>"));
  EXPECT_EQ(palette(0), palette(8));
  EXPECT_NE(palette(0), palette(1));
}

}  // namespace
}  // namespace lifeline::plot
