#pragma once
/// Checks of the engine against published values (DESIGN.md §6; docs/validation.md). Each row
/// is one number computed by eyesim beside the published one; `eyesim validate` prints them and
/// tests/validation asserts them. Later layers append their own rows.
///
/// A row out of tolerance is a failure, unless its id is in the one reviewed table of known
/// limitations (known_limitations(), the same table in docs/validation.md) and it misses in the
/// direction the table states: then it is shown as LIMIT with a note computed from the result and
/// the table's reason. Rows tuned to their own reference (kind Calibration) are shown apart from
/// the validation rows and fail like them: they are regression checks of the calibration.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// What a row's reference is to the model.
enum class RowKind {
  Validation,   ///< an independent published value: nothing in the model was tuned to it
  Calibration,  ///< a value a model parameter was tuned to (docs/model.md says which): a regression check
};
/// "validation" or "calibration".
const char* row_kind_name(RowKind kind);

/// How a row's value misses its reference.
enum class Miss {
  Above,  ///< ours > reference + tolerance (a lower bound never misses above)
  Below,  ///< ours < reference − tolerance, or, for a lower bound, ours <= reference
};

struct ValidationRow {
  std::string id;        ///< stable identifier, e.g. "path_length.MR"
  std::string quantity;  ///< what is compared, in words
  std::string unit;      ///< unit of ours/reference/tolerance
  double ours = 0;
  double reference = 0;
  double tolerance = 0;  ///< pass iff |ours - reference| <= tolerance (a band)
  std::string source;    ///< where the reference value is published
  std::string note;      ///< why this tolerance, or what a failure would mean
  bool pass = false;
  /// Shown for comparison but not a pass/fail check, because the published value is known to be
  /// inconsistent with its own source data; `note` says why (docs/validation.md).
  bool informational = false;
  /// Set only by apply_known_limitations(): the row misses its tolerance, its id is in the
  /// reviewed table and the miss is in the table's direction. Shown as LIMIT, not a failure.
  bool limitation = false;
  RowKind kind = RowKind::Validation;
  /// A lower bound instead of a band: pass iff ours > reference (tolerance unused, 0).
  bool lower_bound = false;
  /// Words for a value above / below the band in the computed miss ("too fast" / "too slow").
  std::string above_word = "above the band";
  std::string below_word = "below the band";
  /// Computed from ours, reference and tolerance when the row does not pass (describe_miss());
  /// empty when it passes.
  std::string miss;
  /// The reviewed reason from known_limitations(); empty unless `limitation`.
  std::string limitation_reason;
};

/// A row whose pass is |ours − reference| <= tolerance (and ours finite).
ValidationRow make_validation_row(std::string id, std::string quantity, std::string unit, double ours,
                                  double reference, double tolerance, std::string source, std::string note);

/// A row whose pass is ours > bound (and ours finite): a one-sided check such as "the tension rises".
ValidationRow make_lower_bound_row(std::string id, std::string quantity, std::string unit, double ours, double bound,
                                   std::string source, std::string note);

/// One entry of the reviewed table of known limitations (docs/validation.md §Known limitations).
struct KnownLimitation {
  std::string_view id;      ///< the row's id
  Miss direction;           ///< the direction of the understood disagreement
  std::string_view reason;  ///< why the model disagrees there (no numbers: those are computed)
};

/// The one reviewed table: every row that may be LIMIT, engine and clinical alike.
std::span<const KnownLimitation> known_limitations();

/// The direction in which `row` misses its tolerance: Below for a failed lower bound, otherwise
/// Above iff ours > reference. Meaningful only for a row that does not pass and whose value is
/// finite (apply_known_limitations() asks only then).
Miss miss_direction(const ValidationRow& row);

/// How the row misses, computed from its numbers, e.g. "too fast by 3.1 deg/s (ours 245.1, band
/// 184 to 242 deg/s)"; "not computed (not a finite number)" for a NaN. Empty if the row passes.
std::string describe_miss(const ValidationRow& row);

/// Classifies `rows` in place: sets `miss` for every row that does not pass, and `limitation` and
/// `limitation_reason` for those whose id is in known_limitations() and whose miss is in the
/// table's direction. Any other row out of tolerance (not informational) stays a failure. Every
/// producer of rows (run_engine_validation, run_opensim_crosscheck, the clinical rows) calls it.
void apply_known_limitations(std::vector<ValidationRow>& rows);

/// True iff the row counts as a failure of `eyesim validate`: it does not pass, is not
/// informational and is not a known limitation.
inline bool is_failure(const ValidationRow& row) { return !row.pass && !row.informational && !row.limitation; }

/// "pass", "FAIL", "LIMIT" or "info".
const char* row_status(const ValidationRow& row);

/// The plant's dominant time constant [s] (Robinson's T1): the time to 63.2 % of the return after
/// the right eye's innervation (tonic law, Listing torsion) steps from the gaze az = 20° (head
/// frame: the right eye abducts) to primary position, simulated for 1.5 s (simulate(), 2000 output
/// steps, right eye only). NaN if the eye never gets there. Throws InputError if a target is out of
/// reach. Reads only `model`; about 0.1 s.
double compute_plant_time_constant(const OculomotorModel& model);

/// Runs the engine's checks on `model` (rows that need data the model lacks are skipped), then
/// apply_known_limitations(). Cost: a few seconds (the main sequence and the plant time constant
/// are simulated).
std::vector<ValidationRow> run_engine_validation(const OculomotorModel& model);

}  // namespace eyesim
