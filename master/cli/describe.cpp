// `lifeline describe FILE.fmu`: what an FMU says about itself (model, capabilities, default
// experiment, variables, direct feedthrough) and whether it imports on this machine.
// `lifeline describe --markdown [FILE.fmu...]`: the same FMUs' interfaces (the project's when
// none is given) as Markdown, the generated part of docs/interfaces.md.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "fmu.h"
#include "number_text.h"
#include "wiring.h"

namespace lifeline::cli {

namespace {

using namespace lifeline::master;

std::string capabilities(const ModelDescription& md) {
  std::vector<std::string> on;
  auto add = [&](bool flag, const char* name) {
    if (flag) on.emplace_back(name);
  };
  add(md.needs_execution_tool, "needsExecutionTool");
  add(md.can_handle_variable_step, "canHandleVariableCommunicationStepSize");
  add(md.can_interpolate_inputs, "canInterpolateInputs");
  add(md.can_run_asynchronously, "canRunAsynchronuously");
  add(md.can_be_instantiated_only_once, "canBeInstantiatedOnlyOncePerProcess");
  add(md.can_not_use_memory_management, "canNotUseMemoryManagementFunctions");
  add(md.can_get_and_set_state, "canGetAndSetFMUstate");
  add(md.can_serialize_state, "canSerializeFMUstate");
  add(md.provides_directional_derivative, "providesDirectionalDerivative");
  if (md.max_output_derivative_order > 0)
    on.push_back("maxOutputDerivativeOrder=" + std::to_string(md.max_output_derivative_order));
  if (on.empty()) return "none";
  std::string out;
  for (const auto& s : on) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string default_experiment(const ModelDescription& md) {
  std::string out;
  auto add = [&](const char* name, const std::optional<double>& v, const char* unit) {
    if (v)
      out += (out.empty() ? "" : ", ") + std::string(name) + " " + common::number_text(*v) + unit;
  };
  add("start", md.start_time, " s");
  add("stop", md.stop_time, " s");
  add("step", md.step_size, " s");
  add("tolerance", md.tolerance, "");
  return out.empty() ? "none" : out;
}

void print_variables(const ModelDescription& md) {
  constexpr std::size_t kColumns = 8;
  using Row = std::array<std::string, kColumns>;
  std::vector<Row> rows;
  rows.push_back({"name", "vr", "type", "causality", "variability", "initial", "unit", "start"});
  for (const auto& v : md.variables) {
    std::string start = v.start ? *v.start : "";
    if (v.start && v.type == VarType::string) start = "\"" + start + "\"";
    rows.push_back({v.name, std::to_string(v.vr), std::string(to_string(v.type)),
                    std::string(to_string(v.causality)), std::string(to_string(v.variability)),
                    std::string(to_string(v.initial)), v.unit, start});
  }
  std::array<std::size_t, kColumns> width{};
  for (const auto& r : rows)
    for (std::size_t c = 0; c < kColumns; ++c) width[c] = std::max(width[c], r[c].size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::string line = "  ";
    for (std::size_t c = 0; c < kColumns; ++c) {
      line += rows[i][c];
      line.append(width[c] - rows[i][c].size() + 2, ' ');
    }
    line += i == 0 ? "description" : md.variables[i - 1].description;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    fmt::print("{}\n", line);
  }
}

void print_feedthrough(const ModelDescription& md) {
  bool any_output = false;
  for (const auto& v : md.variables) {
    if (v.causality != Causality::output) continue;
    any_output = true;
    std::string what;
    if (!md.has_feedthrough(v)) {
      what = "no direct feedthrough";
    } else {
      const OutputDependencies* deps = nullptr;
      for (const auto& o : md.outputs)
        if (o.index == v.index) deps = &o;
      if (!deps || deps->all) {
        what = "depends directly on all inputs (no dependencies listed)";
      } else {
        for (int i : deps->depends_on) {
          const auto& d = md.variables[static_cast<std::size_t>(i - 1)];
          if (d.causality == Causality::input) what += (what.empty() ? "" : ", ") + d.name;
        }
        what = "depends directly on " + what;
      }
    }
    fmt::print("  {}: {}\n", v.name, what);
  }
  if (!any_output) fmt::print("  (the FMU has no outputs)\n");
}

// The FMU's model description, or nothing when it cannot be read (the error printed).
std::optional<ModelDescription> read_or_report(const std::string& file) {
  try {
    return read_model_description(file);
  } catch (const std::exception& e) {
    fmt::print(stderr, "lifeline describe: error: {}\n", e.what());
    return std::nullopt;
  }
}

int describe(const std::string& file) {
  const std::optional<ModelDescription> read = read_or_report(file);
  if (!read) return 1;
  const ModelDescription& md = *read;
  // Only the XML so far: now see whether the binary imports here too.
  std::string binary = "binaries/linux64/" + md.model_identifier + ".so";
  std::string import_error;
  try {
    auto fmu = Fmu::load(file);
    binary += ": loads, exports all 34 FMI 2.0 co-simulation functions";
  } catch (const std::exception& e) {
    import_error = e.what();
    binary += ": cannot be imported (see below)";
  }

  fmt::print("FMU            {}\n", file);
  fmt::print("Model          {} (modelIdentifier {})\n", md.model_name, md.model_identifier);
  if (!md.description.empty()) fmt::print("Description    {}\n", md.description);
  fmt::print("GUID           {}\n", md.guid);
  fmt::print("FMI version    {} co-simulation\n", md.fmi_version);
  fmt::print("Generated by   {}\n",
             md.generation_tool.empty() ? "(not stated)" : md.generation_tool);
  fmt::print("Capabilities   {}\n", capabilities(md));
  fmt::print("Default run    {}\n", default_experiment(md));
  fmt::print("Binary         {}\n", binary);
  fmt::print("\nVariables ({})\n", md.variables.size());
  print_variables(md);
  fmt::print("\nDirect feedthrough (ModelStructure)\n");
  print_feedthrough(md);
  if (!import_error.empty()) {
    fmt::print(stderr, "lifeline describe: error: {}\n", import_error);
    return 1;
  }
  return 0;
}

// Text for Markdown, in a table cell or not: what would end a cell or start markup, escaped.
std::string markdown_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|' || c == '\\' || c == '*' || c == '`') out += '\\';
    if (c == '<')
      out += "&lt;";
    else
      out += c;
  }
  return out;
}

// One FMU's section of docs/interfaces.md: its name and description, its default experiment,
// and a table of its variables in the model description's order.
std::string markdown_section(const ModelDescription& md, const std::string& file_name) {
  std::string out = "## " + md.model_name + "\n\n";
  if (!md.description.empty()) out += markdown_text(md.description) + "\n\n";
  out += "`" + file_name + "` (modelIdentifier `" + md.model_identifier + "`), " +
         std::to_string(md.variables.size()) +
         " variables; default experiment: " + default_experiment(md) + ".\n\n";
  out += "| name | causality | variability | type | unit | start | description |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const auto& v : md.variables) {
    std::string start = v.start ? *v.start : "";
    if (v.start && v.type == VarType::string) start = "\"" + start + "\"";
    out += "| `" + v.name + "` | " + std::string(to_string(v.causality)) + " | " +
           std::string(to_string(v.variability)) + " | " + std::string(to_string(v.type)) + " | " +
           markdown_text(v.unit) + " | " + markdown_text(start) + " | " +
           markdown_text(v.description) + " |\n";
  }
  return out;
}

// The FMUs a plain `describe --markdown` documents: the project's, in the order of
// docs/interfaces.md (LIFELINE_PROJECT_FMUS, from the build).
std::vector<std::string> project_fmus() {
  std::vector<std::string> files;
  const std::string names = LIFELINE_PROJECT_FMUS;
  for (std::size_t begin = 0; begin < names.size();) {
    const std::size_t end = std::min(names.find(',', begin), names.size());
    files.push_back((builtin_fmu_dir() / (names.substr(begin, end - begin) + ".fmu")).string());
    begin = end + 1;
  }
  return files;
}

int describe_markdown(std::vector<std::string> files) {
  if (files.empty()) files = project_fmus();
  std::string out;
  for (const auto& file : files) {
    const std::optional<ModelDescription> md = read_or_report(file);
    if (!md) return 1;
    out += (out.empty() ? "" : "\n") +
           markdown_section(*md, std::filesystem::path(file).filename().string());
  }
  fmt::print("{}", out);
  return 0;
}

}  // namespace

void add_describe_command(CLI::App& app, int& exit_code) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto markdown = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand(
      "describe",
      "Show an FMU's model information, capabilities, default experiment, variables and "
      "direct feedthrough, and check that it imports here (exit 1 if not)");
  cmd->add_option("fmu", *files,
                  "the FMU: a .fmu archive or an unpacked folder (with --markdown, any number; "
                  "none: the project's)");
  cmd->add_flag("--markdown", *markdown,
                "write the FMUs' names, descriptions and variable tables as Markdown "
                "(docs/interfaces.md; tools/interfaces-doc regenerates it)");
  cmd->callback([files, markdown, &exit_code] {
    if (*markdown) {
      exit_code = describe_markdown(*files);
    } else if (files->size() != 1) {
      fmt::print(stderr, "lifeline describe: error: give one FMU (or --markdown for several)\n");
      exit_code = 1;
    } else {
      exit_code = describe(files->front());
    }
  });
}

}  // namespace lifeline::cli
