// The HTTP API of `eyesim serve` (docs/api.md) as a client meets it: every route, every error code,
// path traversal, oversized and malformed bodies, stale versions, concurrency. A real server on a
// free loopback port with a temporary store; an httplib client.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_limits.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_hess.hpp"
#include "eyesim/web/first_view.hpp"
#include "web_test_server.hpp"

namespace {

using eyesim::test::error_of;
using eyesim::test::TestServer;
using nlohmann::json;

TestServer& server() {
  static TestServer s("api");
  return s;
}

httplib::Result post_json(const std::string& path, const json& body) {
  return server().client().Post(path.c_str(), body.dump(), "application/json");
}

// Asserts an error response: status, code and (if given) the field it names.
void expect_error(const httplib::Result& r, int status, const std::string& code, const std::string& field = "") {
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json e = error_of(r);
  ASSERT_TRUE(e.is_object()) << r->body;
  EXPECT_EQ(e["code"], code) << r->body;
  EXPECT_TRUE(e["message"].is_string() && !e["message"].get<std::string>().empty());
  if (!field.empty()) EXPECT_EQ(e.value("field", ""), field) << r->body;
}

std::string example_text(const std::string& id) { return *eyesim::clinical::builtin_patient_text(id); }

// The store starts empty here: put an example in it under `id`.
std::string store_example(const std::string& example, const std::string& id) {
  const auto r = server().client().Post(("/api/patients?from=" + example).c_str(), json{{"id", id}}.dump(),
                                        "application/json");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : httplib::to_string(r.error()));
  return r ? json::parse(r->body)["version"].get<std::string>() : "";
}

