// A simulated trajectory as CSV, JSON or an OpenSim storage file (docs/cli.md §simulate).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/engine/frames.hpp"
#include "eyesim/engine/storage_file.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::rad_to_deg;

std::vector<std::pair<Side, const char*>> simulated_sides(const SimulateResult& r) {
  std::vector<std::pair<Side, const char*>> sides;
  if (r.simulate_right) sides.push_back({Side::Right, "right"});
  if (r.simulate_left) sides.push_back({Side::Left, "left"});
  return sides;
}

// One row in eyesim's columns (trajectory_columns), clinical units.
std::vector<double> row_values(const TrajectorySample& s, const std::vector<std::pair<Side, const char*>>& sides) {
  std::vector<double> v{s.time};
  for (const auto& [side, name] : sides) {
    const EyeSample& e = side == Side::Right ? s.right : s.left;
    v.insert(v.end(), {rad_to_deg(e.pose.h), rad_to_deg(e.pose.v), rad_to_deg(e.pose.t), rad_to_deg(e.w_OE_O.norm())});
    for (Muscle m : kAllMuscles) v.push_back(e.activation[m]);
    for (Muscle m : kAllMuscles) v.push_back(units::N_to_gf(e.tension[m]));
    v.push_back(e.metabolic_rate);
  }
  for (double x : v)
    if (!std::isfinite(x)) throw NonFiniteError("non-finite value in the trajectory at t = " + std::to_string(s.time));
  return v;
}

StorageTable eyesim_table(const SimulateResult& r) {
  StorageTable t;
  t.name = "eyesim simulate";
  t.in_degrees = true;
  t.labels = trajectory_columns(r);
  t.labels[0] = "time";
  const auto sides = simulated_sides(r);
  for (const auto& s : r.trajectory) t.rows.push_back(row_values(s, sides));
  return t;
}

// The trajectory as OpenSim states: per eye with OpenSim names, "<joint>/<coordinate>/value" and
// "/speed" [rad, rad/s] and "<muscle>/activation"; eyesim's names for what the file did not name,
// and eyesim's tension and metabolic columns after them.
StorageTable opensim_states_table(const SimulateResult& r) {
  const auto sides = simulated_sides(r);
  StorageTable t;
  t.name = "states";
  t.in_degrees = false;
  t.labels = {"time"};
  for (const auto& [side, eye] : sides) {
    const OpenSimNames& n = r.model.opensim_names[side == Side::Right ? 0 : 1];
    for (int k = 0; k < 3; ++k) {
      const std::string base = n.joint.empty() ? std::string(eye) + "_" + "hvt"[k] : n.joint + "/" + n.coordinates[k];
      t.labels.push_back(base + (n.joint.empty() ? "_rad" : "/value"));
      t.labels.push_back(base + (n.joint.empty() ? "_rad_per_s" : "/speed"));
    }
    for (Muscle m : kAllMuscles)
      t.labels.push_back(n.muscles[m].empty() ? std::string(eye) + "_" + std::string(muscle_name(m)) + "_activation"
                                              : n.muscles[m] + "/activation");
    for (Muscle m : kAllMuscles) t.labels.push_back(std::string(eye) + "_" + std::string(muscle_name(m)) + "_tension_g");
    t.labels.push_back(std::string(eye) + "_metabolic_W");
  }
  for (const TrajectorySample& s : r.trajectory) {
    std::vector<double> row{s.time};
    for (const auto& [side, eye] : sides) {
      const OpenSimNames& n = r.model.opensim_names[side == Side::Right ? 0 : 1];
      const EyeSample& e = side == Side::Right ? s.right : s.left;
      const Vec3 qdot = compute_angular_velocity_jacobian(side, e.pose).inverse() * e.w_OE_O;
      const double q[3] = {e.pose.h, e.pose.v, e.pose.t};
      for (int k = 0; k < 3; ++k) {
        const double scale = n.joint.empty() ? 1.0 : n.coordinate_scale[k];  // Fick = scale · file
        row.push_back(q[k] / scale);
        row.push_back(qdot[k] / scale);
      }
      for (Muscle m : kAllMuscles) row.push_back(e.activation[m]);
      for (Muscle m : kAllMuscles) row.push_back(units::N_to_gf(e.tension[m]));
      row.push_back(e.metabolic_rate);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<std::string> trajectory_columns(const SimulateResult& r) {
  std::vector<std::string> columns{"time_s"};
  for (const auto& [side, name] : simulated_sides(r)) {
    for (const char* c : {"h_deg", "v_deg", "t_deg", "speed_dps"}) columns.push_back(std::string(name) + "_" + c);
    for (Muscle m : kAllMuscles) columns.push_back(std::string(name) + "_" + std::string(muscle_name(m)) + "_activation");
    for (Muscle m : kAllMuscles) columns.push_back(std::string(name) + "_" + std::string(muscle_name(m)) + "_tension_g");
    columns.push_back(std::string(name) + "_metabolic_W");
  }
  return columns;
}

std::string write_trajectory(const SimulateResult& r, TrajectoryFormat format) {
  const auto sides = simulated_sides(r);
  if (format == TrajectoryFormat::Sto) {
    const bool opensim = !r.model.opensim_names[0].joint.empty() || !r.model.opensim_names[1].joint.empty();
    return write_storage(opensim ? opensim_states_table(r) : eyesim_table(r));
  }
  const std::vector<std::string> columns = trajectory_columns(r);
  if (format == TrajectoryFormat::Json) {
    nlohmann::json j = {{"model", r.model.name}, {"columns", columns}, {"rows", nlohmann::json::array()}};
    for (const auto& s : r.trajectory) j["rows"].push_back(row_values(s, sides));
    return j.dump() + "\n";
  }
  std::string out;
  for (size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\n";
  char buf[64];
  for (const auto& s : r.trajectory) {
    const auto v = row_values(s, sides);
    for (size_t i = 0; i < v.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", v[i]);
      if (i) out += ',';
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace eyesim::clinical
