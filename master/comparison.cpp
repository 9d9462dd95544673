// Verification studies: resolving compared variables, measuring their divergence every
// macro-step, and the table and plot after the run (see comparison.h).
#include "comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>

#include "xml_text.h"

namespace lifeline::master {

namespace {

bool is_member_of(const std::string& name, const std::string& prefix) {
  return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
         (name[prefix.size()] == '.' || name[prefix.size()] == '[');
}

// The listed name on one model description: the variable itself, or the members of the
// structured prefix, in the description's order.
std::vector<const ScalarVariable*> expand(const ModelDescription& md, const std::string& name) {
  if (const ScalarVariable* v = md.find(name)) return {v};
  std::vector<const ScalarVariable*> members;
  for (const auto& v : md.variables)
    if (is_member_of(v.name, name)) members.push_back(&v);
  return members;
}

std::string unit_text(const std::string& unit) {
  return unit.empty() ? std::string("no unit") : "[" + unit + "]";
}

std::string format(const char* fmt, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, value);
  return buf;
}

}  // namespace

std::vector<Measure> resolve_measures(const Comparison& comparison, const std::string& field,
                                      const std::string& a_label, const ModelDescription& a,
                                      const std::string& b_label, const ModelDescription& b) {
  std::vector<Measure> measures;
  for (std::size_t i = 0; i < comparison.variables.size(); ++i) {
    const ComparedVariable& listed = comparison.variables[i];
    const std::string where = field + ".variables[" + std::to_string(i) + "]";
    const auto fail = [&](const std::string& message) {
      throw ScenarioError(listed.mark, where, message);
    };
    Measure m;
    m.name = listed.name;
    m.a = expand(a, listed.name);
    if (m.a.empty()) fail("component " + a_label + " has no variable '" + listed.name + "'");
    const std::vector<const ScalarVariable*> b_members = expand(b, listed.name);
    if (b_members.empty()) fail("component " + b_label + " has no variable '" + listed.name + "'");

    // Pair the members by name; both sides must have the same set.
    for (const ScalarVariable* va : m.a) {
      const ScalarVariable* vb = b.find(va->name);
      if (vb == nullptr)
        fail("component " + b_label + " has no variable '" + va->name + "' (which " + a_label +
             " has)");
      m.b.push_back(vb);
    }
    for (const ScalarVariable* vb : b_members)
      if (a.find(vb->name) == nullptr)
        fail("component " + a_label + " has no variable '" + vb->name + "' (which " + b_label +
             " has)");

    for (std::size_t k = 0; k < m.a.size(); ++k) {
      const ScalarVariable& va = *m.a[k];
      const ScalarVariable& vb = *m.b[k];
      const std::string n = "'" + va.name + "'";
      if (va.causality != Causality::output)
        fail(n + " is " + std::string(to_string(va.causality)) + " in " + a_label +
             "; only outputs can be compared");
      if (vb.causality != Causality::output)
        fail(n + " is " + std::string(to_string(vb.causality)) + " in " + b_label +
             "; only outputs can be compared");
      if (va.type != vb.type)
        fail(n + " is " + std::string(to_string(va.type)) + " in " + a_label + " but " +
             std::string(to_string(vb.type)) + " in " + b_label);
      if (va.type == VarType::string) fail(n + " is a String; only numbers can be compared");
      if (va.unit != vb.unit)
        fail(n + " has " + unit_text(va.unit) + " in " + a_label + " but " + unit_text(vb.unit) +
             " in " + b_label);
      if (va.unit != m.a[0]->unit)
        fail("the members of '" + listed.name + "' have different units (" +
             unit_text(m.a[0]->unit) + " for '" + m.a[0]->name + "', " + unit_text(va.unit) +
             " for '" + va.name + "'): list them one by one");
    }
    m.unit = m.a[0]->unit;
    m.description = m.a[0]->description;

    // The measure follows the structure of the members.
    if (m.a.size() == 1) {
      m.kind = MeasureKind::absolute;
    } else {
      int slot[4] = {-1, -1, -1, -1};
      const char* parts[4] = {".w", ".x", ".y", ".z"};
      bool quaternion = m.a.size() == 4;
      for (std::size_t k = 0; quaternion && k < m.a.size(); ++k) {
        const std::string suffix = m.a[k]->name.substr(listed.name.size());
        int found = -1;
        for (int p = 0; p < 4; ++p)
          if (suffix == parts[p]) found = p;
        if (found < 0 || slot[found] >= 0)
          quaternion = false;
        else
          slot[found] = static_cast<int>(k);
      }
      if (quaternion && m.a[0]->type == VarType::real) {
        m.kind = MeasureKind::attitude;
        m.unit = "rad";
        std::vector<const ScalarVariable*> qa, qb;
        for (int p = 0; p < 4; ++p) {
          qa.push_back(m.a[static_cast<std::size_t>(slot[p])]);
          qb.push_back(m.b[static_cast<std::size_t>(slot[p])]);
        }
        m.a = std::move(qa);
        m.b = std::move(qb);
      } else {
        m.kind = MeasureKind::norm;
      }
    }
    measures.push_back(std::move(m));
  }
  return measures;
}

