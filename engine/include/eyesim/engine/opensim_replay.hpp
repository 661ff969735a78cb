#pragma once
/// Replay of an OpenSim forward run with eyesim's dynamics (issue #7's cross-check,
/// docs/validation.md §OpenSim cross-check): the imported .osim model is driven open-loop by the
/// run's recorded controls (or by its recorded activations, which isolates the mechanics from the
/// activation dynamics), started from the run's initial state, and its right eye is compared with
/// the recorded coordinates at the recorded times.
#include <array>
#include <string>
#include <vector>

#include "eyesim/engine/eye_model.hpp"
#include "eyesim/engine/osim_import.hpp"
#include "eyesim/engine/storage_file.hpp"
#include "eyesim/engine/validation.hpp"

namespace eyesim {

struct OpenSimReplay {
  bool prescribed_activations = false;
  std::vector<double> time;                        ///< the states table's times [s]
  std::vector<std::array<double, 3>> ours, theirs; ///< the eye's three coordinates, file convention [rad]
  std::array<std::string, 3> coordinate_names;     ///< e.g. r_eye_add_abd
  std::array<double, 3> max_difference_deg{}, rms_difference_deg{}, final_difference_deg{};
  double activation_max_difference = 0;  ///< ours vs the file's activations (0 when prescribed)
  int steps = 0;                          ///< integrator steps
  bool completed = false;                 ///< false if the integrator failed (time then ends early)
};

/// Replays `states` with the imported model of the .osim the run used (model.opensim_names must
/// name the joint, coordinates and muscles) driven by `controls` (excitations), or, with
/// `prescribed_activations`, by the states table's own activation columns. Only the muscled right
/// eye is simulated (ROS2, its default accuracy unless `accuracy` > 0). If the file couples the
/// other globe to it in all three coordinates (UPAT v4: l_q = r_q), the right eye's muscles move
/// both globes in OpenSim, so the replayed globe carries both inertias. Throws InputError if the
/// tables lack the columns.
OpenSimReplay replay_opensim_run(const OsimImport& imported, const StorageTable& controls, const StorageTable& states,
                                 bool prescribed_activations, double accuracy = 0);

/// The cross-check against OpenSim 4.0 on the UPAT v4 model (data/upat/, compiled in): RMS and
/// maximum coordinate differences, final pose, activations — with the run's controls and with its
/// activations prescribed. Rows for `eyesim validate` and tests/validation.
std::vector<ValidationRow> run_opensim_crosscheck();

/// The embedded UPAT v4 model and run (for tests, benchmarks and the docs' plot).
struct UpatReferenceRun {
  OsimImport imported;
  StorageTable controls, states;
};
UpatReferenceRun load_upat_reference_run();

}  // namespace eyesim