// Health names the version and whether the renderer works.
TEST(WebApi, HealthReportsVersionAndRenderer) {
  const auto r = server().client().Get("/api/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const json j = json::parse(r->body);
  EXPECT_EQ(j["ok"], true);
  EXPECT_FALSE(j["version"].get<std::string>().empty());
  EXPECT_TRUE(j["render"].contains("available"));
}

// The catalogue carries the parser's limits (patient_limits.hpp), every disorder and surgery, and the examples.
TEST(WebApi, CatalogueListsEveryEditorWithTheParsersRanges) {
  const auto r = server().client().Get("/api/catalogue");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json c = json::parse(r->body);
  EXPECT_EQ(c["disorders"].size(), 7u);
  EXPECT_EQ(c["surgeries"].size(), 7u);
  EXPECT_EQ(c["muscles"], json({"LR", "MR", "SR", "IR", "SO", "IO"}));
  const json& palsy = c["disorders"][0];
  EXPECT_EQ(palsy["type"], "muscle_palsy");
  bool found_severity = false;
  for (const auto& p : palsy["parameters"])
    if (p["name"] == "severity") {
      found_severity = true;
      EXPECT_EQ(p["min"].get<double>(), eyesim::clinical::limits::kSeverity.min);
      EXPECT_EQ(p["max"].get<double>(), eyesim::clinical::limits::kSeverity.max);
      EXPECT_FALSE(p["description"].get<std::string>().empty());
    }
  EXPECT_TRUE(found_severity);
  const json& recession = c["surgeries"][0];
  EXPECT_EQ(recession["type"], "recession");
  EXPECT_EQ(recession["parameters"][1]["max"].get<double>(), eyesim::clinical::limits::kRecessionMm.max);
  bool vi = false;
  for (const auto& e : c["examples"]) vi |= e["id"] == "r-vi-palsy" && !e["summary"].get<std::string>().empty();
  EXPECT_TRUE(vi);
  EXPECT_FALSE(c["scenes"].empty());
}

// Create, read, update with the right version, refuse a stale one (nothing written), delete into the trash.
TEST(WebApi, PatientLifecycleWithVersions) {
  auto cl = server().client();
  const std::string v1 = store_example("r-vi-palsy", "life-1");
  auto got = cl.Get("/api/patients/life-1");
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200);
  EXPECT_EQ(got->get_header_value("ETag"), "\"" + v1 + "\"");
  json p = json::parse(got->body);
  EXPECT_EQ(p["id"], "life-1");

  // The list finds it by id, by name and by diagnosis, case-insensitively.
  auto list = cl.Get("/api/patients?q=LIFE-1");
  ASSERT_TRUE(list);
  ASSERT_EQ(json::parse(list->body)["patients"].size(), 1u);
  const json entry = json::parse(list->body)["patients"][0];
  EXPECT_EQ(entry["version"], v1);
  EXPECT_NE(entry["summary"].get<std::string>().find("VI nerve palsy"), std::string::npos) << entry;
  EXPECT_EQ(json::parse(cl.Get("/api/patients?q=vi%20nerve")->body)["patients"].size() >= 1, true);
  EXPECT_EQ(json::parse(cl.Get("/api/patients?q=no-such-thing-zz")->body)["patients"].size(), 0u);

  // Update with the current version.
  p["name"] = "Renamed";
  httplib::Headers h1 = {{"If-Match", "\"" + v1 + "\""}};
  auto put = cl.Put("/api/patients/life-1", h1, p.dump(), "application/json");
  ASSERT_TRUE(put);
  ASSERT_EQ(put->status, 200) << put->body;
  const std::string v2 = json::parse(put->body)["version"];
  EXPECT_NE(v2, v1);
  EXPECT_EQ(put->get_header_value("ETag"), "\"" + v2 + "\"");

  // A stale version: 409, and the stored file is still version 2.
  p["name"] = "Lost edit";
  auto stale = cl.Put("/api/patients/life-1", h1, p.dump(), "application/json");
  expect_error(stale, 409, "conflict");
  got = cl.Get("/api/patients/life-1");
  EXPECT_EQ(got->get_header_value("ETag"), "\"" + v2 + "\"");
  EXPECT_EQ(json::parse(got->body)["name"], "Renamed");

  // Without If-Match the last write wins; a body naming another id is refused.
  p["name"] = "Third";
  auto put3 = cl.Put("/api/patients/life-1", p.dump(), "application/json");
  ASSERT_TRUE(put3);
  EXPECT_EQ(put3->status, 200);
  p["id"] = "other";
  expect_error(cl.Put("/api/patients/life-1", p.dump(), "application/json"), 400, "bad_input", "/id");
  // An invalid patient is refused at its pointer, nothing written.
  json bad = json::parse(cl.Get("/api/patients/life-1")->body);
  bad["eyes"]["right"]["disorders"][0]["severity"] = 7;
  expect_error(cl.Put("/api/patients/life-1", bad.dump(), "application/json"), 400, "bad_input",
               "/eyes/right/disorders/0/severity");
  EXPECT_EQ(json::parse(cl.Get("/api/patients/life-1")->body)["name"], "Third");

  // Creating an existing id is a conflict.
  expect_error(cl.Post("/api/patients", json::parse(cl.Get("/api/patients/life-1")->body).dump(), "application/json"),
               409, "conflict");

  // Delete: the file moves to trash/, the patient is gone.
  auto del = cl.Delete("/api/patients/life-1");
  ASSERT_TRUE(del);
  ASSERT_EQ(del->status, 200) << del->body;
  const std::string trashed = json::parse(del->body)["trashed"];
  EXPECT_TRUE(std::filesystem::exists(server().patients_dir() + "/trash/" + trashed)) << trashed;
  EXPECT_FALSE(std::filesystem::exists(server().patients_dir() + "/life-1.json"));
  expect_error(cl.Get("/api/patients/life-1"), 404, "not_found");
  expect_error(cl.Delete("/api/patients/life-1"), 404, "not_found");
  p["id"] = "life-1";
  expect_error(cl.Put("/api/patients/life-1", p.dump(), "application/json"), 404, "not_found");
}

