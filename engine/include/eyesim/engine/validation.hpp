#pragma once
/// Checks of the engine against published values (DESIGN.md §6; docs/validation.md). Each row
/// is one number computed by eyesim beside the published one; `eyesim validate` prints them and
/// tests/validation asserts them. Later layers append their own rows.
#include <string>
#include <vector>

#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

struct ValidationRow {
  std::string id;        ///< stable identifier, e.g. "path_length.MR"
  std::string quantity;  ///< what is compared, in words
  std::string unit;      ///< unit of ours/reference/tolerance
  double ours = 0;
  double reference = 0;
  double tolerance = 0;  ///< pass iff |ours - reference| <= tolerance
  std::string source;    ///< where the reference value is published
  std::string note;      ///< why this tolerance, or what a failure would mean
  bool pass = false;
  /// Shown for comparison but not a pass/fail check, because the published value is known to be
  /// inconsistent with its own source data; `note` says why (docs/validation.md).
  bool informational = false;
  /// A disagreement with physiology that we understand and have written down but not fixed
  /// (a known limitation of the model); shown as LIMIT, not counted as a failure. `note` says why.
  bool limitation = false;
};

/// A row whose pass is |ours − reference| <= tolerance (and ours finite).
ValidationRow make_validation_row(std::string id, std::string quantity, std::string unit, double ours,
                                  double reference, double tolerance, std::string source, std::string note);

/// Runs the engine's checks on `model` (rows that need data the model lacks are skipped).
std::vector<ValidationRow> run_engine_validation(const OculomotorModel& model);

}  // namespace eyesim
