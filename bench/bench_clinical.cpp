// Speed of the clinic (issue #5): the full binocular Hess (2 charts × 17 targets) and the
// nine-point charts, one core, for a normal and a palsied patient; building a patient's eyes.
#include <benchmark/benchmark.h>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/reports/hess_chart.hpp"
#include "eyesim/reports/hess_report.hpp"

namespace {

using namespace eyesim;
using namespace eyesim::clinical;

void BM_BuildPatientEyes(benchmark::State& state) {
  const Patient p = load_patient("r-esotropia-plan");
  for (auto _ : state) benchmark::DoNotOptimize(build_patient_eyes(p, "post-op"));
}
BENCHMARK(BM_BuildPatientEyes)->Unit(benchmark::kMicrosecond);

void hess(benchmark::State& state, const char* id, bool full) {
  const PatientEyes eyes = build_patient_eyes(load_patient(id), "");
  const auto targets = full ? default_hess_targets() : nine_position_targets();
  for (auto _ : state) benchmark::DoNotOptimize(compute_hess(eyes, targets));
  state.counters["points"] = 2.0 * targets.size();
}
void BM_HessFull_Normal(benchmark::State& s) { hess(s, "normal", true); }
void BM_HessFull_VIPalsy(benchmark::State& s) { hess(s, "r-vi-palsy", true); }
void BM_HessNine_Normal(benchmark::State& s) { hess(s, "normal", false); }
void BM_HessNine_VIPalsy(benchmark::State& s) { hess(s, "r-vi-palsy", false); }
BENCHMARK(BM_HessFull_Normal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HessFull_VIPalsy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HessNine_Normal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HessNine_VIPalsy)->Unit(benchmark::kMillisecond);

// Drawing a computed two-chart Hess (issue #6 goal: SVG <= 5 ms).
void BM_HessChartRender(benchmark::State& state) {
  const auto charts = compute_hess(build_patient_eyes(load_patient("r-vi-palsy"), ""), default_hess_targets());
  const auto format = static_cast<reports::ImageFormat>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(reports::render_hess_charts(charts, {}, format));
}
BENCHMARK(BM_HessChartRender)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The full report PDF including the Hess computation of both scenarios (issue #6 goal <= 300 ms).
void BM_HessReportPdf(benchmark::State& state) {
  const Patient p = load_patient("r-esotropia-plan");
  reports::ReportOptions o;
  o.date = "2026-12-12";
  o.compare_with = "post-op";
  for (auto _ : state) benchmark::DoNotOptimize(reports::render_hess_report(p, o));
}
BENCHMARK(BM_HessReportPdf)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