// POST accepts a bare patient, a {"id", "patient"} wrapper, and ?from= copies with a fresh id.
TEST(WebApi, CreateBareWrappedAndFromTemplate) {
  auto cl = server().client();
  json bare = json::parse(example_text("normal"));
  bare["id"] = "bare-1";
  auto r = cl.Post("/api/patients", bare.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  EXPECT_FALSE(r->get_header_value("ETag").empty());
  r = cl.Post("/api/patients", json{{"id", "wrapped-1"}, {"patient", bare}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(json::parse(cl.Get("/api/patients/wrapped-1")->body)["id"], "wrapped-1");
  r = cl.Post("/api/patients?from=bare-1", "", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(json::parse(r->body)["id"], "bare-1-copy");
  r = cl.Post("/api/patients?from=bare-1", "", "application/json");
  EXPECT_EQ(json::parse(r->body)["id"], "bare-1-copy-2");
  expect_error(cl.Post("/api/patients?from=no-such-patient", "", "application/json"), 404, "not_found");
  // Ids from the safe set only.
  bare["id"] = "../escape";
  expect_error(cl.Post("/api/patients", bare.dump(), "application/json"), 400, "bad_input", "/id");
  expect_error(cl.Post("/api/patients", json{{"id", "a..b"}, {"patient", bare}}.dump(), "application/json"), 400,
               "bad_input", "/id");
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(server().patients_dir()).parent_path() / "escape.json"));
}

// No path outside the embedded UI and the store is reachable: every traversal is a 404.
TEST(WebApi, TraversalAttemptsAreNotFound) {
  auto cl = server().client();
  store_example("normal", "trav-1");
  for (const char* path : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/..%2f..%2fetc%2fpasswd", "/etc/passwd",
                           "/api/patients/..%2F..%2Fetc%2Fpasswd", "/api/patients/../../etc/passwd",
                           "/api/patients/trav-1%2F..%2F..%2Fx", "/api/patients/a..b", "/api/patients/.hidden",
                           "/index.html/..", "/web/ui/index.html", "/api/nothing"}) {
    const auto r = cl.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path << ": " << r->body;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
  expect_error(cl.Delete("/api/patients/..%2Ftrav-1"), 404, "not_found");
  EXPECT_TRUE(std::filesystem::exists(server().patients_dir() + "/trav-1.json"));
}

// The UI is served from the binary with its content type.
TEST(WebApi, ServesTheEmbeddedUi) {
  auto cl = server().client();
  const auto root = cl.Get("/");
  ASSERT_TRUE(root);
  EXPECT_EQ(root->status, 200);
  EXPECT_EQ(root->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(root->body.find("<html"), std::string::npos);
  const auto index = cl.Get("/index.html");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->body, root->body);
}

// Bodies over 2 MB are refused with 413 before any parsing; malformed bodies are 400 naming the field.
TEST(WebApi, OversizedAndMalformedBodies) {
  auto cl = server().client();
  const std::string big(3 * 1024 * 1024, ' ');
  expect_error(cl.Post("/api/hess", big, "application/json"), 413, "too_large");
  expect_error(cl.Post("/api/patients", big, "application/json"), 413, "too_large");
  expect_error(cl.Post("/api/hess", "{not json", "application/json"), 400, "bad_input", "/");
  expect_error(cl.Post("/api/hess", "[1, 2]", "application/json"), 400, "bad_input", "/");
  expect_error(cl.Post("/api/hess", "", "application/json"), 400, "bad_input", "/");
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"bogus", 1}}), 400, "bad_input", "/bogus");
  expect_error(post_json("/api/hess", {{"scenario", "pre-op"}}), 400, "bad_input", "/patient_id");
  expect_error(post_json("/api/hess", {{"patient_id", "nobody-here"}}), 404, "not_found");
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"units", "furlongs"}}), 400, "bad_input", "/units");
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"scenario", "fantasy"}}), 400, "bad_input",
               "/scenario");
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"targets", {{{"az", 80}, {"el", 0}}}}}), 400,
               "bad_input", "/targets/0");
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"fixing", {"middle"}}}), 400, "bad_input",
               "/fixing/0");
  json p = json::parse(example_text("r-vi-palsy"));
  p["eyes"]["right"]["disorders"][0]["severity"] = 2;
  expect_error(post_json("/api/hess", {{"patient", p}}), 400, "bad_input", "/patient/eyes/right/disorders/0/severity");
  expect_error(post_json("/api/hess", {{"patient", p}, {"patient_id", "r-vi-palsy"}}), 400, "bad_input", "/patient");
}