std::vector<ComparisonPlan> plan_comparisons(const Scenario& scenario, const Plan& plan) {
  std::vector<ComparisonPlan> out;
  const auto index_of = [&](const std::string& name, const Mark& mark, const std::string& field) {
    for (std::size_t i = 0; i < plan.components.size(); ++i)
      if (plan.components[i].name == name) return static_cast<int>(i);
    throw ScenarioError(mark, field, "unknown component '" + name + "'");
  };
  const auto label = [&](int c) {
    return "'" + plan.components[static_cast<std::size_t>(c)].name + "' (" +
           plan.components[static_cast<std::size_t>(c)].fmu->description().model_name + ")";
  };
  for (std::size_t i = 0; i < scenario.compare.size(); ++i) {
    const Comparison& c = scenario.compare[i];
    const std::string field = "compare[" + std::to_string(i) + "]";
    ComparisonPlan p;
    p.spec = &c;
    p.a = index_of(c.a, c.a_mark, field + ".a");
    p.b = index_of(c.b, c.b_mark, field + ".b");
    p.measures = resolve_measures(
        c, field, label(p.a), plan.components[static_cast<std::size_t>(p.a)].fmu->description(),
        label(p.b), plan.components[static_cast<std::size_t>(p.b)].fmu->description());
    out.push_back(std::move(p));
  }
  return out;
}

double attitude_angle(const double* qa, const double* qb) {
  // conj(q_a) (x) q_b = (wa wb + va.vb, wa vb - wb va - va x vb), scaled by |q_a| |q_b|.
  const double wa = qa[0], xa = qa[1], ya = qa[2], za = qa[3];
  const double wb = qb[0], xb = qb[1], yb = qb[2], zb = qb[3];
  const double w = wa * wb + xa * xb + ya * yb + za * zb;
  const double x = wa * xb - wb * xa - (ya * zb - za * yb);
  const double y = wa * yb - wb * ya - (za * xb - xa * zb);
  const double z = wa * zb - wb * za - (xa * yb - ya * xb);
  return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::fabs(w));
}

// ---- The study during the run -------------------------------------------------------------

DivergenceStudy::DivergenceStudy(const Scenario& scenario, const Plan& plan,
                                 std::vector<ComparisonPlan> comparisons, const CoSimulation& sim)
    : scenario_(scenario), comparisons_(std::move(comparisons)) {
  for (const auto& c : plan.components) {
    names_.push_back(c.name);
    models_.push_back(c.fmu->description().model_name);
  }
  steps_ = (scenario.time.stop_ns - scenario.time.start_ns) / scenario.time.step_ns;
  for (std::size_t ci = 0; ci < comparisons_.size(); ++ci) {
    const ComparisonPlan& cp = comparisons_[ci];
    for (const Measure& m : cp.measures) {
      Track t;
      t.comparison = static_cast<int>(ci);
      t.measure = &m;
      t.column = cp.spec->name + "." + m.name;
      t.begin = a_.size();
      for (std::size_t k = 0; k < m.a.size(); ++k) {
        a_.push_back(sim.source(VariableRef{cp.a, m.a[k]}));
        b_.push_back(sim.source(VariableRef{cp.b, m.b[k]}));
      }
      t.end = a_.size();
      t.bucket_max.assign(kPlotPoints, 0.0);
      t.bucket_t_ns.assign(kPlotPoints, 0);
      t.bucket_filled.assign(kPlotPoints, 0);
      tracks_.push_back(std::move(t));
    }
  }
  row_.assign(tracks_.size(), 0.0);
}

