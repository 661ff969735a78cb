#pragma once
/// Service request: forward dynamics of a patient's eyes or of a model's (service.hpp for the
/// conventions; docs/model.md §Dynamics, docs/clinical.md §Simulating a patient).
///
/// The gaze commands come from the healthy eyes (the model's, or with a patient each eye's healthy
/// reference) under the clinic's innervation law; a patient's eyes receive them through their
/// innervation maps (route_innervation: palsy gains, Duane routing, INO) — Hering's law, as in the
/// Hess procedure — and move with their own mechanics.
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/clinical/service.hpp"
#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/storage_file.hpp"

namespace eyesim::clinical {

/// A pulse–step saccade (PulseStep) from `from` to `to` [rad, head frame]; each simulated eye's
/// pulse is solved so that it lands (solve_pulse).
struct SaccadeInput {
  GazeDirection from, to;
};
/// Smooth pursuit from `from` to `to` [rad, head frame] at `speed` [rad/s, 1..100 °/s]
/// (make_pursuit_keyframes), starting at t = 50 ms.
struct PursuitInput {
  GazeDirection from, to;
  double speed = units::deg_to_rad(20);
};
/// Gaze commands: steps, ramps, the seed's sequences, a hold (make_gaze_sequence). `distance` [m]
/// of the fixation target for every keyframe: 0 = infinity, else in [0.1, 100] m.
struct GazeSequenceInput {
  std::vector<GazeKeyframe> keys;
  double distance = 0;
};
/// The seed's firing-rate protocol (make_firing_rate_input).
struct FiringRateInput {
  FiringRateProfile profile;
};
/// Muscle excitations (or, with prescribed_activations, activations) from a storage table.
struct StorageInput {
  StorageTable table;
  bool prescribed_activations = false;
  std::string source;  ///< names the table in messages (e.g. "--excitations run.sto")
};
using SimulationInput = std::variant<SaccadeInput, PursuitInput, GazeSequenceInput, FiringRateInput, StorageInput>;

/// Largest |az| and |el| of a simulated gaze command [deg].
inline constexpr double kMaxSimulationGazeDeg = 40;
/// Throws InputError(where, "gaze must be within ±40 degrees") for a gaze beyond it (or NaN).
void check_simulation_gaze(const GazeDirection& gaze, const std::string& where);
/// The OpenEyeSim paper's step and ramp sequences ("fig8": steps [0,0], [12,6], [-18,-6], [24,0],
/// [0,0] every 0.5 s; "fig9": ramps through [0,0], [12,-12], [-18,-6], [24,-6], [0,0]).
/// Throws InputError("sequence") for another name.
std::vector<GazeKeyframe> seed_gaze_sequence(const std::string& name);

/// Band-limited activation noise (add_activation_noise).
struct NoiseInput {
  double sigma = 0;        ///< activation units, [0, 0.2]
  double cutoff_hz = 80;   ///< [0.1, 500] Hz
  unsigned seed = 1;
};

struct SimulateRequest {
  /// The plant: a patient's eyes (with `scenario`), or, without a patient, `model`'s.
  std::optional<PatientInput> patient;
  std::string scenario = "pre-op";
  OculomotorModel model;
  SimulationInput input;
  /// Integrator, accuracy, which eyes, initial pose/activations (prescribed_activations is set
  /// from a StorageInput).
  SimulationOptions options;
  std::optional<double> duration;  ///< [s] in [1 ms, 60 s]; unset: the input's own length + 0.5 s (0.5 s for a saccade)
  double rate = 1000;              ///< output samples per second, [1, 20000]
  std::optional<NoiseInput> noise;
  /// Start from the first row of this states table (read_storage_initial_state) instead of settled.
  std::optional<StorageTable> initial_state;
  std::string initial_state_source;  ///< names it in messages
  /// Progress and notes as they happen (pulse widths, landing warnings, percentage); may be empty.
  std::function<void(const std::string&)> progress;
};

struct SimulateResult {
  /// The model whose eyes gave the commands (a patient's: its base model with the healthy reference
  /// eyes); its names label the outputs (OpenSim names for a .osim model).
  OculomotorModel model;
  bool patient = false;               ///< the plant was a patient's eyes
  bool simulate_right = true, simulate_left = true;
  std::vector<TrajectorySample> trajectory;  ///< t = 0, 1/rate, ...; ends early if the integrator failed
  std::optional<double> failed_at;    ///< [s] the last good time, if the integrator failed
  double duration = 0;                ///< [s] simulated (requested)
};

/// Runs the request. Every check of the request and of the engine's preconditions
/// (check_simulation_options: an integrator that cannot simulate elastic tendons or prescribed
/// activations, an accuracy out of range) happens before any work, as InputError naming the
/// request field ("integrator", "accuracy", "prescribed_activations", "duration", "rate", "noise",
/// "patient") or the patient file's JSON pointer. An integrator failure is `failed_at`, not a throw.
/// Cost: ~50–200 ms per simulated second and eye; a saccade adds 40–70 short runs per eye.
SimulateResult run_simulate_request(const SimulateRequest& request);

}  // namespace eyesim::clinical