// Requests that would compute too much are refused at once (422), not after minutes.
TEST(WebApi, ComputationBoundsAre422BeforeAnyWork) {
  json targets = json::array();
  for (int i = 0; i < 1000000; i += 2000) targets.push_back({{"az", 0}, {"el", 0}});  // 500 targets
  expect_error(post_json("/api/hess", {{"patient_id", "r-vi-palsy"}, {"targets", targets}}), 422, "too_much_work",
               "/targets");
  expect_error(post_json("/api/simulate", {{"patient_id", "r-vi-palsy"}, {"kind", "saccade"}, {"to", {{"az", 10}, {"el", 0}}},
                                           {"duration", 1e9}}),
               422, "too_much_work", "/duration");
  expect_error(post_json("/api/simulate", {{"kind", "pursuit"}, {"to", {{"az", 30}, {"el", 0}}}, {"speed", 1}}), 422,
               "too_much_work", "/speed");
  expect_error(post_json("/api/simulate", {{"kind", "saccade"}, {"to", {{"az", 10}, {"el", 0}}}, {"rate", 20000},
                                           {"duration", 5}}),
               422, "too_much_work", "/rate");
  expect_error(post_json("/api/chart.png", {{"patient_id", "normal"}, {"width", 4000}, {"height", 4000}}), 422,
               "too_much_work", "/width");
}

