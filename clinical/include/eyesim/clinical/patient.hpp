#pragma once
/// Patient files, schema "eyesim.patient/1" (docs/clinical.md, docs/patient.schema.json): who the
/// patient is, which model their eyes start from, and per eye the disorders, surgeries and free
/// parameter edits that turn the model into their eyes; named surgery plans (scenarios); optional
/// measured Hess data. Plain data; the edits are applied by patient_eyes() (disorders.hpp).
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/frames.hpp"
#include "eyesim/engine/muscles.hpp"

namespace eyesim::clinical {

/// One disorder. `type` is one of: muscle_palsy, nerve_palsy, ino, duane, restriction, brown,
/// pulley_displacement. Fields not used by the type are left at their defaults.
struct Disorder {
  std::string type;
  std::optional<Muscle> muscle;    ///< muscle_palsy, restriction, pulley_displacement
  std::string nerve;               ///< nerve_palsy: "III", "IV" or "VI"
  std::string division;            ///< nerve_palsy III: "", "superior" or "inferior"
  int duane_type = 0;              ///< duane: 1, 2 or 3
  double severity = 0;             ///< fraction of function lost, [0, 1]
  Vec3 displacement_mm = Vec3::Zero();  ///< pulley_displacement, canonical eye frame (x temporal)
  bool operator==(const Disorder&) const = default;
};

/// One surgical step. `type` is one of: recession, advancement, resection, plication,
/// tangential_shift, transposition, faden.
struct Surgery {
  std::string type;
  std::optional<Muscle> muscle;  ///< all but transposition
  double mm = 0;                 ///< amount in mm (> 0)
  std::string procedure;         ///< transposition: "hummelsheim", "jensen" or "knapp"
  bool operator==(const Surgery&) const = default;
};

/// Free parameter edits of one muscle (all optional; 1 / 0 = unchanged).
struct MuscleEdit {
  double innervation_scale = 1;      ///< gain on the muscle's innervation, [0, 1]
  double contractile_scale = 1;      ///< active force, [0, 3]
  double passive_stiffness_scale = 1;///< passive force, [0, 20]
  double max_force_scale = 1;        ///< both, [0, 3]
  Vec3 origin_shift_mm = Vec3::Zero();     ///< canonical eye frame (x temporal, y anterior, z up)
  Vec3 pulley_shift_mm = Vec3::Zero();
  Vec3 insertion_shift_mm = Vec3::Zero();  ///< then re-projected onto the globe
  double optimal_fiber_length_change_mm = 0;
  double tendon_length_change_mm = 0;
  bool operator==(const MuscleEdit&) const = default;
};

/// What one eye has: disorders, surgeries and edits.
struct EyeSpec {
  std::vector<Disorder> disorders;
  std::vector<Surgery> surgeries;
  std::map<Muscle, MuscleEdit> muscles;
  std::optional<double> globe_radius_mm;
  /// Nerve-command routing, row = muscle, column = command (the healthy agonist command of each
  /// muscle); identity if absent (docs/clinical.md §Innervation routing).
  std::optional<std::array<std::array<double, kNumMuscles>, kNumMuscles>> routing;
  bool operator==(const EyeSpec&) const = default;
};

struct Scenario {
  std::string description;
  std::vector<Surgery> surgeries_right, surgeries_left;  ///< added to the patient's own
  bool operator==(const Scenario&) const = default;
};

struct Patient {
  std::string id;
  std::string name;
  std::string notes;
  std::string model = "openeyesim-2016";
  std::optional<double> ipd_mm;
  EyeSpec right, left;
  std::map<std::string, Scenario> scenarios;
  std::string measured_json;  ///< the "measured" block as JSON text ("" if none), kept verbatim
  const EyeSpec& eye(Side s) const { return s == Side::Right ? right : left; }
  bool operator==(const Patient&) const = default;
};

/// Parses and validates a patient file. Throws InputError whose where() is the JSON pointer of the
/// first bad field ("/eyes/right/surgeries/0/mm") and whose reason says what is wrong. Never
/// crashes on any input. `warnings` (optional) receives clinically unusual but possible values
/// (e.g. a recession beyond Harcourt's limit).
Patient parse_patient_json(const std::string& text, std::vector<std::string>* warnings = nullptr);
/// Reads a file, or a built-in example patient by id (patients/*.json) if `name_or_path` has no '/'
/// and does not end in ".json".
Patient load_patient(const std::string& name_or_path, std::vector<std::string>* warnings = nullptr);
std::vector<std::string> builtin_patient_ids();

/// Canonical JSON text of a patient (stable key order; parse(to_json(p)) == p).
std::string patient_to_json(const Patient& p);
/// Writes atomically: a temporary file in the same directory, fsync, rename. On failure throws
/// WriteError("<path>: <reason>") and leaves any existing file untouched.
void save_patient_file(const std::string& path, const Patient& p);

/// The surgeries of `side` in `scenario` ("" or "pre-op" = none added). Throws InputError
/// ("--scenario") for an unknown name, listing the known ones.
std::vector<Surgery> scenario_surgeries(const Patient& p, const std::string& scenario, Side side);

}  // namespace eyesim::clinical
