#include "eyesim/engine/opensim_replay.hpp"

#include <cmath>

#include "embedded_reference.hpp"
#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/storage_excitation.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {

OpenSimReplay replay_opensim_run(const OsimImport& imported, const StorageTable& controls, const StorageTable& states,
                                 bool prescribed_activations, double accuracy) {
  OculomotorModel model = imported.model;
  if (imported.muscled_side != Side::Right) throw InputError("model", "the replay drives a muscled right eye");
  int coupled = 0;
  for (const OsimCoupling& c : imported.couplings)
    coupled += c.independent_side == Side::Right && c.dependent_side == Side::Left && c.dependent == c.independent &&
               std::abs(std::abs(c.ratio) - 1) < 1e-12;
  if (coupled == 3) model.right.globe_mass += model.left.globe_mass;  // same radius: I adds with m
  const OpenSimNames& names = model.opensim_names[0];
  if (names.joint.empty()) throw InputError("model", "has no OpenSim names for the right eye (not imported from .osim)");
  OpenSimReplay out;
  out.prescribed_activations = prescribed_activations;
  out.coordinate_names = names.coordinates;
  std::array<size_t, 3> value_column;
  for (int k = 0; k < 3; ++k)
    value_column[k] = states.require_column(names.joint + "/" + names.coordinates[k] + "/value");
  const double to_rad = states.in_degrees ? M_PI / 180 : 1.0;

  const StorageTable& input = prescribed_activations ? states : controls;
  const StorageMuscleColumns cols = find_storage_muscle_columns(
      input, model, prescribed_activations ? "activation" : "excitation", prescribed_activations ? "states" : "controls");
  const StorageMuscleColumns recorded = find_storage_muscle_columns(states, model, "activation", "states");
  const StorageInitialState start = read_storage_initial_state(states, model, "states");

  SimulationOptions so;
  so.simulate_left = false;
  so.prescribed_activations = prescribed_activations;
  if (accuracy > 0) so.accuracy = accuracy;
  so.initial_pose_right = start.pose[0];
  so.initial_activation_right = start.activation[0];
  Simulation sim(model.right, model.left, make_storage_excitation(input, cols, prescribed_activations ? "states" : "controls"), so);

  std::array<double, 3> sum_sq{};
  for (const std::vector<double>& row : states.rows) {
    const double t = row[0];
    if (t > sim.time() && !sim.advance_to(t)) break;
    const EyeSample s = sim.sample().right;
    const double q[3] = {s.pose.h, s.pose.v, s.pose.t};
    std::array<double, 3> mine, file;
    for (int k = 0; k < 3; ++k) {
      mine[k] = q[k] / names.coordinate_scale[k];
      file[k] = to_rad * row[value_column[k]];
      const double d = units::rad_to_deg(std::abs(mine[k] - file[k]));
      out.max_difference_deg[k] = std::max(out.max_difference_deg[k], d);
      sum_sq[k] += d * d;
    }
    for (Muscle m : kAllMuscles)
      out.activation_max_difference =
          std::max(out.activation_max_difference, std::abs(s.activation[m] - row[*recorded.right[m]]));
    out.time.push_back(t);
    out.ours.push_back(mine);
    out.theirs.push_back(file);
  }
  out.completed = out.time.size() == states.rows.size();
  for (int k = 0; k < 3 && !out.time.empty(); ++k) {
    out.rms_difference_deg[k] = std::sqrt(sum_sq[k] / static_cast<double>(out.time.size()));
    out.final_difference_deg[k] = units::rad_to_deg(out.ours.back()[k] - out.theirs.back()[k]);
  }
  out.steps = sim.steps_taken();
  return out;
}

