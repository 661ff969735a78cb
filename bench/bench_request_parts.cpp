// Where the CPU of one Hess request, one batch line and one anatomy frame goes (issue 14 and 16
// speed goals, docs/benchmarks.md §Request breakdown): each stage of the request path timed on its
// own, one core, for the VI palsy example (the bench_web body's patient).
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/clinical/prepared_model.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service.hpp"
#include "eyesim/clinical/service_batch.hpp"
#include "eyesim/clinical/service_hess.hpp"
#include "eyesim/clinical/service_render.hpp"
#include "eyesim/engine/finalize.hpp"
#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/load_model.hpp"
#include "eyesim/render/anatomy_view.hpp"
#include "eyesim/render/png.hpp"

namespace {

using namespace eyesim;
using namespace eyesim::clinical;

const char* kPatient = "r-vi-palsy";

std::string patient_text() { return *builtin_patient_text(kPatient); }

// The built-in model parsed from its embedded JSON (both eyes, curves built): every request does it.
void BM_Part_LoadModel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_model(""));
}
BENCHMARK(BM_Part_LoadModel)->Unit(benchmark::kMicrosecond);

// The patient file's text to a Patient (+ warnings), as POST /api/hess does with its body.
void BM_Part_ParsePatient(benchmark::State& state) {
  const std::string text = patient_text();
  for (auto _ : state) benchmark::DoNotOptimize(parse_patient_input(text));
}
BENCHMARK(BM_Part_ParsePatient)->Unit(benchmark::kMicrosecond);

// One eye's healthy primary-position command (u0 of build_patient_eyes), done once per eye.
void BM_Part_ReferenceCommand(benchmark::State& state) {
  const OculomotorModel m = load_model("");
  for (auto _ : state)
    benchmark::DoNotOptimize(min_effort_innervation(m.right, FickAngles{}, clinic_innervation_law()));
}
BENCHMARK(BM_Part_ReferenceCommand)->Unit(benchmark::kMicrosecond);

