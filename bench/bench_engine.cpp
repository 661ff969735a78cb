// Speed goals of the plant (issue: path lengths + gradients for all six muscles <= 1 µs; one
// equilibrium from a warm start <= 20 µs; from primary position to a 30° pose <= 50 µs).
// Results and machine in docs/benchmarks.md. Run: build/bench/bench_engine --benchmark_repetitions=10
#include <benchmark/benchmark.h>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"

namespace {

using namespace eyesim;

const OculomotorModel& model() {
  static const OculomotorModel m = load_builtin_model(default_model_name());
  return m;
}

MuscleActivations uniform(double a) {
  MuscleActivations x;
  for (Muscle m : kAllMuscles) x[m] = a;
  return x;
}

// Lengths, gradients and moment arms of all six muscles at one oblique pose (first order).
void BM_PathLengthsAndGradients(benchmark::State& state) {
  const FickAngles q{units::deg_to_rad(20), units::deg_to_rad(-15), units::deg_to_rad(2)};
  PerMuscle<MusclePath> paths;
  for (auto _ : state) {
    compute_muscle_paths(model().right, q, false, paths);
    benchmark::DoNotOptimize(paths);
  }
}
BENCHMARK(BM_PathLengthsAndGradients);

// The same with second derivatives (what each Newton iteration of statics needs).
void BM_PathLengthsGradientsHessians(benchmark::State& state) {
  const FickAngles q{units::deg_to_rad(20), units::deg_to_rad(-15), units::deg_to_rad(2)};
  PerMuscle<MusclePath> paths;
  for (auto _ : state) {
    compute_muscle_paths(model().right, q, true, paths);
    benchmark::DoNotOptimize(paths);
  }
}
BENCHMARK(BM_PathLengthsGradientsHessians);

// One full statics evaluation (paths, tensions, tissue, gradient, Hessian, potential).
void BM_EvaluateStatics(benchmark::State& state) {
  const FickAngles q{units::deg_to_rad(20), units::deg_to_rad(-15), units::deg_to_rad(2)};
  const MuscleActivations a = uniform(0.2);
  StaticsEvaluation ev;
  for (auto _ : state) {
    evaluate_statics(model().right, a, q, true, ev);
    benchmark::DoNotOptimize(ev);
  }
}
BENCHMARK(BM_EvaluateStatics);

// Warm start: the activations change by 0.01 in two muscles (a step of a sweep or a
// fitting iteration); the previous solution is the guess.
void BM_EquilibriumWarmStart(benchmark::State& state) {
  MuscleActivations a0 = uniform(0.15), a1 = a0;
  a0[Muscle::LR] = 0.5;
  a1[Muscle::LR] = 0.51;
  a1[Muscle::MR] = 0.14;
  const FickAngles guess0 = solve_equilibrium(model().right, a0).pose;
  const FickAngles guess1 = solve_equilibrium(model().right, a1).pose;
  bool flip = false;
  for (auto _ : state) {
    const EquilibriumResult r =
        flip ? solve_equilibrium(model().right, a0, {}, &guess1) : solve_equilibrium(model().right, a1, {}, &guess0);
    flip = !flip;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_EquilibriumWarmStart);

// Cold start from primary position to an equilibrium near 30° of abduction.
void BM_EquilibriumPrimaryTo30deg(benchmark::State& state) {
  MuscleActivations a = uniform(0.1);
  a[Muscle::LR] = 0.75;
  const EquilibriumResult check = solve_equilibrium(model().right, a);
  state.counters["h_deg"] = units::rad_to_deg(check.pose.h);
  state.counters["iterations"] = check.iterations;
  for (auto _ : state) {
    const EquilibriumResult r = solve_equilibrium(model().right, a);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_EquilibriumPrimaryTo30deg);

void BM_LoadBuiltinModel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_builtin_model(default_model_name()));
}
BENCHMARK(BM_LoadBuiltinModel)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
