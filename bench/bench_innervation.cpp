// Speed of minimum-effort innervation (issue #3): the clinic's fast path (exact active-set QP),
// Ipopt (the solver of record), free torsion, and the OpenEyeSim paper's method — CMA-ES on its
// reward eq. 6 over the same statics — as the baseline, side by side over the nine Hess gaze
// positions (counters: rotation error, Σa, evaluations). docs/benchmarks.md has the figures.
#include <benchmark/benchmark.h>

#include "cmaes.hpp"
#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"

namespace {

using namespace eyesim;
using units::deg_to_rad;
using units::rad_to_deg;

const OculomotorModel& model() {
  static const OculomotorModel m = load_builtin_model(default_model_name());
  return m;
}

// The nine Hess positions of the inner field (15°), right eye, as (az, el) in degrees.
constexpr double kHess[9][2] = {{0, 0},   {15, 0},  {-15, 0},  {0, 15},  {0, -15},
                                {15, 15}, {-15, 15}, {15, -15}, {-15, -15}};

double rotation_error_deg(const FickAngles& a, const FickAngles& b) {
  const double dh = a.h - b.h, dv = a.v - b.v, dt = a.t - b.t;
  return rad_to_deg(std::sqrt(dh * dh + dv * dv + dt * dt));
}

void BM_InnervationActiveSet(benchmark::State& state) {
  const GazeDirection g{deg_to_rad(kHess[state.range(0)][0]), deg_to_rad(kHess[state.range(0)][1])};
  InnervationResult r;
  for (auto _ : state) {
    r = innervate_gaze(model().right, g, TorsionRule::Listing);
    benchmark::DoNotOptimize(r);
  }
  const EquilibriumResult e = solve_equilibrium(model().right, r.activations);
  state.counters["rot_err_deg"] = rotation_error_deg(e.pose, r.target);
  double sum = 0;
  for (Muscle m : kAllMuscles) sum += r.activations[m];
  state.counters["sum_a"] = sum;
}
BENCHMARK(BM_InnervationActiveSet)->DenseRange(0, 8)->Unit(benchmark::kMicrosecond);

void BM_InnervationIpopt(benchmark::State& state) {
  const GazeDirection g{deg_to_rad(kHess[state.range(0)][0]), deg_to_rad(kHess[state.range(0)][1])};
  InnervationOptions o;
  o.solver = InnervationSolver::Ipopt;
  InnervationResult r;
  for (auto _ : state) {
    r = innervate_gaze(model().right, g, TorsionRule::Listing, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["iterations"] = r.iterations;
}
BENCHMARK(BM_InnervationIpopt)->Arg(0)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_InnervationFreeTorsion(benchmark::State& state) {
  const GazeDirection g{deg_to_rad(15), deg_to_rad(15)};
  for (auto _ : state) benchmark::DoNotOptimize(innervate_gaze(model().right, g, TorsionRule::Free));
}
BENCHMARK(BM_InnervationFreeTorsion)->Unit(benchmark::kMicrosecond);

// The seed's method: CMA-ES on q = |r - r0| (deg) + 0.5·Σa, each sample evaluated by static
// equilibrium (the seed used forward simulations, which are slower still), from primary
// position, accepted when q <= 0.5·Σa* + 0.01 (a* = our exact answer: the seed's "acceptance
// threshold" idea with a threshold our answer meets exactly).
void BM_CmaEsBaseline(benchmark::State& state) {
  const GazeDirection g{deg_to_rad(kHess[state.range(0)][0]), deg_to_rad(kHess[state.range(0)][1])};
  const InnervationResult exact = innervate_gaze(model().right, g, TorsionRule::Listing);
  double sum_exact = 0;
  for (Muscle m : kAllMuscles) sum_exact += exact.activations[m];
  const FickAngles target = exact.target;
  auto reward = [&](const Eigen::VectorXd& x) {
    MuscleActivations a;
    double penalty = 0, sum = 0;
    for (int i = 0; i < kNumMuscles; ++i) {
      a.values[i] = std::clamp(x[i], 0.0, 1.0);
      penalty += 100 * std::abs(x[i] - a.values[i]);
      sum += a.values[i];
    }
    const EquilibriumResult e = solve_equilibrium(model().right, a, {}, &target);
    if (!e.converged()) return 1e6;
    return rotation_error_deg(e.pose, target) + 0.5 * sum + penalty;
  };
  bench::CmaEsResult r;
  unsigned seed = 1;
  for (auto _ : state) {
    r = bench::cma_es(reward, Eigen::VectorXd::Constant(kNumMuscles, 0.1), 0.2, 0.5 * sum_exact + 0.01, 60000,
                      seed++);
    benchmark::DoNotOptimize(r);
  }
  MuscleActivations a;
  double sum = 0;
  for (int i = 0; i < kNumMuscles; ++i) sum += (a.values[i] = std::clamp(r.best[i], 0.0, 1.0));
  state.counters["rot_err_deg"] = rotation_error_deg(solve_equilibrium(model().right, a, {}, &target).pose, target);
  state.counters["sum_a"] = sum;
  state.counters["sum_a_exact"] = sum_exact;
  state.counters["evaluations"] = r.evaluations;
  state.counters["accepted"] = r.accepted;
}
BENCHMARK(BM_CmaEsBaseline)->DenseRange(0, 8)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
