#pragma once
// The Hess requests of the whole-example checks: every example patient, pre-op and each of its
// scenarios, pre-op with the overlay of its first scenario.
#include <optional>
#include <string>
#include <vector>

#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/service_hess.hpp"

namespace eyesim::clinical::test {

/// Calls f(request, "<id> <scenario>") once per example patient and scenario.
template <class F>
void for_each_example_request(F f) {
  for (const std::string& id : builtin_patient_ids()) {
    HessRequest rq;
    rq.patient = load_patient_input(id);
    std::vector<std::string> scenarios = {"pre-op"};
    for (const auto& [name, s] : rq.patient.patient.scenarios) scenarios.push_back(name);
    for (const std::string& scenario : scenarios) {
      rq.scenario = scenario;
      rq.overlay_scenario = scenarios.size() > 1 && scenario == "pre-op" ? std::optional(scenarios[1]) : std::nullopt;
      f(rq, id + " " + scenario);
    }
  }
}

}  // namespace eyesim::clinical::test
