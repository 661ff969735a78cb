// The server's cost of the first view (docs/benchmarks.md, session 8): what GET / does per request
// beyond sending a file: list the store (one parse per patient), render the list as HTML, put it into
// index.html and gzip the page. One core, a store seeded with the built-in examples.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "embedded_ui.hpp"  // web/src (the embedded UI, as the server serves it)
#include "eyesim/web/first_view.hpp"
#include "eyesim/web/patient_list.hpp"
#include "eyesim/web/patient_store.hpp"
#include "gzip.hpp"  // web/src

namespace {

using namespace eyesim::web;

// A store seeded with every built-in example, in a temporary directory removed at exit.
const PatientStore& example_store() {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("eyesim_bench_first_view_" + std::to_string(::getpid()));
  static const struct Cleanup {
    ~Cleanup() { std::filesystem::remove_all(dir); }
  } cleanup;
  static const PatientStore store(dir.string(), true);
  return store;
}

std::string_view embedded_index() {
  for (const auto& f : embedded::embedded_ui_files())
    if (f.path == "index.html") return f.bytes;
  return {};
}

std::string index_page() {
  return index_with_first_view(embedded_index(), patient_list_page_html(list_store_patients(example_store(), "")));
}

// The store's list (GET /api/patients does the same): read and parse every file, summarise.
void BM_FirstView_ListStore(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(list_store_patients(example_store(), ""));
  state.counters["patients"] = static_cast<double>(list_store_patients(example_store(), "").size());
}
BENCHMARK(BM_FirstView_ListStore)->Unit(benchmark::kMicrosecond);

// The list as HTML, put into index.html.
void BM_FirstView_RenderHtml(benchmark::State& state) {
  const auto patients = list_store_patients(example_store(), "");
  for (auto _ : state)
    benchmark::DoNotOptimize(index_with_first_view(embedded_index(), patient_list_page_html(patients)));
  state.counters["bytes"] = static_cast<double>(index_page().size());
}
BENCHMARK(BM_FirstView_RenderHtml)->Unit(benchmark::kMicrosecond);

// The whole page gzip-compressed at zlib level range(0), as sent to a browser.
void BM_FirstView_Gzip(benchmark::State& state) {
  const std::string page = index_page();
  const int level = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(gzip(page, level));
  state.counters["gzip_bytes"] = static_cast<double>(gzip(page, level).size());
}
BENCHMARK(BM_FirstView_Gzip)->Arg(1)->Arg(6)->Arg(9)->Unit(benchmark::kMicrosecond);

// Everything GET / computes per request (list, HTML, gzip at the server's level 6).
void BM_FirstView_Whole(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(gzip(index_page(), 6));
}
BENCHMARK(BM_FirstView_Whole)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
