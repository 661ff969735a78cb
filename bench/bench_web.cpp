// Load bench of `eyesim serve` (issue 14, docs/benchmarks.md): C concurrent clients, each on its own
// keep-alive connection, change a patient's parameters request by request (a slider moving: the
// severity of a VI palsy and an MR recession sweep) and time the Hess round trip (POST /api/hess
// with the unsaved patient, the UI's hot path), then of an anatomy frame 640×480 (POST /api/render)
// for a moving gaze. Prints p50/p95/p99/max. Before each C-client run, C clients send 2 requests
// each, reported on their own line: a server's first concurrent frames create its GL contexts.
//
// An in-process server on a free 127.0.0.1 port with a temporary store, or --port P for a running
// `eyesim serve` on 127.0.0.1. All traffic goes to 127.0.0.1; bounded by --requests per client
// (default 100) and --seconds (default 60) in all.
//
//   build/bench/bench_web [--clients 8] [--requests 100] [--seconds 60] [--port P] [--only hess|anatomy]
// Each line also gives the CPU (user + system) this process spent per request during the run:
// with the in-process server that is the server's and the clients' CPU together; with --port only
// the clients'.
// Eigen (through the eyesim headers) before httplib.h, whose <resolv.h> defines _res (web/src/http.hpp).
#include "eyesim/clinical/patient.hpp"
#include "eyesim/web/server.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/resource.h>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

struct Run {
  std::vector<double> ms;
  int errors = 0;
  double wall_s = 0;
  double cpu_s = 0;  // this process's user + system CPU during the run
};

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// C clients × N requests each, body(i, k) for client i's k-th request.
Run load(int port, int clients, int requests, double seconds, const std::string& path,
         const std::function<std::string(int, int)>& body) {
  std::vector<std::vector<double>> per(clients);
  std::atomic<int> errors{0};
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  const auto start = Clock::now();
  const double cpu0 = process_cpu_s();
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i)
    threads.emplace_back([&, i] {
      httplib::Client cl("127.0.0.1", port);
      cl.set_keep_alive(true);
      cl.set_tcp_nodelay(true);  // as browsers do: else Nagle holds the body behind the headers for a delayed ACK (~40 ms)
      // As browsers do: a server that compressed on the fly (httplib's Brotli at quality 11 cost ~140 ms
      // per Hess answer, docs/benchmarks.md session 7) is timed as a browser meets it.
      cl.set_default_headers({{"Accept-Encoding", "gzip, deflate, br"}});
      cl.set_read_timeout(30);
      for (int k = 0; k < requests && Clock::now() < deadline; ++k) {
        const std::string b = body(i, k);
        const auto t0 = Clock::now();
        const auto r = cl.Post(path.c_str(), b, "application/json");
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (!r || r->status != 200) {
          ++errors;
          continue;
        }
        per[i].push_back(ms);
      }
    });
  for (auto& t : threads) t.join();
  Run run;
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  run.cpu_s = process_cpu_s() - cpu0;
  run.errors = errors;
  for (auto& v : per) run.ms.insert(run.ms.end(), v.begin(), v.end());
  return run;
}

