// Plots as SVG text (see plot.h): the page's layout, the axes' ticks and the marks.
#include "plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "xml_text.h"

namespace lifeline::plot {

namespace {

// The page, px: panels of kPanelHeight, each a heading over a plot area.
constexpr double kWidth = 960, kLeft = 84, kRight = 24, kPlotWidth = kWidth - kLeft - kRight;
constexpr double kPanelHeight = 250, kPlotHeight = 190, kHeadingHeight = 26;
constexpr double kLegendTop = 50, kLegendRow = 18, kLegendBelow = 24;

using common::xml_escape;

// Coordinates to a tenth of a pixel.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// A tick label: the shortest %g text, and 0 for what is zero but for rounding.
std::string tick_label(double v, double step) {
  char label[32];
  std::snprintf(label, sizeof label, "%g", std::fabs(v) < 1e-12 * step ? 0.0 : v);
  return label;
}

// A 1-2-5 step giving about `count` intervals over span.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (f * mag >= raw) return f * mag;
  return 10 * mag;
}

void grid_line(std::ostringstream& o, double x1, double y1, double x2, double y2) {
  o << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\""
    << num(y2) << "\" stroke=\"#e4e4e4\"/>\n";
}

// The shared x axis of the panels.
struct XAxis {
  double lo = 0, hi = 1;
  double pixel(double x) const { return kLeft + kPlotWidth * (x - lo) / (hi - lo); }

  // Grid lines and labels at about ten 1-2-5 steps, under a plot area whose top is y0.
  void draw(std::ostringstream& o, double y0, const std::string& label) const {
    const double step = nice_step(hi - lo, 10);
    for (double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step) {
      grid_line(o, pixel(x), y0, pixel(x), y0 + kPlotHeight);
      o << "<text x=\"" << num(pixel(x)) << "\" y=\"" << num(y0 + kPlotHeight + 16)
        << "\" text-anchor=\"middle\">" << tick_label(x, step) << "</text>\n";
    }
    o << "<text x=\"" << num(kLeft + kPlotWidth / 2) << "\" y=\"" << num(y0 + kPlotHeight + 32)
      << "\" text-anchor=\"middle\">" << xml_escape(label) << "</text>\n";
  }
};

// One panel's y axis, fitted to its lines.
struct YAxis {
  Scale scale = Scale::linear;
  double y0 = 0;                      // the plot area's top, px
  bool fitted = false;                // some point could be placed (else the range is a default)
  int dlo = -16, dhi = 0;             // decades: 10^dlo .. 10^dhi
  double lo = 0, hi = 1, step = 0.2;  // linear

  YAxis(const Panel& panel, double top) : scale(panel.y), y0(top) {
    double min = HUGE_VAL, max = -HUGE_VAL;
    for (const Line& line : panel.lines)
      for (const Point& p : line.points) {
        if (!std::isfinite(p.y) || (scale == Scale::decades && p.y <= 0)) continue;
        min = std::min(min, p.y);
        max = std::max(max, p.y);
      }
    fitted = min <= max;
    if (scale == Scale::decades) {
      if (!fitted) return;
      dhi = static_cast<int>(std::ceil(std::log10(max) - 1e-9));
      dlo = static_cast<int>(std::floor(std::log10(min) + 1e-9));
      if (dhi <= dlo) dhi = dlo + 1;
      dlo = std::max(dlo, dhi - 16);
      return;
    }
    if (!fitted) return;
    if (min == max) {  // one level: a range around it
      const double pad = min == 0 ? 1.0 : 0.5 * std::fabs(min);
      min -= pad;
      max += pad;
    }
    step = nice_step(max - min, 5);
    lo = std::floor(min / step) * step;
    hi = std::ceil(max / step) * step;
  }

  double pixel(double v) const {
    if (scale == Scale::linear) return y0 + kPlotHeight * (hi - std::clamp(v, lo, hi)) / (hi - lo);
    const double d = (!(v > 0) ? dlo : std::clamp(std::log10(v), double(dlo), double(dhi)));
    return y0 + kPlotHeight * (dhi - d) / (dhi - dlo);
  }

