#pragma once
/// Service request: everything the clinical Hess report shows, assembled (service.hpp for the
/// conventions). Drawing it is reports/'s job (eyesim/reports/hess_report.hpp); nothing here
/// knows about pages or fonts.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "eyesim/clinical/service_hess.hpp"

namespace eyesim::clinical {

struct ReportRequest {
  PatientInput patient;
  std::string scenario = "pre-op";           ///< the plan reported on page 1
  std::optional<std::string> compare_with;   ///< a second scenario for the comparison page
  bool pd_units = true;                      ///< deviations and reading in prism dioptres (else degrees)
};

/// The change of the deviation at one inner-field target from `scenario` to `compare_with`, left
/// eye fixing (right eye plotted), as the comparison page lists it.
struct GazeChange {
  GazeDirection target;             ///< [rad, head frame]
  /// after − before, each converted to the request's unit first: PD (100·tan) when pd_units,
  /// else degrees.
  double hd_change = 0, vd_change = 0;
};

struct ReportData {
  Patient patient;                  ///< as loaded (the report prints its identity and clinical words)
  HessResult hess;                  ///< both charts of `scenario` (default targets), tables, reading
  std::optional<HessResult> comparison;  ///< the same for compare_with
  /// Inner-field targets converged in both, in chart order (empty without a comparison).
  std::vector<GazeChange> change_per_gaze;
  /// Per eye (0 right, 1 left): its disorders, surgeries ("surgery: ...") and the scenario's planned
  /// surgeries ("planned: ...") in clinical words (describe_disorder, describe_surgery).
  std::array<std::vector<std::string>, 2> eye_descriptions;
  /// Per eye (0 right, 1 left): the muscle parameters and innervation that differ from the healthy
  /// reference, in clinical words (describe_parameter_changes in clinical_words.hpp).
  std::array<std::vector<std::string>, 2> parameter_changes;
};

/// Charts the scenario (and the comparison scenario) with both eyes fixing on the default targets
/// and assembles the report's contents. Throws InputError for an unknown scenario ("--scenario")
/// or an edit that cannot be applied (its JSON pointer). Cost: two or four Hess charts (~10 ms).
ReportData run_report_request(const ReportRequest& request);

}  // namespace eyesim::clinical
