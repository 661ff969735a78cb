#include <cmath>
#include <cstdio>

#include "eyesim/clinical/service_simulate.hpp"
#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/storage_excitation.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::deg_to_rad;

// Each simulated eye's own pulse (an eye that is not simulated needs none), written into `p`.
void solve_saccade_pulses(const OculomotorModel& model, const SimulationOptions& so, PulseStep& p,
                          const InnervationOptions& law, const std::function<void(const std::string&)>& say) {
  say("solving the pulse widths...");
  std::string widths;
  for (const Side side : {Side::Right, Side::Left}) {
    if (!(side == Side::Right ? so.simulate_right : so.simulate_left)) continue;
    const PulseSolution solved = solve_pulse(model.eye(side), p, law);
    (side == Side::Right ? p.pulse_width : p.left_pulse_width) = solved.width;
    (side == Side::Right ? p.orthogonal_correction : p.left_orthogonal_correction) = solved.orthogonal_correction;
    char b[64];
    std::snprintf(b, sizeof b, "%s%.1f ms (%s eye)", widths.empty() ? "" : ", ", units::s_to_ms(solved.width),
                  std::string(side_name(side)).c_str());
    widths += b;
    const double miss = units::rad_to_deg(std::hypot(solved.along_error, solved.across_error));
    if (miss > 0.5) {
      std::snprintf(b, sizeof b, "%.1f", miss);
      say("warning: the " + std::string(side_name(side)) + " eye's saccade could not be landed: it stops " + b +
          " deg from the target and then drifts towards it");
    }
  }
  char b[160];
  std::snprintf(b, sizeof b, "burst height %.2f, pulse %s", compute_burst_height(p), widths.c_str());
  say(b);
}

// The commands of the input for `model`'s (healthy) eyes, and the input's own duration [s].
ExcitationFunction make_commands(const SimulateRequest& rq, const OculomotorModel& model, const SimulationOptions& so,
                                 double& duration, const std::function<void(const std::string&)>& say) {
  const InnervationOptions law = clinic_innervation_law();
  duration = 0.5;
  if (const auto* s = std::get_if<SaccadeInput>(&rq.input)) {
    PulseStep p;
    p.from = s->from;
    p.to = s->to;
    solve_saccade_pulses(model, so, p, law, say);
    return make_pulse_step(model.right, model.left, p, law);
  }
  if (const auto* st = std::get_if<StorageInput>(&rq.input)) {
    const StorageMuscleColumns cols = find_storage_muscle_columns(
        st->table, model, st->prescribed_activations ? "activation" : "excitation", st->source);
    for (const std::string& note : cols.notes) say(note);
    duration = st->table.rows.back()[0];
    // With a patient the table holds commands for the healthy reference eyes (`model` here).
    return make_storage_excitation(st->table, cols, st->source, max_storage_input(model));
  }
  if (const auto* f = std::get_if<FiringRateInput>(&rq.input)) {
    duration = f->profile.time.back();
    return make_firing_rate_input(f->profile);
  }
  std::vector<GazeKeyframe> keys;
  double distance = 0;
  if (const auto* pu = std::get_if<PursuitInput>(&rq.input)) {
    keys = make_pursuit_keyframes(pu->from, pu->to, pu->speed);
  } else {
    const auto& g = std::get<GazeSequenceInput>(rq.input);
    keys = g.keys;
    distance = g.distance;
  }
  for (auto& k : keys) k.distance = distance;
  duration = keys.back().time + 0.5;
  return make_gaze_sequence(model.right, model.left, keys, law, 0.005, model.interpupillary_distance);
}

// Checks of the request that need no model, so that nothing is computed for a bad request.
void check_request(const SimulateRequest& rq) {
  require_in_range(rq.rate, 1, 20000, "rate");
  if (rq.duration) require_in_range(*rq.duration, 1e-3, 60, "duration");
  if (rq.noise) {
    require_in_range(rq.noise->sigma, 0, 0.2, "noise");
    require_in_range(rq.noise->cutoff_hz, 0.1, 500, "noise_cutoff");
  }
  if (const auto* s = std::get_if<SaccadeInput>(&rq.input)) {
    check_simulation_gaze(s->from, "from");
    check_simulation_gaze(s->to, "to");
  } else if (const auto* p = std::get_if<PursuitInput>(&rq.input)) {
    check_simulation_gaze(p->from, "from");
    check_simulation_gaze(p->to, "to");
    require_in_range(units::rad_to_deg(p->speed), 1, 100, "speed");
  } else if (const auto* g = std::get_if<GazeSequenceInput>(&rq.input)) {
    if (g->keys.empty()) throw InputError("steps", "needs at least one gaze keyframe");
    for (size_t i = 0; i < g->keys.size(); ++i) check_simulation_gaze(g->keys[i].gaze, "steps/" + std::to_string(i));
    if (g->distance != 0) require_in_range(g->distance, 0.1, 100, "distance");
  } else if (const auto* st = std::get_if<StorageInput>(&rq.input)) {
    if (st->prescribed_activations && rq.patient)
      throw InputError("prescribed_activations",
                       "cannot be combined with a patient (a patient's innervation acts on excitations)");
  }
}

}  // namespace

