// The browser UI: every file of web/ui/, compiled into the binary (embedded_ui.hpp). Only those
// paths exist; anything else (including any "..", encoded or not) is a 404. No file is read from
// disk. Text files are gzip-compressed once, when the routes are added (level 9, ~10 ms for the
// whole UI), and sent compressed to a browser that accepts gzip (response.hpp: never httplib's
// per-request Brotli). index.html (GET / and /index.html) is the exception: it is answered with the
// store's patient list rendered into it (first_view.hpp), built and compressed per request.
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "embedded_ui.hpp"
#include "eyesim/web/first_view.hpp"
#include "errors.hpp"
#include "response.hpp"
#include "routes.hpp"

namespace eyesim::web {
namespace {

std::string_view content_type(std::string_view path) {
  static const std::map<std::string_view, std::string_view> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".json", "application/json"},
      {".woff2", "font/woff2"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
  };
  const size_t dot = path.rfind('.');
  if (dot == std::string_view::npos) return {};
  const auto it = types.find(path.substr(dot));
  return it == types.end() ? std::string_view{} : it->second;
}

// One servable file: its type, its bytes and, for text, the same bytes gzip-compressed.
struct StaticFile {
  std::string type;
  std::string_view bytes;
  std::string gzipped;  // empty: sent as it is
};

// zlib level of the per-request index.html (bench_first_view, docs/benchmarks.md session 8: for the
// 23.2 kB page of the 16 examples, level 6 takes 0.41 ms of CPU for 5.89 kB, level 9 0.45 ms for the
// same, level 1 0.34 ms for 6.71 kB; listing the store takes 0.34 ms more, the HTML 6 µs).
constexpr int kIndexGzipLevel = 6;

bool compressible(std::string_view type) {
  return type.rfind("text/", 0) == 0 || type == "image/svg+xml" || type == "application/json";
}

// index.html with the store's list in it; without it (the store could not be listed) as it is:
// the page then asks GET /api/patients itself, which reports the error.
std::string index_page(const RouteContext& c, std::string_view index_html) {
  std::vector<PatientListEntry> patients;
  try {
    patients = list_store_patients(c.store, "");
  } catch (const std::exception&) {
    return std::string(index_html);
  }
  return index_with_first_view(index_html, patient_list_page_html(patients));
}

}  // namespace

void add_static_routes(httplib::Server& s, RouteContext& c) {
  // path → file; a file of a type the UI does not serve is left out (a 404).
  auto files = std::make_shared<std::map<std::string, StaticFile, std::less<>>>();
  for (const auto& f : embedded::embedded_ui_files()) {
    const std::string_view type = content_type(f.path);
    if (type.empty()) continue;
    StaticFile sf{std::string(type), f.bytes, {}};
    if (compressible(type) && f.bytes.size() >= 256 && f.path != "index.html") sf.gzipped = gzip(f.bytes, 9);
    files->emplace(std::string(f.path), std::move(sf));
  }
  const auto index = files->find("index.html");
  if (index == files->end() || index->second.bytes.find(kFirstViewMarker) == std::string_view::npos)
    throw std::logic_error("the embedded web/ui/index.html has no " + std::string(kFirstViewMarker) + " marker");
  s.Get(R"(/(.*))", [files, &c](const httplib::Request& req, httplib::Response& res) {
    const std::string path = req.path == "/" ? "index.html" : req.path.substr(1);
    const auto it = files->find(path);
    if (it == files->end()) {
      send_error(res, 404, "not_found", "no such file: " + req.path);
      return;
    }
    const StaticFile& f = it->second;
    if (path == "index.html") {
      std::string page = index_page(c, f.bytes);
      res.set_header("Vary", "Accept-Encoding");
      if (accepts_gzip(req)) {
        res.set_header("Content-Encoding", "gzip");
        page = gzip(page, kIndexGzipLevel);
      }
      set_body(res, std::move(page), f.type);
      return;
    }
    if (f.gzipped.empty()) {
      set_body(res, std::string(f.bytes), f.type);
      return;
    }
    res.set_header("Vary", "Accept-Encoding");
    if (accepts_gzip(req)) {
      res.set_header("Content-Encoding", "gzip");
      set_body(res, f.gzipped, f.type);
    } else {
      set_body(res, std::string(f.bytes), f.type);
    }
  });
}

}  // namespace eyesim::web
