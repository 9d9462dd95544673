// The FMI 2.0 names that the exporter (components/sdk) and the importer (master/) both spell:
// a ScalarVariable's causality, variability, initial and type as modelDescription.xml writes
// them (FMI 2.0 section 2.2.7), the default of `initial`, the status codes' names and the log
// categories. One table each, so that what one side writes the other reads.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "fmi2.h"

namespace lifeline::fmi {

enum class Causality { parameter, calculated_parameter, input, output, local, independent };
enum class Variability { constant, fixed, tunable, discrete, continuous };
// none: no `initial` applies (inputs and the independent variable).
enum class Initial { none, exact, approx, calculated };
// The ScalarVariable's type element.
enum class Type { real, integer, boolean, string, enumeration };

// In the order of each enum.
inline constexpr std::array<std::string_view, 6> kCausalityNames{
    "parameter", "calculatedParameter", "input", "output", "local", "independent"};
inline constexpr std::array<std::string_view, 5> kVariabilityNames{"constant", "fixed", "tunable",
                                                                   "discrete", "continuous"};
inline constexpr std::array<std::string_view, 4> kInitialNames{"", "exact", "approx", "calculated"};
inline constexpr std::array<std::string_view, 5> kTypeNames{"Real", "Integer", "Boolean", "String",
                                                            "Enumeration"};
// fmi2OK ... fmi2Pending, by value.
inline constexpr std::array<std::string_view, 6> kStatusNames{
    "fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"};
// The standard's log categories (section 2.2.4), as an FMU declares them.
inline constexpr std::array<std::string_view, 5> kLogCategories{
    "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"};

constexpr const auto& names_of(Causality) {
  return kCausalityNames;
}
constexpr const auto& names_of(Variability) {
  return kVariabilityNames;
}
constexpr const auto& names_of(Initial) {
  return kInitialNames;
}
constexpr const auto& names_of(Type) {
  return kTypeNames;
}

// The modelDescription.xml spelling ("calculatedParameter", "Real"); "" for Initial::none.
template <class E>
requires requires(E e) {
  names_of(e);
}
constexpr std::string_view to_string(E value) {
  const auto& names = names_of(value);
  const auto i = static_cast<std::size_t>(value);
  return i < names.size() ? names[i] : "?";
}

// The reverse: nullopt for a name the standard does not have (the empty one included).
template <class E>
constexpr std::optional<E> parse(std::string_view text) {
  const auto& names = names_of(E{});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!text.empty() && names[i] == text) return static_cast<E>(i);
  return std::nullopt;
}

// "fmi2Error"; "" for a value that is no fmi2Status.
constexpr std::string_view status_name(fmi2Status status) {
  const auto i = static_cast<std::size_t>(status);
  return i < kStatusNames.size() ? kStatusNames[i] : "";
}

// The table of section 2.2.7: `initial` when the XML leaves it out.
constexpr Initial default_initial(Causality c, Variability v) {
  switch (c) {
    case Causality::parameter:
      return Initial::exact;
    case Causality::calculated_parameter:
      return Initial::calculated;
    case Causality::input:
    case Causality::independent:
      return Initial::none;
    case Causality::output:
    case Causality::local:
      return v == Variability::constant ? Initial::exact : Initial::calculated;
  }
  return Initial::none;
}

}  // namespace lifeline::fmi