void check_simulation_gaze(const GazeDirection& g, const std::string& where) {
  const double limit = deg_to_rad(kMaxSimulationGazeDeg);
  if (!(std::abs(g.az) <= limit && std::abs(g.el) <= limit)) throw InputError(where, "gaze must be within ±40 degrees");
}

std::vector<GazeKeyframe> seed_gaze_sequence(const std::string& name) {
  // OpenEyeSim paper, 'Response to ramp- and step-function inputs': positions [h; v] deg.
  const double fig8[5][2] = {{0, 0}, {12, 6}, {-18, -6}, {24, 0}, {0, 0}};
  const double fig9[5][2] = {{0, 0}, {12, -12}, {-18, -6}, {24, -6}, {0, 0}};
  if (name != "fig8" && name != "fig9") throw InputError("sequence", "must be fig8 or fig9");
  const auto& p = name == "fig8" ? fig8 : fig9;
  std::vector<GazeKeyframe> keys;
  for (int i = 0; i < 5; ++i)
    keys.push_back({0.5 * i, {deg_to_rad(p[i][0]), deg_to_rad(p[i][1])}, name == "fig9" && i > 0});
  return keys;
}

SimulateResult run_simulate_request(const SimulateRequest& rq) {
  const auto say = [&](const std::string& s) {
    if (rq.progress) rq.progress(s);
  };
  check_request(rq);
  SimulationOptions so = rq.options;
  const auto* storage = std::get_if<StorageInput>(&rq.input);
  so.prescribed_activations = storage && storage->prescribed_activations;
  // The commands come from `model`: the given model, or the patient's base model with each eye's
  // healthy reference; the plant is `model` too, or the patient's eyes.
  std::optional<PatientEyes> patient;
  if (rq.patient) patient = build_patient_eyes(rq.patient->patient, rq.scenario);
  SimulateResult out;
  out.model = patient ? patient->base : rq.model;
  if (patient) out.model.right = patient->right.reference, out.model.left = patient->left.reference;
  const EyeModel& plant_right = patient ? patient->right.model : out.model.right;
  const EyeModel& plant_left = patient ? patient->left.model : out.model.left;
  check_simulation_options(plant_right, plant_left, so);
  out.patient = patient.has_value();
  out.simulate_right = so.simulate_right;
  out.simulate_left = so.simulate_left;

  double own_duration = 0.5;
  ExcitationFunction u = make_commands(rq, out.model, so, own_duration, say);
  out.duration = rq.duration.value_or(own_duration);
  if (rq.noise) u = add_activation_noise(u, rq.noise->sigma, rq.noise->cutoff_hz, rq.noise->seed, out.duration);
  if (rq.initial_state) {
    const StorageInitialState start = read_storage_initial_state(*rq.initial_state, out.model, rq.initial_state_source);
    if (!start.pose[0] && !start.pose[1]) throw InputError(rq.initial_state_source, "has no coordinate columns");
    // An eye without columns starts as the mirror image of the other (conjugate).
    so.initial_pose_right = start.pose[0] ? start.pose[0] : start.pose[1];
    so.initial_pose_left = start.pose[1] ? start.pose[1] : start.pose[0];
    so.initial_activation_right = start.activation[0];
    so.initial_activation_left = start.activation[1];
  }
  if (patient)  // Hering's law: each eye's healthy command through its own innervation map
    u = [base = std::move(u), &eyes = *patient](double t, MuscleActivations& r, MuscleActivations& l) {
      base(t, r, l);
      r = route_innervation(eyes.right, r, true);
      l = route_innervation(eyes.left, l, true);
    };
  Simulation sim(plant_right, plant_left, u, so);
  out.trajectory.push_back(sim.sample());
  const int n = static_cast<int>(std::floor(out.duration * rq.rate + 1e-9));
  for (int i = 1; i <= n; ++i) {
    if (!sim.advance_to(i / rq.rate)) {
      out.failed_at = sim.time();
      break;
    }
    out.trajectory.push_back(sim.sample());
    if (n >= 5000 && i % (n / 10) == 0) say(std::to_string(100 * i / n) + "%");
  }
  return out;
}

}  // namespace eyesim::clinical