// finalize_eye_model of an eye whose curves are built (the path constants and the checks).
void BM_Part_FinalizeEye(benchmark::State& state) {
  const OculomotorModel m = load_model("");
  for (auto _ : state) {
    EyeModel e = m.right;
    finalize_eye_model(e);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_Part_FinalizeEye)->Unit(benchmark::kMicrosecond);

// Both eyes of the patient (includes LoadModel and two ReferenceCommands).
void BM_Part_BuildPatientEyes(benchmark::State& state) {
  const Patient p = parse_patient_input(patient_text()).patient;
  for (auto _ : state) benchmark::DoNotOptimize(build_patient_eyes(p, "pre-op"));
}
BENCHMARK(BM_Part_BuildPatientEyes)->Unit(benchmark::kMicrosecond);

// Both charts of 17 points on built eyes.
void BM_Part_ComputeHess(benchmark::State& state) {
  const PatientEyes eyes = build_patient_eyes(parse_patient_input(patient_text()).patient, "pre-op");
  const auto targets = default_hess_targets();
  for (auto _ : state) benchmark::DoNotOptimize(compute_hess(eyes, targets));
}
BENCHMARK(BM_Part_ComputeHess)->Unit(benchmark::kMicrosecond);

// The charts plus tables and reading (chart_patient_eyes), on built eyes.
void BM_Part_ChartPatientEyes(benchmark::State& state) {
  HessRequest rq;
  rq.patient = parse_patient_input(patient_text());
  const PatientEyes eyes = build_patient_eyes(rq.patient.patient, "pre-op");
  for (auto _ : state) benchmark::DoNotOptimize(chart_patient_eyes(eyes, rq));
}
BENCHMARK(BM_Part_ChartPatientEyes)->Unit(benchmark::kMicrosecond);

// The whole service call of POST /api/hess after the body is parsed.
void BM_Part_RunHessRequest(benchmark::State& state) {
  HessRequest rq;
  rq.patient = parse_patient_input(patient_text());
  for (auto _ : state) benchmark::DoNotOptimize(run_hess_request(rq));
}
BENCHMARK(BM_Part_RunHessRequest)->Unit(benchmark::kMicrosecond);

// The `hess --json` text of the result, and the batch line's re-parse of that text.
void BM_Part_WriteHessJson(benchmark::State& state) {
  HessRequest rq;
  rq.patient = parse_patient_input(patient_text());
  const HessResult r = run_hess_request(rq);
  for (auto _ : state) benchmark::DoNotOptimize(write_hess_json(r));
}
BENCHMARK(BM_Part_WriteHessJson)->Unit(benchmark::kMicrosecond);

void BM_Part_ReparseHessJson(benchmark::State& state) {
  HessRequest rq;
  rq.patient = parse_patient_input(patient_text());
  const std::string text = write_hess_json(run_hess_request(rq));
  for (auto _ : state) benchmark::DoNotOptimize(nlohmann::json::parse(text).dump());
}
BENCHMARK(BM_Part_ReparseHessJson)->Unit(benchmark::kMicrosecond);

// One whole batch line by id (parse, load the example, build, chart, serialize).
void BM_Part_BatchLine(benchmark::State& state) {
  const std::string line = std::string(R"({"patient_id": ")") + kPatient + "\"}";
  for (auto _ : state) benchmark::DoNotOptimize(run_batch_line(BatchCommand::Hess, line, 1));
}
BENCHMARK(BM_Part_BatchLine)->Unit(benchmark::kMicrosecond);

// The anatomy frame's stages: the Hess point placing both eyes, the 640×480 render, the PNG.
void BM_Part_AnatomyHessPoint(benchmark::State& state) {
  const PatientEyes eyes = build_patient_eyes(parse_patient_input(patient_text()).patient, "pre-op");
  const HessTarget t{"render", {units::deg_to_rad(12), units::deg_to_rad(-5)}};
  for (auto _ : state) benchmark::DoNotOptimize(compute_hess_point(eyes, Side::Right, t));
}
BENCHMARK(BM_Part_AnatomyHessPoint)->Unit(benchmark::kMicrosecond);

render::Image anatomy_image(const PatientEyes& eyes) {
  std::array<render::AnatomyEye, 2> ae;
  for (const Side side : {Side::Right, Side::Left}) {
    const size_t i = side == Side::Right ? 0 : 1;
    ae[i].model = &eyes.eye(side).model;
    ae[i].p_HEye = eyes.base.p_HEye(side);
  }
  return render::render_anatomy_view(ae, render::AnatomyOptions{});
}

void BM_Part_AnatomyRender(benchmark::State& state) {
  const PatientEyes eyes = build_patient_eyes(parse_patient_input(patient_text()).patient, "pre-op");
  for (auto _ : state) benchmark::DoNotOptimize(anatomy_image(eyes));
}
BENCHMARK(BM_Part_AnatomyRender)->Unit(benchmark::kMillisecond);

void BM_Part_AnatomyPng(benchmark::State& state) {
  const render::Image image =
      anatomy_image(build_patient_eyes(parse_patient_input(patient_text()).patient, "pre-op"));
  for (auto _ : state) benchmark::DoNotOptimize(render::encode_png(image));
}
BENCHMARK(BM_Part_AnatomyPng)->Unit(benchmark::kMillisecond);

// The whole anatomy service call (what POST /api/render runs after parsing its body).
void BM_Part_AnatomyRequest(benchmark::State& state) {
  RenderRequest rq;
  rq.patient = parse_patient_input(patient_text());
  rq.view = RenderView::Anatomy;
  rq.width = 640;
  rq.height = 480;
  rq.target = GazeDirection{units::deg_to_rad(12), units::deg_to_rad(-5)};
  for (auto _ : state) benchmark::DoNotOptimize(run_render_request(rq));
}
BENCHMARK(BM_Part_AnatomyRequest)->Unit(benchmark::kMillisecond);

// The same stages through prepared models (prepared_model.hpp), as the server and batch run them.
const PreparedModels& prepared() {
  static const PreparedModels m = prepare_builtin_models();
  return m;
}

void BM_Prepared_PrepareModels(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(prepare_builtin_models());
}
BENCHMARK(BM_Prepared_PrepareModels)->Unit(benchmark::kMillisecond);

void BM_Prepared_BuildPatientEyes(benchmark::State& state) {
  const Patient p = parse_patient_input(patient_text()).patient;
  for (auto _ : state) benchmark::DoNotOptimize(build_patient_eyes(prepared(), p, "pre-op"));
}
BENCHMARK(BM_Prepared_BuildPatientEyes)->Unit(benchmark::kMicrosecond);

void BM_Prepared_ComputeHess(benchmark::State& state) {
  const PatientEyes eyes = build_patient_eyes(prepared(), parse_patient_input(patient_text()).patient, "pre-op");
  const auto targets = default_hess_targets();
  for (auto _ : state) benchmark::DoNotOptimize(compute_hess(eyes, targets));
}
BENCHMARK(BM_Prepared_ComputeHess)->Unit(benchmark::kMicrosecond);

// The same for the chronic VI palsy example (r-vi-chronic, pre-op): 18 of its 34 chart points are
// unreachable, decided by the original search (docs/benchmarks.md session 8).
void BM_Prepared_ComputeHessUnreachable(benchmark::State& state) {
  const PatientEyes eyes =
      build_patient_eyes(prepared(), parse_patient_input(*builtin_patient_text("r-vi-chronic")).patient, "pre-op");
  const auto targets = default_hess_targets();
  for (auto _ : state) benchmark::DoNotOptimize(compute_hess(eyes, targets));
}
BENCHMARK(BM_Prepared_ComputeHessUnreachable)->Unit(benchmark::kMicrosecond);

void BM_Prepared_RunHessRequest(benchmark::State& state) {
  HessRequest rq;
  rq.patient = parse_patient_input(patient_text());
  for (auto _ : state) benchmark::DoNotOptimize(run_hess_request(prepared(), rq));
}
BENCHMARK(BM_Prepared_RunHessRequest)->Unit(benchmark::kMicrosecond);

void BM_Prepared_BatchLine(benchmark::State& state) {
  const std::string line = std::string(R"({"patient_id": ")") + kPatient + "\"}";
  for (auto _ : state) benchmark::DoNotOptimize(run_batch_line(prepared(), BatchCommand::Hess, line, 1));
}
BENCHMARK(BM_Prepared_BatchLine)->Unit(benchmark::kMicrosecond);

void BM_Prepared_AnatomyRequest(benchmark::State& state) {
  RenderRequest rq;
  rq.patient = parse_patient_input(patient_text());
  rq.view = RenderView::Anatomy;
  rq.width = 640;
  rq.height = 480;
  rq.target = GazeDirection{units::deg_to_rad(12), units::deg_to_rad(-5)};
  for (auto _ : state) benchmark::DoNotOptimize(run_render_request(prepared(), rq));
}
BENCHMARK(BM_Prepared_AnatomyRequest)->Unit(benchmark::kMillisecond);
// The same, timed as the whole process's CPU (the calling thread and llvmpipe's rasteriser
// threads) against wall time: what a frame costs the machine, not only the request's thread.
BENCHMARK(BM_Prepared_AnatomyRequest)->Name("BM_Prepared_AnatomyRequestProcessCpu")->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Part_AnatomyRender)->Name("BM_Part_AnatomyRenderProcessCpu")->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);

