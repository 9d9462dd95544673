#include <utility>

#include "component.h"

namespace lifeline::sdk {

// One place that builds a table row; the type follows from where the value lives.
void Ports::add(std::string name, Causality c, Variability var, std::string unit,
                std::string description, Value start, Binding value, Feedthrough f) {
  static constexpr Type kTypes[] = {Type::real, Type::integer, Type::boolean, Type::string};
  variables_.push_back({std::move(name),
                        kTypes[value.index()],
                        c,
                        var,
                        std::move(unit),
                        std::move(description),
                        std::move(start),
                        {},
                        {},
                        f,
                        value});
}

void Ports::parameter(std::string name, double& v, double start, std::string unit,
                      std::string description, Variability var) {
  add(std::move(name), Causality::parameter, var, std::move(unit), std::move(description), start,
      &v, Feedthrough::none);
}
void Ports::parameter(std::string name, int& v, int start, std::string description,
                      Variability var) {
  add(std::move(name), Causality::parameter, var, {}, std::move(description), start, &v,
      Feedthrough::none);
}
void Ports::parameter(std::string name, bool& v, bool start, std::string description,
                      Variability var) {
  add(std::move(name), Causality::parameter, var, {}, std::move(description), start, &v,
      Feedthrough::none);
}
void Ports::parameter(std::string name, std::string& v, std::string start, std::string description,
                      Variability var) {
  add(std::move(name), Causality::parameter, var, {}, std::move(description), std::move(start), &v,
      Feedthrough::none);
}

void Ports::input(std::string name, double& v, double start, std::string unit,
                  std::string description) {
  add(std::move(name), Causality::input, Variability::continuous, std::move(unit),
      std::move(description), start, &v, Feedthrough::none);
}

// Outputs are calculated, so their start only initialises the storage.
void Ports::output(std::string name, double& v, std::string unit, std::string description,
                   Feedthrough f) {
  add(std::move(name), Causality::output, Variability::continuous, std::move(unit),
      std::move(description), 0.0, &v, f);
}
void Ports::output(std::string name, int& v, std::string description, Feedthrough f) {
  add(std::move(name), Causality::output, Variability::discrete, {}, std::move(description), 0, &v,
      f);
}
void Ports::output(std::string name, bool& v, std::string description, Feedthrough f) {
  add(std::move(name), Causality::output, Variability::discrete, {}, std::move(description), false,
      &v, f);
}

void Ports::local(std::string name, double& v, double start, std::string description) {
  add(std::move(name), Causality::local, Variability::continuous, {}, std::move(description), start,
      &v, Feedthrough::none);
}
void Ports::local(std::string name, int& v, int start, std::string description) {
  add(std::move(name), Causality::local, Variability::discrete, {}, std::move(description), start,
      &v, Feedthrough::none);
}
void Ports::local(std::string name, bool& v, bool start, std::string description) {
  add(std::move(name), Causality::local, Variability::discrete, {}, std::move(description), start,
      &v, Feedthrough::none);
}

void Ports::range(double min, double max) {
  if (variables_.empty()) return;
  variables_.back().min = min;
  variables_.back().max = max;
}

}  // namespace lifeline::sdk