UpatReferenceRun load_upat_reference_run() {
  UpatReferenceRun run;
  for (const detail::EmbeddedFile& f : detail::embedded_reference_files()) {
    const std::string name(f.name);
    if (name == "UPAT_Eye_Model_Passive_Pulleys_v4") run.imported = parse_osim_model(f.text, "data/upat/" + name + ".osim");
    else if (name == "UPAT_Eye_Model_Passive_Pulleys_v4_Controls_v4") run.controls = parse_storage(f.text, "data/upat/" + name + ".sto");
    else if (name == "UPAT_Eye_Model_Passive_Pulleys_v4_States_v4") run.states = parse_storage(f.text, "data/upat/" + name + ".sto");
  }
  return run;
}

std::vector<ValidationRow> run_opensim_crosscheck() {
  const UpatReferenceRun run = load_upat_reference_run();
  std::vector<ValidationRow> rows;
  const std::string source = "OpenSim 4.0 run of UPAT v4 (Filip et al. 2018; data/upat/)";
  for (const bool prescribed : {false, true}) {
    const std::size_t first_row = rows.size();
    const OpenSimReplay r = replay_opensim_run(run.imported, run.controls, run.states, prescribed);
    const std::string mode = prescribed ? "prescribed activations" : "recorded controls";
    const std::string id = prescribed ? "opensim.upat_v4.activations." : "opensim.upat_v4.controls.";
    const std::string note = "issue #7 goal; what limits the agreement: docs/validation.md, OpenSim cross-check";
    for (int k = 0; k < 3; ++k) {
      rows.push_back(make_validation_row(id + r.coordinate_names[k] + ".rms", "UPAT replay (" + mode + "): RMS " + r.coordinate_names[k],
                                         "deg", r.rms_difference_deg[k], 0, 0.2, source, note));
      rows.push_back(make_validation_row(id + r.coordinate_names[k] + ".max", "UPAT replay (" + mode + "): max " + r.coordinate_names[k],
                                         "deg", r.max_difference_deg[k], 0, 0.5, source, note));
    }
    if (!prescribed)
      rows.push_back(make_validation_row(id + "activation.max", "UPAT replay (" + mode + "): max activation difference",
                                         "1", r.activation_max_difference, 0, 0.01, source,
                                         "first-order activation dynamics of Millard2012EquilibriumMuscle"));
    if (!r.completed)  // an integrator failure fails this replay's rows, not the other's
      for (std::size_t i = first_row; i < rows.size(); ++i) rows[i].pass = false;
  }
  // The seed's speed claim, measured on its own OpenSim model: the hardest one-muscle input there is
  // for a temporal saccade (the LR fully excited from rest, every other muscle off), UPAT's v_max
  // rule (900 °/s at the globe) and all.
  {
    const OculomotorModel& m = run.imported.model;
    const ExcitationFunction full_lr = [](double t, MuscleActivations& r, MuscleActivations& l) {
      for (Muscle mu : kAllMuscles) r[mu] = l[mu] = 0;
      if (t >= 0.01) r[Muscle::LR] = l[Muscle::LR] = 1;
    };
    SimulationOptions o;
    o.simulate_left = false;
    double peak = 0;
    for (const auto& s : simulate(m.right, m.left, full_lr, 0.3, 2000, o)) peak = std::max(peak, s.right.w_OE_O.norm());
    ValidationRow r = make_validation_row(
        "opensim.upat_v4.full_lr_peak_speed", "UPAT v4: peak eye speed, LR fully excited from rest", "deg/s",
        units::rad_to_deg(peak), 900, 100,
        "the OpenEyeSim paper: 'rotations up to 900-1000 deg/s' (its v_max rule, v_max*l_opt = 900 deg/s * R)",
        "not a property of the model: the rule sets the unloaded shortening speed, and the loaded, force-velocity "
        "limited muscle turns the eye far slower; why eyesim's default model uses 10 l_opt/s (docs/validation.md)");
    r.informational = true;
    rows.push_back(r);
  }
  apply_known_limitations(rows);
  return rows;
}

}  // namespace eyesim