  // Grid lines across the plot area and labels left of it.
  void draw(std::ostringstream& o) const {
    if (scale == Scale::linear) {
      for (int i = 0; lo + i * step <= hi + 1e-9 * step; ++i) {
        const double v = lo + i * step;
        grid_line(o, kLeft, pixel(v), kLeft + kPlotWidth, pixel(v));
        o << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(pixel(v) + 4)
          << "\" text-anchor=\"end\">" << tick_label(v, step) << "</text>\n";
      }
      return;
    }
    const int every = (dhi - dlo + 7) / 8;  // at most about 8 labels
    for (int d = dlo; d <= dhi; ++d) {
      const double y = pixel(std::pow(10.0, d));
      grid_line(o, kLeft, y, kLeft + kPlotWidth, y);
      if ((dhi - d) % every == 0)
        o << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(y + 4)
          << "\" text-anchor=\"end\">10<tspan dy=\"-6\" font-size=\"9\">" << d
          << "</tspan></text>\n";
    }
  }
};

// The legend's entries, wrapped into rows; returns the baseline of the last row.
double draw_legend(std::ostringstream& o, const std::vector<LegendEntry>& legend) {
  double lx = kLeft, ly = kLegendTop;
  for (const LegendEntry& entry : legend) {
    const double entry_w = 44 + 7.0 * static_cast<double>(entry.text.size());  // text ~7 px/char
    if (lx > kLeft && lx + entry_w > kWidth - kRight) {
      lx = kLeft;
      ly += kLegendRow;
    }
    o << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly - 4) << "\" x2=\"" << num(lx + 24)
      << "\" y2=\"" << num(ly - 4) << "\" stroke=\"" << entry.color << "\" stroke-width=\"2.5\"/>\n"
      << "<text x=\"" << num(lx + 30) << "\" y=\"" << num(ly) << "\">" << xml_escape(entry.text)
      << "</text>\n";
    lx += entry_w;
  }
  return ly;
}

void draw_line(std::ostringstream& o, const Line& line, const XAxis& x, const YAxis& y) {
  o << "<polyline fill=\"none\" stroke=\"" << line.color << "\" stroke-width=\"" << num(line.width)
    << "\" stroke-linejoin=\"round\" points=\"";
  for (const Point& p : line.points) {
    if (std::isnan(p.y)) continue;
    o << num(x.pixel(p.x)) << "," << num(y.pixel(p.y)) << " ";
  }
  o << "\"/>\n";
  if (line.mark)
    o << "<circle cx=\"" << num(x.pixel(line.mark->x)) << "\" cy=\"" << num(y.pixel(line.mark->y))
      << "\" r=\"3.5\" fill=\"none\" stroke=\"" << line.color << "\" stroke-width=\"1.5\"/>\n";
}

// A panel whose plot area's top is y0: heading, grid, frame, then the lines over them.
void draw_panel(std::ostringstream& o, const Panel& panel, const Figure& figure, double y0) {
  const XAxis x{figure.x_min, figure.x_max};
  const YAxis y(panel, y0);
  o << "<text x=\"" << num(kLeft) << "\" y=\"" << num(y0 - 8) << "\" font-size=\"13\">"
    << "<tspan font-weight=\"bold\">" << xml_escape(panel.name)
    << "</tspan>: " << xml_escape(panel.what) << "</text>\n";
  if (!y.fitted && !panel.empty_note.empty())
    o << "<text x=\"" << num(kWidth - kRight - 6) << "\" y=\"" << num(y0 + 16)
      << "\" text-anchor=\"end\" fill=\"#555\">" << xml_escape(panel.empty_note) << "</text>\n";
  y.draw(o);
  x.draw(o, y0, figure.x_label);
  o << "<rect x=\"" << num(kLeft) << "\" y=\"" << num(y0) << "\" width=\"" << num(kPlotWidth)
    << "\" height=\"" << num(kPlotHeight) << "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (const Line& line : panel.lines) draw_line(o, line, x, y);
}

}  // namespace

const std::string& palette(std::size_t i) {
  static const std::array<std::string, 8> colors = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                    "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return colors[i % colors.size()];
}

std::string svg(const Figure& figure) {
  // The legend first: its rows set where the panels begin.
  std::ostringstream legend;
  const double top = draw_legend(legend, figure.legend) + kLegendBelow;
  const double height = top + kPanelHeight * static_cast<double>(figure.panels.size()) + 8;

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(kWidth) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(kWidth) << " " << num(height)
    << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(kLeft) << "\" y=\"24\" font-size=\"16\" font-weight=\"bold\">"
    << xml_escape(figure.title) << "</text>\n";
  o << "<text x=\"" << num(kWidth - kRight) << "\" y=\"24\" text-anchor=\"end\" fill=\"#555\">"
    << xml_escape(figure.subtitle) << "</text>\n";
  o << legend.str();
  for (std::size_t i = 0; i < figure.panels.size(); ++i)
    draw_panel(o, figure.panels[i], figure,
               top + kPanelHeight * static_cast<double>(i) + kHeadingHeight);
  o << "</svg>\n";
  return o.str();
}

}  // namespace lifeline::plot
