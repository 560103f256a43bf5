#pragma once
// The paper's 8-state aircraft model as the independent reference stores it
// (tests/data/aircraft.json: A, B and the state and input names).

#include <smc/core/linear_model.h>
#include <string>
#include <vector>

#include "support/json_matrix.h"
#include "support/reference.h"

namespace smc::test {

inline LinearModel aircraft_model(const nlohmann::json& data) {
  LinearModel m;
  m.A = to_matrix(data["A"]);
  m.B = to_matrix(data["B"]);
  m.state_names = data["state_names"].get<std::vector<std::string>>();
  m.input_names = data["input_names"].get<std::vector<std::string>>();
  return m;
}

inline LinearModel aircraft_model() {
  return aircraft_model(load_json("aircraft.json"));
}

}  // namespace smc::test