std::vector<std::string> DivergenceStudy::column_names() const {
  std::vector<std::string> out;
  for (const Track& t : tracks_) out.push_back(t.column);
  return out;
}

double DivergenceStudy::measure(const Track& t) const {
  switch (t.measure->kind) {
    case MeasureKind::absolute:
      return std::fabs(a_[t.begin].get() - b_[t.begin].get());
    case MeasureKind::norm: {
      double squares = 0;
      for (std::size_t k = t.begin; k < t.end; ++k) {
        const double d = a_[k].get() - b_[k].get();
        squares += d * d;
      }
      return std::sqrt(squares);
    }
    case MeasureKind::attitude: {
      double qa[4], qb[4];
      for (std::size_t k = 0; k < 4; ++k) {
        qa[k] = a_[t.begin + k].get();
        qb[k] = b_[t.begin + k].get();
      }
      return attitude_angle(qa, qb);
    }
  }
  return 0;
}

void DivergenceStudy::observe(std::int64_t t_ns, std::int64_t /*h_ns*/) {
  const std::int64_t k = (t_ns - scenario_.time.start_ns) / scenario_.time.step_ns;
  // Points k of 0 .. steps, spread evenly over the stretches.
  const auto bucket = static_cast<std::size_t>(
      std::clamp(static_cast<double>(k) / static_cast<double>(steps_ + 1) * kPlotPoints, 0.0,
                 static_cast<double>(kPlotPoints - 1)));
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const double e = measure(t);
    row_[i] = e;
    t.final = e;
    if (!t.observed || (std::isnan(e) && !std::isnan(t.max)) || e > t.max) {
      t.max = e;
      t.max_t_ns = t_ns;
    }
    t.observed = true;
    if (!t.bucket_filled[bucket] || e > t.bucket_max[bucket] ||
        (std::isnan(e) && !std::isnan(t.bucket_max[bucket]))) {
      t.bucket_max[bucket] = e;
      t.bucket_t_ns[bucket] = t_ns;
      t.bucket_filled[bucket] = 1;
    }
  }
  if (csv_ != nullptr && (k % scenario_.record.every == 0 || k == steps_))
    csv_->write_row(t_ns, row_.data(), row_.size());
}

std::vector<MeasureResult> DivergenceStudy::results() const {
  std::vector<MeasureResult> out;
  for (const Track& t : tracks_) {
    MeasureResult r;
    r.column = t.column;
    r.unit = t.measure->unit;
    if (t.observed) r.max = t.max;
    r.max_t_ns = t.max_t_ns;
    r.final = t.final;
    out.push_back(r);
  }
  return out;
}

std::optional<double> DivergenceStudy::max_of(const std::string& column) const {
  for (const Track& t : tracks_)
    if (t.column == column && t.observed) return t.max;
  return std::nullopt;
}

// ---- The table ----------------------------------------------------------------------------

std::string DivergenceStudy::report(const RunSummary& summary) const {
  std::ostringstream o;
  char buf[512];
  const auto cost_ms = [&](int c) -> std::optional<double> {
    const auto i = static_cast<std::size_t>(c);
    if (summary.simulated_s <= 0 || i >= summary.components.size()) return std::nullopt;
    return summary.components[i].total_s / summary.simulated_s * 1e3;
  };
  const auto value = [](double v, const std::string& unit) {
    std::string s = format("%.3e", v);
    return unit.empty() ? s : s + " " + unit;
  };
  for (std::size_t ci = 0; ci < comparisons_.size(); ++ci) {
    const ComparisonPlan& cp = comparisons_[ci];
    const std::string& an = names_[static_cast<std::size_t>(cp.a)];
    const std::string& bn = names_[static_cast<std::size_t>(cp.b)];
    o << "\n  Comparison " << cp.spec->name << ": " << an << " ("
      << models_[static_cast<std::size_t>(cp.a)] << ") against " << bn << " ("
      << models_[static_cast<std::size_t>(cp.b)] << ")\n";
    std::snprintf(buf, sizeof buf, "    %-14s %-11s %-16s %12s   %s\n", "measure", "kind",
                  "max error", "at (s)", "final error");
    o << buf;
    for (const Track& t : tracks_) {
      if (t.comparison != static_cast<int>(ci)) continue;
      const char* kind = t.measure->kind == MeasureKind::attitude ? "angle"
                         : t.measure->kind == MeasureKind::norm   ? "norm"
                                                                  : "abs";
      if (!t.observed) {
        std::snprintf(buf, sizeof buf, "    %-14s %-11s %-16s\n", t.measure->name.c_str(), kind,
                      "not observed");
      } else {
        std::snprintf(buf, sizeof buf, "    %-14s %-11s %-16s %12s   %s\n", t.measure->name.c_str(),
                      kind, value(t.max, t.measure->unit).c_str(),
                      format_time_ns(t.max_t_ns).c_str(), value(t.final, t.measure->unit).c_str());
      }
      o << buf;
    }
    const auto ca = cost_ms(cp.a), cb = cost_ms(cp.b);
    o << "    cost per simulated second: ";
    if (ca && cb) {
      std::snprintf(buf, sizeof buf, "%s %.3f ms, %s %.3f ms", an.c_str(), *ca, bn.c_str(), *cb);
      o << buf;
      if (*ca > 0) {
        std::snprintf(buf, sizeof buf, " (%s/%s = %.2f)", bn.c_str(), an.c_str(), *cb / *ca);
        o << buf;
      }
    } else {
      o << "n/a (nothing simulated)";
    }
    o << "\n";
  }
  return o.str();
}

