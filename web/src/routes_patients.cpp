// The patient store over HTTP: list, get, create (also from a template), update with If-Match,
// delete into the trash (docs/api.md §Patients). Bodies are validated by the patient parser
// (clinical::parse_patient_input) before anything is written.
#include <nlohmann/json.hpp>

#include "errors.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/web/patient_list.hpp"
#include "request.hpp"
#include "response.hpp"
#include "routes.hpp"

namespace eyesim::web {
namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

// The id part of a patient URL; anything else is no route (404), so "..", "/" or "%2F" never reach the store.
constexpr const char* kPatientUrl = R"(/api/patients/([A-Za-z0-9][A-Za-z0-9._\-]{0,63}))";

void set_etag(httplib::Response& res, const std::string& version) { res.set_header("ETag", "\"" + version + "\""); }

// The If-Match header's version ("\"v\"", "W/\"v\"" or "v"); "*" or absent: none.
std::optional<std::string> if_match(const httplib::Request& req) {
  if (!req.has_header("If-Match")) return std::nullopt;
  std::string v = req.get_header_value("If-Match");
  if (v.rfind("W/", 0) == 0) v = v.substr(2);
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
  if (v == "*") return std::nullopt;
  return v;
}

// The patient document of a body, with its id set to `id` (when given), as the text to store:
// pretty-printed, key order kept. Validated by the patient parser; errors at `pointer`.
std::string patient_file_text(ordered doc, const std::optional<std::string>& id, const std::string& pointer) {
  if (!doc.is_object()) throw InputError(pointer.empty() ? "/" : pointer, "must be a patient object");
  if (id) doc["id"] = *id;
  const std::string text = doc.dump(2) + "\n";
  with_body_fields(pointer, [&] { return clinical::parse_patient_input(text); });
  return text;
}

void check_id(const std::string& id, const std::string& field) {
  if (!PatientStore::valid_id(id))
    throw InputError(field, "a patient id is 1-64 letters, digits, '.', '_' or '-', starting with a letter or digit");
}

// A free id for a copy of `base`: "<base>-copy", "<base>-copy-2", ...
std::string copy_id(const PatientStore& store, const std::string& base) {
  const std::string stem = base.substr(0, 50) + "-copy";
  std::string id = stem;
  for (int n = 2; store.get(id); ++n) id = stem + "-" + std::to_string(n);
  return id;
}

void list_patients(RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  json out = json::array();
  for (const PatientListEntry& p : list_store_patients(c.store, req.has_param("q") ? req.get_param_value("q") : "")) {
    json entry = {{"id", p.id}, {"version", p.version}, {"name", p.name}, {"summary", p.summary}};
    if (!p.error.empty()) entry["error"] = p.error;
    out.push_back(std::move(entry));
  }
  set_body(res, json{{"patients", out}}.dump(2) + "\n", "application/json");
}

void create_patient(RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  std::string id, text;
  if (req.has_param("from")) {
    // A copy of a stored or example patient; the body may give the new "id" and "name".
    const std::string from = req.get_param_value("from");
    if (!PatientStore::valid_id(from)) throw NotFoundError("no patient with id \"" + from + "\"");
    ordered doc = ordered::parse(patient_text(c.store, from));
    if (!req.body.empty()) {
      const json body = parse_body_object(req);
      const detail::JsonObject o(body, "", detail::PathStyle::Pointer);
      o.allow_only({"id", "name"});
      if (o.has("name")) doc["name"] = o.string("name");
      if (o.has("id")) id = o.string("id");
    }
    if (id.empty()) id = copy_id(c.store, from);
    check_id(id, "/id");
    text = patient_file_text(doc, id, "");
  } else {
    const json body = parse_body_object(req);
    const bool wrapped = body.contains("patient");
    std::string pointer = wrapped ? "/patient" : "";
    ordered doc = ordered::parse(wrapped ? body["patient"].dump() : req.body);
    if (wrapped) {
      const detail::JsonObject o(body, "", detail::PathStyle::Pointer);
      o.allow_only({"id", "patient"});
      if (o.has("id")) id = o.string("id");
    }
    if (id.empty() && doc.is_object() && doc.contains("id") && doc["id"].is_string()) id = doc["id"].get<std::string>();
    if (id.empty()) throw InputError(wrapped ? "/id" : "/id", "is missing (the new patient's id)");
    check_id(id, wrapped && body.contains("id") ? "/id" : pointer + "/id");
    text = patient_file_text(doc, id, pointer);
  }
  const std::string version = c.store.create(id, text);
  set_etag(res, version);
  res.status = 201;
  res.set_header("Location", "/api/patients/" + id);
  set_body(res, json{{"id", id}, {"version", version}}.dump() + "\n", "application/json");
}

void get_patient(RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  const auto p = c.store.get(id);
  if (!p) throw NotFoundError("no patient with id \"" + id + "\"");
  set_etag(res, p->version);
  set_body(res, p->text, "application/json");
}

void put_patient(RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  if (!PatientStore::valid_id(id)) throw NotFoundError("no patient with id \"" + id + "\"");
  const json body = parse_body_object(req);
  if (body.contains("id") && body["id"] != id)
    throw InputError("/id", "must be the id of the URL (\"" + id + "\"); to rename, create a copy with POST");
  const std::string text = patient_file_text(ordered::parse(req.body), id, "");
  const std::string version = c.store.update(id, text, if_match(req));
  set_etag(res, version);
  set_body(res, json{{"id", id}, {"version", version}}.dump() + "\n", "application/json");
}

void delete_patient(RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  if (!PatientStore::valid_id(id)) throw NotFoundError("no patient with id \"" + id + "\"");
  const std::string trashed = c.store.trash(id);
  set_body(res, json{{"id", id}, {"trashed", trashed}}.dump() + "\n", "application/json");
}

}  // namespace

void add_patient_routes(httplib::Server& s, RouteContext& c) {
  s.Get("/api/patients", guarded([&c](const auto& req, auto& res) { list_patients(c, req, res); }));
  s.Post("/api/patients", guarded([&c](const auto& req, auto& res) { create_patient(c, req, res); }));
  s.Get(kPatientUrl, guarded([&c](const auto& req, auto& res) { get_patient(c, req, res); }));
  s.Put(kPatientUrl, guarded([&c](const auto& req, auto& res) { put_patient(c, req, res); }));
  s.Delete(kPatientUrl, guarded([&c](const auto& req, auto& res) { delete_patient(c, req, res); }));
}

}  // namespace eyesim::web
