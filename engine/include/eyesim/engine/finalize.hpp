#pragma once
/// The one gate through which an eye model becomes ready for the solvers (DESIGN.md §1, "two
/// gates"): every loader (model JSON, .osim import), mirror_eye_model and the clinic's edits
/// (build_patient_eyes) end with finalize_eye_model. It checks every geometric and muscle
/// invariant the path and muscle models rely on (docs/model.md §Model invariants) and then
/// builds what is derived from the parameters: the four Millard curves of each muscle and the
/// pose-independent path constants.
#include <optional>
#include <string>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// Loaders (model JSON, .osim) project an insertion this close inside the globe onto its surface:
/// rounding in a published table (the seed's LR insertion is 11.994 mm from the centre of a 12 mm
/// globe), not an anatomical claim. Farther inside is refused by finalize_eye_model.
inline constexpr double kInsertionRoundingTolerance = 0.05e-3;  // m

/// Which input of a model an invariant is about, so that a caller can name its own field for it
/// (a model file's "muscles.LR.pulley_mm", a patient's "/eyes/right/muscles/LR/pulley_shift_mm").
enum class ModelField {
  GlobeRadius, GlobeMass, Tissue, ActivationDynamics,  // the eye as a whole (muscle = nullopt)
  Origin, Pulley, Insertion,                           // a muscle's geometry
  OptimalFiberLength, TendonSlackLength, MaxIsometricForce, MaxContractionVelocity,
  ActivationCap, BurstReserve, ForceScales, Curves,
};

/// One broken invariant. `problem` is a clause with the field as its subject, e.g. "lies inside
/// the globe (7.6 mm from its centre, radius 12 mm)" or "is negative (-4.2 mm)".
struct ModelIssue {
  std::optional<Muscle> muscle;
  ModelField field = ModelField::GlobeRadius;
  std::string problem;
  /// "the LR pulley lies inside the globe (...)": the subject named, then the problem.
  std::string describe() const;
};

/// The first invariant `eye` breaks, or nullopt if it has none. Cheap (no allocation unless it
/// finds one): the clinic calls it after every edit to tell which edit broke the model.
/// Invariants (docs/model.md §Model invariants): globe radius and mass positive; tissue
/// coefficients and activation time constants finite, the stiffnesses >= 0 and time constants
/// > 0; per muscle every point finite, the pulley outside the globe and the straight
/// origin–pulley segment clear of it, the insertion on or outside the globe surface; l_opt,
/// F_max, v_max positive; l_ts >= 0 (> 0 with an elastic tendon); the fibre at primary position
/// longer than zero (L_primary − l_ts > 0); activation cap in [0, 1] (0: a complete palsy); burst reserve >= 1; force
/// scales finite and >= 0.
std::optional<ModelIssue> find_model_issue(const EyeModel& eye);

/// Thrown by finalize_eye_model: an InputError whose where() names the field generically
/// ("LR.pulley"); loaders and the clinic catch it and re-throw with their own path.
class ModelInvariantError : public InputError {
 public:
  explicit ModelInvariantError(ModelIssue issue);
  const ModelIssue& issue() const { return issue_; }

 private:
  ModelIssue issue_;
};

/// Checks `eye` (find_model_issue) and builds its derived data: each muscle's curves from its
/// curve parameters (throws ModelInvariantError with field Curves if a parameter set violates the
/// curve constraints) and its path constants. Throws ModelInvariantError on the first broken
/// invariant and then leaves `eye` unchanged.
void finalize_eye_model(EyeModel& eye);

/// Short name of a field for messages and generic paths: "pulley", "tendon slack length", ...
std::string model_field_name(ModelField field);

}  // namespace eyesim
