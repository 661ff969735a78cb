// Speed of the dynamics (issue #4 goals: a 250 ms binocular saccade >= 100x faster than real
// time, i.e. <= 2.5 ms; one second of binocular microtremor at 1 kHz output <= 20 ms), per
// integrator. docs/benchmarks.md has the figures.
#include <benchmark/benchmark.h>

#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/opensim_replay.hpp"
#include "eyesim/engine/units.hpp"

namespace {

using namespace eyesim;

const OculomotorModel& model() {
  static const OculomotorModel m = load_builtin_model(default_model_name());
  return m;
}

InnervationOptions law() { return clinic_innervation_law(); }

void BM_BinocularSaccade250ms(benchmark::State& state) {
  // The 10° saccade's pulse, solved once for both eyes (solve_pulses; not part of the timing).
  static const PulseStep p = [] {
    PulseStep q;
    q.to = GazeDirection{units::deg_to_rad(10), 0};
    solve_pulses(model().right, model().left, q, law());
    return q;
  }();
  const ExcitationFunction u = make_pulse_step(model().right, model().left, p, law());
  SimulationOptions o;
  o.integrator = static_cast<IntegratorKind>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(model().right, model().left, u, 0.25, 1000, o));
}
// Arg: IntegratorKind (0 Runge–Kutta–Merson, 2 CPodes, 3 ROS2 = the default), each at its default accuracy.
BENCHMARK(BM_BinocularSaccade250ms)->Arg(3)->Arg(2)->Arg(0)->Unit(benchmark::kMillisecond);

// The same saccade with every tendon elastic (strain 0.049 at F_max, fibre damping 0.1; ROS2).
void BM_BinocularSaccade250msElasticTendons(benchmark::State& state) {
  OculomotorModel m = model();
  for (EyeModel* eye : {&m.right, &m.left})
    for (Muscle mu : kAllMuscles) eye->muscles[mu].rigid_tendon = false;
  PulseStep p;
  p.to = GazeDirection{units::deg_to_rad(10), 0};
  p.pulse_width = 0.0766;
  const ExcitationFunction u = make_pulse_step(m.right, m.left, p, law());
  for (auto _ : state) benchmark::DoNotOptimize(simulate(m.right, m.left, u, 0.25, 1000));
}
BENCHMARK(BM_BinocularSaccade250msElasticTendons)->Unit(benchmark::kMillisecond);

void BM_BinocularMicrotremor1s(benchmark::State& state) {
  const ExcitationFunction hold = make_gaze_sequence(model().right, model().left, {{0, {0, 0}, false}}, law());
  const ExcitationFunction u = add_activation_noise(hold, 0.01, 80, 1, 1.0);
  SimulationOptions o;
  o.integrator = static_cast<IntegratorKind>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(model().right, model().left, u, 1.0, 1000, o));
}
BENCHMARK(BM_BinocularMicrotremor1s)->Arg(3)->Arg(2)->Unit(benchmark::kMillisecond);

// Issue #7: the 1 s UPAT v4 replay of OpenSim's run (right eye; the 759 recorded times sampled
// and compared). Arg 0: recorded controls; 1: recorded activations prescribed.
void BM_UpatReplay1s(benchmark::State& state) {
  static const UpatReferenceRun run = load_upat_reference_run();
  for (auto _ : state)
    benchmark::DoNotOptimize(replay_opensim_run(run.imported, run.controls, run.states, state.range(0) == 1));
}
BENCHMARK(BM_UpatReplay1s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PlantTorque(benchmark::State& state) {
  const MuscleActivations a = innervate_gaze(model().right, {0.2, 0.1}, TorsionRule::Listing, law()).activations;
  for (auto _ : state)
    benchmark::DoNotOptimize(compute_plant_torque(model().right, FickAngles{-0.2, 0.1, 0}, Vec3(1, 0.5, 0.1), a));
}
BENCHMARK(BM_PlantTorque);

// One eye's pulse (width and orthogonal correction) for a 10° saccade: what `simulate --saccade`
// pays per eye before it simulates.
void BM_SolvePulse(benchmark::State& state) {
  PulseStep p;
  p.to = GazeDirection{units::deg_to_rad(10), 0};
  for (auto _ : state) benchmark::DoNotOptimize(solve_pulse(model().right, p, law()));
}
BENCHMARK(BM_SolvePulse)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