void report(const char* what, const Run& r) {
  std::printf("%-34s n=%-5zu errors=%-3d p50 %6.2f ms  p95 %6.2f ms  p99 %6.2f ms  max %6.2f ms  (%.0f req/s, cpu %.2f ms/req)\n",
              what, r.ms.size(), r.errors, percentile(r.ms, 50), percentile(r.ms, 95), percentile(r.ms, 99),
              percentile(r.ms, 100), static_cast<double>(r.ms.size()) / r.wall_s,
              r.ms.empty() ? 0.0 : 1e3 * r.cpu_s / static_cast<double>(r.ms.size()));
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 8, requests = 100, port = 0;
  double seconds = 60;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--clients")) clients = std::clamp(std::atoi(argv[i + 1]), 1, 64);
    else if (!std::strcmp(argv[i], "--requests")) requests = std::clamp(std::atoi(argv[i + 1]), 1, 10000);
    else if (!std::strcmp(argv[i], "--seconds")) seconds = std::clamp(std::atof(argv[i + 1]), 1.0, 600.0);
    else if (!std::strcmp(argv[i], "--port")) port = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--only") && (!std::strcmp(argv[i + 1], "hess") || !std::strcmp(argv[i + 1], "anatomy")))
      only = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: bench_web [--clients 8] [--requests 100] [--seconds 60] [--port P] [--only hess|anatomy]\n");
      return 2;
    }
  }
  std::unique_ptr<eyesim::web::Server> server;
  std::thread server_thread;
  const auto dir = std::filesystem::temp_directory_path() / ("eyesim_bench_web_" + std::to_string(::getpid()));
  if (port == 0) {
    eyesim::web::ServerOptions o;
    o.port = 0;
    o.patients_dir = dir.string();
    server = std::make_unique<eyesim::web::Server>(o);
    port = server->bind();
    server_thread = std::thread([&] { server->run(); });
  }
  std::printf("bench_web: 127.0.0.1:%d, %d clients x %d requests (at most %.0f s per run), %u hardware threads\n", port,
              clients, requests, seconds, std::thread::hardware_concurrency());

  // The slider: VI palsy severity 0.30..0.90 and, for odd clients, an MR recession 0..6 mm.
  const nlohmann::json base = nlohmann::json::parse(*eyesim::clinical::builtin_patient_text("r-vi-palsy"));
  auto hess_body = [&](int client, int k) {
    nlohmann::json p = base;
    p["eyes"]["right"]["disorders"][0]["severity"] = 0.3 + 0.6 * ((k * 7 + client) % 61) / 60.0;
    if (client % 2)
      p["eyes"]["left"]["surgeries"] = {{{"type", "recession"}, {"muscle", "MR"}, {"mm", 0.1 * ((k + client) % 61)}}};
    return nlohmann::json{{"patient", p}}.dump();
  };
  char label[64];
  if (only != "anatomy") {
    load(port, 1, 5, seconds, "/api/hess", hess_body);  // warm-up (catalogue of models, first solves)
    report("Hess round trip, 1 client", load(port, 1, requests, seconds, "/api/hess", hess_body));
    std::snprintf(label, sizeof label, "Hess, %d clients, first 2 each", clients);
    report(label, load(port, clients, 2, seconds, "/api/hess", hess_body));
    std::snprintf(label, sizeof label, "Hess round trip, %d clients", clients);
    report(label, load(port, clients, requests, seconds, "/api/hess", hess_body));
  }

  // Linked views: an anatomy frame 640×480 of the patient for a gaze that moves (a drag on the chart).
  auto anatomy_body = [&](int client, int k) {
    const double az = -20 + ((k * 5 + client * 3) % 41), el = -10 + ((k + client) % 21);
    return nlohmann::json{{"patient_id", "r-vi-palsy"}, {"view", "anatomy"}, {"width", 640}, {"height", 480},
                          {"gaze", {{"az", az}, {"el", el}}}}
        .dump();
  };
  if (only != "hess") {
    load(port, 1, 3, seconds, "/api/render", anatomy_body);
    report("anatomy 640x480 round trip, 1 client", load(port, 1, requests, seconds, "/api/render", anatomy_body));
    // The first frames of concurrent clients create the GL contexts they draw with (the pool grows
    // to the peak of concurrent frames, gl_context.cpp) and compile llvmpipe's shaders for each:
    // ~20 ms and ~150 ms once per context in a server's life. Reported on their own; the run after
    // them is the steady state the speed goal is about.
    std::snprintf(label, sizeof label, "anatomy, %d clients, first 2 each", clients);
    report(label, load(port, clients, 2, seconds, "/api/render", anatomy_body));
    std::snprintf(label, sizeof label, "anatomy 640x480, %d clients", clients);
    report(label, load(port, clients, requests, seconds, "/api/render", anatomy_body));
  }

  if (server) {
    server->stop();
    server_thread.join();
    std::filesystem::remove_all(dir);
  }
  return 0;
}