// The Hess route returns the CLI's JSON: the same serializer on the same request.
TEST(WebApi, HessIsTheCliShape) {
  const auto r = post_json("/api/hess", {{"patient_id", "r-vi-palsy"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  eyesim::clinical::HessRequest rq;
  rq.patient = eyesim::clinical::load_patient_input("r-vi-palsy");
  EXPECT_EQ(r->body, eyesim::clinical::write_hess_json(eyesim::clinical::run_hess_request(rq)));
  const json j = json::parse(r->body);
  ASSERT_EQ(j["charts"].size(), 2u);
  // Right VI palsy: esotropia (HD > 0) in primary gaze, larger with the paretic right eye fixing.
  const double primary = j["charts"][1]["points"][4]["deviation"]["hd"];
  const double secondary = j["charts"][0]["points"][4]["deviation"]["hd"];
  EXPECT_GT(primary, 1.0);
  EXPECT_GT(secondary, primary);
  EXPECT_TRUE(j["reading"]["sentence"].is_string());
  EXPECT_TRUE(j["failures"].empty());
}

// An unsaved patient, PD units, one fixing eye, chosen targets and an overlay.
TEST(WebApi, HessOfAnUnsavedPatientWithOptions) {
  json p = json::parse(example_text("r-esotropia-plan"));
  const auto r = post_json("/api/hess", {{"patient", p},
                                         {"units", "pd"},
                                         {"fixing", {"left"}},
                                         {"targets", {{{"az", 0}, {"el", 0}}, {{"az", 20}, {"el", 5}, {"field", "mine"}}}},
                                         {"overlay_scenario", "post-op"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  EXPECT_EQ(j["units"], "pd");
  ASSERT_EQ(j["charts"].size(), 1u);
  EXPECT_EQ(j["charts"][0]["fixing"], "left");
  ASSERT_EQ(j["charts"][0]["points"].size(), 2u);
  EXPECT_EQ(j["charts"][0]["points"][1]["field"], "mine");
  EXPECT_EQ(j["overlay_scenario"], "post-op");
  ASSERT_EQ(j["overlay"].size(), 1u);
  expect_error(post_json("/api/hess", {{"patient", p}, {"overlay_scenario", "fantasy"}}), 400, "bad_input",
               "/overlay_scenario");
}

TEST(WebApi, ChartSvgPngAndReportPdf) {
  const auto svg = post_json("/api/chart.svg", {{"patient_id", "r-vi-palsy"}});
  ASSERT_TRUE(svg);
  ASSERT_EQ(svg->status, 200) << svg->body;
  EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);
  const auto png = post_json("/api/chart.png", {{"patient_id", "r-vi-palsy"}, {"width", 960}, {"height", 520}});
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(png->body.size(), 24u);
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
  auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(png->body[at]) << 24) | (static_cast<unsigned char>(png->body[at + 1]) << 16) |
           (static_cast<unsigned char>(png->body[at + 2]) << 8) | static_cast<unsigned char>(png->body[at + 3]);
  };
  EXPECT_EQ(be32(16), 960);  // IHDR width
  EXPECT_EQ(be32(20), 520);
  const auto pdf = post_json("/api/report.pdf", {{"patient_id", "r-esotropia-plan"}, {"overlay_scenario", "post-op"},
                                                 {"date", "2026-01-02"}});
  ASSERT_TRUE(pdf);
  ASSERT_EQ(pdf->status, 200) << pdf->body;
  EXPECT_EQ(pdf->get_header_value("Content-Type"), "application/pdf");
  EXPECT_EQ(pdf->body.rfind("%PDF-", 0), 0u);
  expect_error(post_json("/api/report.pdf", {{"patient_id", "r-vi-palsy"}, {"date", "yesterday"}}), 400, "bad_input",
               "/date");
}

// A saccade of a patient in the `simulate --format json` shape.
TEST(WebApi, SimulateSaccade) {
  const auto r = post_json("/api/simulate", {{"patient_id", "r-vi-palsy"}, {"kind", "saccade"},
                                             {"to", {{"az", 10}, {"el", 0}}}, {"duration", 0.3}, {"rate", 200}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  ASSERT_TRUE(j["columns"].is_array());
  EXPECT_EQ(j["columns"][0], "time_s");
  EXPECT_EQ(j["rows"].size(), 61u);  // t = 0, 5 ms, ..., 300 ms
  expect_error(post_json("/api/simulate", {{"kind", "wiggle"}, {"to", {{"az", 10}, {"el", 0}}}}), 400, "bad_input", "/kind");
  expect_error(post_json("/api/simulate", {{"kind", "saccade"}, {"to", {{"az", 70}, {"el", 0}}}}), 400, "bad_input", "/to");
}

// Validation names the JSON pointer of the first bad field.
TEST(WebApi, ValidateAPatientBody) {
  auto cl = server().client();
  auto ok = cl.Post("/api/validate", example_text("r-esotropia-plan"), "application/json");
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->status, 200) << ok->body;
  EXPECT_EQ(json::parse(ok->body)["ok"], true);
  json p = json::parse(example_text("r-vi-palsy"));
  p["eyes"]["left"] = {{"surgeries", {{{"type", "recession"}, {"muscle", "MR"}, {"mm", 40}}}}};
  expect_error(cl.Post("/api/validate", p.dump(), "application/json"), 400, "bad_input", "/eyes/left/surgeries/0/mm");
}

// 200 Hess requests at once, each on its own connection: every one answers 200 with two charts.
TEST(WebApi, TwoHundredConcurrentHessRequests) {
  constexpr int kRequests = 200;
  std::atomic<int> ok{0}, charts_ok{0};
  std::vector<std::string> failures(kRequests);
  std::vector<std::thread> threads;
  for (int i = 0; i < kRequests; ++i)
    threads.emplace_back([&, i] {
      auto cl = server().client();
      const json body = {{"patient_id", i % 2 ? "r-vi-palsy" : "l-iv-palsy"}, {"units", i % 3 ? "deg" : "pd"}};
      const auto r = cl.Post("/api/hess", body.dump(), "application/json");
      if (!r) {
        failures[i] = httplib::to_string(r.error());
        return;
      }
      if (r->status != 200) {
        failures[i] = r->body;
        return;
      }
      ++ok;
      if (json::parse(r->body)["charts"].size() == 2) ++charts_ok;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), kRequests);
  EXPECT_EQ(charts_ok.load(), kRequests);
  for (int i = 0; i < kRequests; ++i) EXPECT_TRUE(failures[i].empty()) << i << ": " << failures[i];
}

}  // namespace

namespace {

// The metabolic map in the `metabolic-map --json` shape; a grid beyond 2000 points is refused at once.
TEST(WebApi, MetabolicMap) {
  auto cl = server().client();
  const auto r = cl.Get("/api/metabolic-map?grid=5&eye=left");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  EXPECT_EQ(j["eye"], "left");
  EXPECT_EQ(j["grid"].size(), 25u);
  EXPECT_EQ(j["minimum_effort"].size(), 6u);
  expect_error(cl.Get("/api/metabolic-map?grid=45"), 422, "too_much_work", "?grid");
  expect_error(cl.Get("/api/metabolic-map?grid=abc"), 400, "bad_input", "?grid");
  expect_error(cl.Get("/api/metabolic-map?grid=5&others=2"), 400, "bad_input", "?others");
  expect_error(cl.Get("/api/metabolic-map?grid=5&model=no-such-model"), 400, "bad_input", "?model");
  expect_error(cl.Get("/api/metabolic-map?colour=red"), 400, "bad_input", "?colour");
}

}  // namespace

namespace {

// The render route: a PNG of the requested view and size, the poses in X-Eyesim-Render; bounds and
// scene files refused.
TEST(WebApi, RenderAnatomyAndEyes) {
  const auto r = post_json("/api/render", {{"patient_id", "r-vi-palsy"}, {"view", "anatomy"}, {"gaze", {{"az", 20}, {"el", 0}}},
                                           {"width", 640}, {"height", 480}, {"camera", "top"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(r->body.substr(1, 3), "PNG");
  const json info = json::parse(r->get_header_value("X-Eyesim-Render"));
  EXPECT_EQ(info["view"], "anatomy");
  EXPECT_EQ(info["width"], 640);
  // Right VI palsy, right eye fixing 20° to the right: the left eye overshoots (secondary deviation, eso).
  EXPECT_GT(info["deviation"]["hd"].get<double>(), 1.0);
  const auto eyes = post_json("/api/render", {{"view", "eyes"}, {"gaze", {{"az", 0}, {"el", 0}}}});
  ASSERT_TRUE(eyes);
  EXPECT_EQ(eyes->status, 200) << eyes->body;
  expect_error(post_json("/api/render", {{"view", "eyes"}, {"width", 4000}, {"height", 4000}}), 422, "too_much_work", "/width");
  expect_error(post_json("/api/render", {{"view", "eyes"}, {"scene", "/etc/passwd"}}), 400, "bad_input", "/scene");
  expect_error(post_json("/api/render", {{"view", "sideways"}}), 400, "bad_input", "/view");
  expect_error(post_json("/api/render", {{"view", "eyes"}, {"gaze", {{"az", 80}, {"el", 0}}}}), 400, "bad_input", "/gaze");
}

}  // namespace

namespace {

// POST /api/fit then POST /api/plan, joined: a chart measured from a right LR at half its
// innervation is fitted, the fitted patient (with its "fit" block) is planned, and the plan's
// outcome range includes the fit's uncertainty. Bounds are 422, bad fields 400 at their pointer.
TEST(WebApi, FitThenPlan) {
  const json head = {{"schema", "eyesim.patient/1"}, {"id", "m"}, {"model", "openeyesim-2016"}};
  json truth = head;
  truth["eyes"] = {{"right", {{"muscles", {{"LR", {{"innervation_scale", 0.5}}}}}}}, {"left", json::object()}};
  const auto hess = post_json("/api/hess", {{"patient", truth}, {"units", "pd"}});
  ASSERT_TRUE(hess);
  ASSERT_EQ(hess->status, 200) << hess->body;
  const json chart = json::parse(hess->body);
  json charts = json::array();
  for (const json& c : chart["charts"]) {
    json points = json::array();
    for (const json& p : c["points"])
      points.push_back({{"target", p["target"]}, {"deviation", {{"hd", p["deviation"]["hd_pd"]}, {"vd", p["deviation"]["vd_pd"]}}}});
    charts.push_back({{"fixing", c["fixing"]}, {"unit", "pd"}, {"points", points}});
  }
  json measured = head;
  measured["eyes"] = {{"right", json::object()}, {"left", json::object()}};
  ASSERT_EQ(charts.size(), 2u);
  measured["measured"] = {{"charts", charts}};
  const json fit_body = {{"patient", measured}, {"params", {"right.LR.innervation_scale"}}, {"starts", 1}};
  const auto fit = post_json("/api/fit", fit_body);
  ASSERT_TRUE(fit);
  ASSERT_EQ(fit->status, 200) << fit->body;
  const json f = json::parse(fit->body);
  EXPECT_TRUE(f["converged"].get<bool>()) << f["message"];
  ASSERT_EQ(f["parameters"].size(), 1u);
  EXPECT_NEAR(f["parameters"][0]["value"].get<double>(), 0.5, 0.03);
  ASSERT_TRUE(f["fitted_patient"].contains("fit"));

  const auto plan = post_json("/api/plan", {{"patient", f["fitted_patient"]}, {"muscles", {"RMR", "RLR"}}, {"max_plans", 1},
                                            {"samples", 8}});
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->status, 200) << plan->body;
  const json p = json::parse(plan->body);
  ASSERT_EQ(p["plans"].size(), 1u);
  EXPECT_TRUE(p["plans"][0]["outcome"]["includes_fit"].get<bool>());
  EXPECT_EQ(p["plans"][0]["steps"][0]["eye"], "right");

  json bad = fit_body;
  bad["starts"] = 17;
  expect_error(post_json("/api/fit", bad), 422, "too_much_work", "/starts");
  bad = fit_body;
  bad["solver"] = "ipopt";
  expect_error(post_json("/api/fit", bad), 422, "too_much_work", "/solver");
  bad = fit_body;
  bad["params"] = {"right.XX.innervation_scale"};
  expect_error(post_json("/api/fit", bad), 400, "bad_input", "/params/0");
  bad = fit_body;
  bad["unknown"] = 1;
  expect_error(post_json("/api/fit", bad), 400, "bad_input", "/unknown");
  expect_error(post_json("/api/fit", {{"patient_id", "normal"}}), 400, "bad_input", "/patient_id");
  expect_error(post_json("/api/plan", {{"patient_id", "r-vi-palsy"}, {"max_muscles", 5}}), 422, "too_much_work",
               "/max_muscles");
  expect_error(post_json("/api/plan", {{"patient_id", "r-vi-palsy"}, {"muscles", {"RXX"}}}), 400, "bad_input", "/muscles/0");
  expect_error(post_json("/api/plan", {{"patient_id", "no-such-patient"}}), 404, "not_found");
}

// Browsers send "Accept-Encoding: gzip, deflate, br, zstd". httplib 0.11.4 would answer with Brotli
// at quality 11 (~140 ms of CPU per Hess answer, src/response.hpp): the API's answers go out as
// they are, the UI's files gzip-compressed (precompressed once), each byte-identical once decoded.
TEST(WebApi, BrowsersGetApiAnswersUnencodedAndTheUiGzipped) {
  auto raw = server().client();
  raw.set_decompress(false);
  const httplib::Headers browser = {{"Accept-Encoding", "gzip, deflate, br, zstd"}};
  const json hess_body = {{"patient_id", "r-vi-palsy"}};
  const auto plain = post_json("/api/hess", hess_body);
  const auto hess = raw.Post("/api/hess", browser, hess_body.dump(), "application/json");
  ASSERT_TRUE(plain && hess);
  ASSERT_EQ(hess->status, 200) << hess->body;
  EXPECT_FALSE(hess->has_header("Content-Encoding")) << hess->get_header_value("Content-Encoding");
  EXPECT_EQ(hess->body, plain->body);
  const auto cat = raw.Get("/api/catalogue", browser);
  ASSERT_TRUE(cat);
  EXPECT_FALSE(cat->has_header("Content-Encoding"));
  EXPECT_TRUE(json::parse(cat->body).is_object());

  const auto identity = raw.Get("/index.html", {{"Accept-Encoding", "identity"}});
  ASSERT_TRUE(identity);
  EXPECT_FALSE(identity->has_header("Content-Encoding"));
  EXPECT_NE(identity->body.find("<html"), std::string::npos);
  const auto gz = raw.Get("/index.html", browser);
  ASSERT_TRUE(gz);
  EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gz->get_header_value("Vary"), "Accept-Encoding");
  EXPECT_EQ(gz->get_header_value("Content-Type"), "text/html; charset=utf-8");
  ASSERT_GE(gz->body.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(gz->body[0]), 0x1f);  // the gzip magic number
  EXPECT_EQ(static_cast<unsigned char>(gz->body[1]), 0x8b);
  EXPECT_LT(gz->body.size(), identity->body.size());
  auto decoding = server().client();  // httplib decodes gzip
  const auto decoded = decoding.Get("/index.html", browser);
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->body, identity->body);
  // Brotli only, or gzip refused: the file as it is.
  for (const char* accept : {"br", "gzip;q=0, br", "GZIP;q=0.0"}) {
    const auto r = raw.Get("/index.html", {{"Accept-Encoding", accept}});
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->has_header("Content-Encoding")) << accept;
    EXPECT_EQ(r->body, identity->body) << accept;
  }
  const auto upper = raw.Get("/index.html", {{"Accept-Encoding", "GZip;q=0.5"}});
  ASSERT_TRUE(upper);
  EXPECT_EQ(upper->get_header_value("Content-Encoding"), "gzip");
}

// GET / carries the store's list as it is at that request (the first view, first_view.hpp): a row per
// patient in the list's markup, every name and summary HTML-escaped (a name that is markup shows as
// text and injects nothing), the same page gzip-compressed for a browser.
TEST(WebApi, IndexCarriesTheStoresListEscaped) {
  auto cl = server().client();
  store_example("r-vi-palsy", "fv-vi");
  json evil = json::parse(example_text("normal"));
  const std::string name = "<script>alert(\"x\")</script><img src=x onerror='y'> & co";
  evil["name"] = name;
  const auto made = post_json("/api/patients", json{{"id", "fv-inject"}, {"patient", evil}});
  ASSERT_TRUE(made && made->status == 201) << (made ? made->body : "");
  const auto rows_of = [](const std::string& html) {
    size_t n = 0;
    for (size_t at = html.find("<tr data-id="); at != std::string::npos; at = html.find("<tr data-id=", at + 1)) ++n;
    return n;
  };

  const auto page = cl.Get("/");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200);
  const std::string& html = page->body;
  EXPECT_EQ(html.find(std::string(eyesim::web::kFirstViewMarker)), std::string::npos) << "the marker is replaced";
  EXPECT_NE(html.find("<div class=\"patients-page first-view\">"), std::string::npos);
  const json list = json::parse(cl.Get("/api/patients")->body)["patients"];
  ASSERT_GE(list.size(), 2u);
  EXPECT_EQ(rows_of(html), list.size());
  EXPECT_NE(html.find(std::to_string(list.size()) + " patients</span>"), std::string::npos);
  for (const json& p : list) {
    const std::string id = p["id"];
    EXPECT_NE(html.find("<tr data-id=\"" + id + "\"><td elementtiming=\"patient-list\"><a href=\"#/patient/" + id + "\">" +
                        eyesim::web::html_escape(p["name"].get<std::string>()) + "</a>"),
              std::string::npos)
        << id;
    EXPECT_NE(html.find("<td>" + eyesim::web::html_escape(p["summary"].get<std::string>()) + "</td>"), std::string::npos) << id;
  }
  EXPECT_NE(html.find("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;&lt;img src=x onerror=&#39;y&#39;&gt; &amp; co</a>"),
            std::string::npos);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);

  // The same page gzip-compressed for a browser.
  auto raw = server().client();
  raw.set_decompress(false);
  const auto gz = raw.Get("/", {{"Accept-Encoding", "gzip, deflate, br"}});
  ASSERT_TRUE(gz);
  EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gz->get_header_value("Vary"), "Accept-Encoding");
  EXPECT_LT(gz->body.size(), html.size() / 2);
  const auto decoded = cl.Get("/", {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->body, html);

  // No stale page: a change to the store is in the next one.
  ASSERT_EQ(cl.Delete("/api/patients/fv-inject")->status, 200);
  const auto after = cl.Get("/index.html");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->body.find("data-id=\"fv-inject\""), std::string::npos);
  EXPECT_EQ(rows_of(after->body), list.size() - 1);
  EXPECT_NE(after->body.find("data-id=\"fv-vi\""), std::string::npos);
}

TEST(WebApi, HtmlEscapeCoversTextAndQuotedAttributes) {
  EXPECT_EQ(eyesim::web::html_escape("<a href=\"x\" title='t'>&amp;</a> é"),
            "&lt;a href=&quot;x&quot; title=&#39;t&#39;&gt;&amp;amp;&lt;/a&gt; é");
  EXPECT_EQ(eyesim::web::html_escape(""), "");
}

}  // namespace
