// Plots as SVG text: a figure of panels stacked under a title and a legend, sharing one x
// axis, each panel with its own y axis (linear, or in decades) and its lines. Presentation
// only: it knows nothing of simulations. A study or a report turns its results into a Figure
// and writes what svg() returns (comparison.h's divergence plot does).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace lifeline::plot {

struct Point {
  double x = 0, y = 0;
};

struct Line {
  std::string color;          // an SVG colour, e.g. palette(i)
  double width = 1.5;         // px
  std::vector<Point> points;  // drawn in order; a point whose y is NaN is left out
  std::optional<Point> mark;  // a ring around one point (e.g. the maximum)
};

enum class Scale {
  linear,   // ticks at a 1-2-5 step
  decades,  // log10: from the smallest positive value's decade to the largest's, at most 16;
            // zero, negative values and those below sit on the floor
};

struct Panel {
  std::string name;  // the heading, "name: what", with the name in bold
  std::string what;
  Scale y = Scale::linear;
  // Written at the top right when no point can be placed on the y axis (a decades axis needs
  // a positive value, a linear one a finite value).
  std::string empty_note;
  std::vector<Line> lines;
};

struct LegendEntry {
  std::string text, color;
};

struct Figure {
  std::string title;                // top left, bold
  std::string subtitle;             // top right, grey
  std::vector<LegendEntry> legend;  // under the title, wrapped into rows
  double x_min = 0, x_max = 1;      // every panel's x range
  std::string x_label;              // under every panel
  std::vector<Panel> panels;
};

// Eight colours that tell lines apart, cycling.
const std::string& palette(std::size_t i);

// The figure as an SVG document, 960 px wide.
std::string svg(const Figure& figure);

}  // namespace lifeline::plot