// ---- The plot -----------------------------------------------------------------------------

namespace {

using common::xml_escape;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// A 1-2-5 step giving about `count` intervals over span.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (f * mag >= raw) return f * mag;
  return 10 * mag;
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                         "#9467bd", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string DivergenceStudy::svg() const {
  // Panels: one per listed variable name, in order of first appearance.
  std::vector<std::string> panels;
  for (const Track& t : tracks_)
    if (std::find(panels.begin(), panels.end(), t.measure->name) == panels.end())
      panels.push_back(t.measure->name);

  const double width = 960, left = 84, right = 24, plot_w = width - left - right;
  const double panel_h = 250, plot_h = 190, title_h = 26;

  // Legend: one entry per comparison, wrapped into rows.
  std::ostringstream legend;
  double lx = left, ly = 50;
  for (std::size_t ci = 0; ci < comparisons_.size(); ++ci) {
    const ComparisonPlan& cp = comparisons_[ci];
    const std::string text = cp.spec->name + " (" + names_[static_cast<std::size_t>(cp.a)] +
                             " vs " + names_[static_cast<std::size_t>(cp.b)] + ")";
    const double entry_w = 44 + 7.0 * static_cast<double>(text.size());
    if (lx > left && lx + entry_w > width - right) {
      lx = left;
      ly += 18;
    }
    const char* color = kColors[ci % std::size(kColors)];
    legend << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly - 4) << "\" x2=\"" << num(lx + 24)
           << "\" y2=\"" << num(ly - 4) << "\" stroke=\"" << color << "\" stroke-width=\"2.5\"/>\n"
           << "<text x=\"" << num(lx + 30) << "\" y=\"" << num(ly) << "\">" << xml_escape(text)
           << "</text>\n";
    lx += entry_w;
  }
  const double top = ly + 24;
  const double height = top + panel_h * static_cast<double>(panels.size()) + 8;
  const double t0 = static_cast<double>(scenario_.time.start_ns) / 1e9;
  const double t1 = static_cast<double>(scenario_.time.stop_ns) / 1e9;

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(left) << "\" y=\"24\" font-size=\"16\" font-weight=\"bold\">"
    << xml_escape("Divergence: " + scenario_.name) << "</text>\n";
  o << "<text x=\"" << num(width - right) << "\" y=\"24\" text-anchor=\"end\" fill=\"#555\">"
    << "each point: the largest value of its stretch of steps; o: the maximum</text>\n";
  o << legend.str();

  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const double y0 = top + panel_h * static_cast<double>(pi) + title_h;  // plot area top
    const Track* first = nullptr;
    double lo = HUGE_VAL, hi = 0;
    for (const Track& t : tracks_) {
      if (t.measure->name != panels[pi]) continue;
      if (!first) first = &t;
      for (std::size_t k = 0; k < t.bucket_max.size(); ++k) {
        const double v = t.bucket_max[k];
        if (!t.bucket_filled[k] || !std::isfinite(v) || v <= 0) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    const Measure& m = *first->measure;
    // Decades: from the smallest positive value to the largest, at most 16; zeros and what
    // lies below sit on the floor.
    int dhi = 0, dlo = -16;
    const bool any = hi > 0;
    if (any) {
      dhi = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
      dlo = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
      if (dhi <= dlo) dhi = dlo + 1;
      dlo = std::max(dlo, dhi - 16);
    }
    const auto ypix = [&](double v) {
      const double d = (!(v > 0) ? dlo : std::clamp(std::log10(v), double(dlo), double(dhi)));
      return y0 + plot_h * (dhi - d) / (dhi - dlo);
    };
    const auto xpix = [&](double t) { return left + plot_w * (t - t0) / (t1 - t0); };

    std::string what = m.kind == MeasureKind::attitude ? "angle between the two attitudes"
                       : m.kind == MeasureKind::norm   ? "norm of the difference"
                                                       : "absolute difference";
    if (!m.description.empty()) what += " (" + m.description + ")";
    o << "<text x=\"" << num(left) << "\" y=\"" << num(y0 - 8) << "\" font-size=\"13\">"
      << "<tspan font-weight=\"bold\">" << xml_escape(m.name)
      << "</tspan>: " << xml_escape(what + (m.unit.empty() ? "" : " [" + m.unit + "]"))
      << "</text>\n";
    if (!any)
      o << "<text x=\"" << num(width - right - 6) << "\" y=\"" << num(y0 + 16)
        << "\" text-anchor=\"end\" fill=\"#555\">0 throughout</text>\n";

    // Grid and ticks.
    const int every = (dhi - dlo + 7) / 8;  // at most about 8 labels
    for (int d = dlo; d <= dhi; ++d) {
      const double y = ypix(std::pow(10.0, d));
      o << "<line x1=\"" << num(left) << "\" y1=\"" << num(y) << "\" x2=\"" << num(left + plot_w)
        << "\" y2=\"" << num(y) << "\" stroke=\"#e4e4e4\"/>\n";
      if ((dhi - d) % every == 0)
        o << "<text x=\"" << num(left - 6) << "\" y=\"" << num(y + 4)
          << "\" text-anchor=\"end\">10<tspan dy=\"-6\" font-size=\"9\">" << d
          << "</tspan></text>\n";
    }
    const double step = nice_step(t1 - t0, 10);
    for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9 * step; t += step) {
      const double x = xpix(t);
      char label[32];
      std::snprintf(label, sizeof label, "%g", std::fabs(t) < 1e-12 * step ? 0.0 : t);
      o << "<line x1=\"" << num(x) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(x) << "\" y2=\""
        << num(y0 + plot_h) << "\" stroke=\"#e4e4e4\"/>\n"
        << "<text x=\"" << num(x) << "\" y=\"" << num(y0 + plot_h + 16)
        << "\" text-anchor=\"middle\">" << label << "</text>\n";
    }
    o << "<text x=\"" << num(left + plot_w / 2) << "\" y=\"" << num(y0 + plot_h + 32)
      << "\" text-anchor=\"middle\">time [s]</text>\n";
    o << "<rect x=\"" << num(left) << "\" y=\"" << num(y0) << "\" width=\"" << num(plot_w)
      << "\" height=\"" << num(plot_h) << "\" fill=\"none\" stroke=\"#333\"/>\n";

    // One line per comparison, and a mark at its maximum.
    for (const Track& t : tracks_) {
      if (t.measure->name != panels[pi]) continue;
      const char* color = kColors[static_cast<std::size_t>(t.comparison) % std::size(kColors)];
      // Earlier lines are wider, so one that another covers still shows at its edges.
      const double line_w =
          1.2 +
          0.5 * std::min<double>(4, static_cast<double>(comparisons_.size() - 1 -
                                                        static_cast<std::size_t>(t.comparison)));
      o << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << num(line_w)
        << "\" stroke-linejoin=\"round\" points=\"";
      for (std::size_t k = 0; k < t.bucket_max.size(); ++k) {
        if (!t.bucket_filled[k] || std::isnan(t.bucket_max[k])) continue;
        o << num(xpix(static_cast<double>(t.bucket_t_ns[k]) / 1e9)) << ","
          << num(ypix(t.bucket_max[k])) << " ";
      }
      o << "\"/>\n";
      if (t.observed && std::isfinite(t.max))
        o << "<circle cx=\"" << num(xpix(static_cast<double>(t.max_t_ns) / 1e9)) << "\" cy=\""
          << num(ypix(t.max)) << "\" r=\"3.5\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.5\"/>\n";
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace lifeline::master
