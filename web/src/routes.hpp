#pragma once
// The routes of the server, registered by server.cpp: patients (routes_patients.cpp), computations
// (routes_compute.cpp), fit and plan (routes_plan_fit.cpp), the embedded UI (static_files.cpp).
#include "http.hpp"

#include <functional>

#include "eyesim/clinical/prepared_model.hpp"
#include "eyesim/web/patient_store.hpp"

namespace eyesim::web {

/// What handlers share: the store (thread-safe) and the built-in models, prepared once at start-up
/// (read-only; prepared_model.hpp).
struct RouteContext {
  PatientStore& store;
  const clinical::PreparedModels& models;
};

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
/// `h` with every exception turned into the JSON error body (errors.hpp).
Handler guarded(Handler h);

void add_patient_routes(httplib::Server& server, RouteContext& context);
void add_compute_routes(httplib::Server& server, RouteContext& context);
/// POST /api/fit, POST /api/plan (routes_plan_fit.cpp).
void add_plan_fit_routes(httplib::Server& server, RouteContext& context);
/// GET / and GET /<file of web/ui>; registered last (it matches every GET path). GET / (index.html)
/// carries the store's patient list (first_view.hpp). Throws std::logic_error if the embedded
/// index.html has no first-view marker.
void add_static_routes(httplib::Server& server, RouteContext& context);

}  // namespace eyesim::web