// bench_web's Hess load on one core: the slider of its clients (VI palsy severity 0.30..0.90 and,
// for odd clients, a left MR recession 0..6 mm), 64 bodies in turn, each parsed, charted through the
// prepared models and written as JSON (what POST /api/hess does between httplib's read and write).
void BM_Prepared_SliderRequest(benchmark::State& state) {
  const nlohmann::json base = nlohmann::json::parse(patient_text());
  std::vector<std::string> bodies;
  for (int client = 0; client < 8; ++client)
    for (int k = 0; k < 8; ++k) {
      nlohmann::json p = base;
      p["eyes"]["right"]["disorders"][0]["severity"] = 0.3 + 0.6 * ((k * 7 + client) % 61) / 60.0;
      if (client % 2)
        p["eyes"]["left"]["surgeries"] = {{{"type", "recession"}, {"muscle", "MR"}, {"mm", 0.1 * ((k + client) % 61)}}};
      bodies.push_back(p.dump());
    }
  size_t i = 0;
  for (auto _ : state) {
    HessRequest rq;
    rq.patient = parse_patient_input(bodies[i++ % bodies.size()]);
    benchmark::DoNotOptimize(write_hess_json(run_hess_request(prepared(), rq)));
  }
}
BENCHMARK(BM_Prepared_SliderRequest)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
