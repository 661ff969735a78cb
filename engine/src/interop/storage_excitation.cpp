#include "eyesim/engine/storage_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace eyesim {
namespace {

std::optional<size_t> find_column(const StorageTable& table, const OpenSimNames& names, Muscle m,
                                  const std::string& eye, const std::string& quantity) {
  std::vector<std::string> labels;
  if (!names.muscles[m].empty()) labels = {names.muscles[m], names.muscles[m] + "/" + quantity};
  const std::string ours = eye + "_" + std::string(muscle_name(m));
  labels.push_back(ours);
  labels.push_back(ours + "_" + quantity);
  for (const std::string& l : labels)
    if (const auto c = table.column(l)) return c;
  return std::nullopt;
}

}  // namespace

StorageMuscleColumns find_storage_muscle_columns(const StorageTable& table, const OculomotorModel& model,
                                                 const std::string& quantity, const std::string& source) {
  StorageMuscleColumns out;
  int found[2] = {0, 0};
  for (int e = 0; e < 2; ++e) {
    const std::string eye = e == 0 ? "right" : "left";
    PerMuscle<std::optional<size_t>>& cols = e == 0 ? out.right : out.left;
    for (Muscle m : kAllMuscles) {
      cols[m] = find_column(table, model.opensim_names[e], m, eye, quantity);
      if (cols[m]) ++found[e];
    }
    if (found[e] > 0 && found[e] < kNumMuscles)
      for (Muscle m : kAllMuscles)
        if (!cols[m]) {
          const std::string& osim = model.opensim_names[e].muscles[m];
          throw InputError(source, "the " + eye + " eye has columns for some muscles but none for " +
                                       std::string(muscle_name(m)) + " (expected " + (osim.empty() ? "" : osim + " or ") +
                                       eye + "_" + std::string(muscle_name(m)) + ")");
        }
  }
  if (found[0] == 0 && found[1] == 0) {
    const std::string& osim = model.opensim_names[0].muscles[Muscle::LR];
    throw InputError(source, "no " + quantity + " columns for either eye's muscles (expected e.g. " +
                                 (osim.empty() ? "" : osim + ", ") + "right_LR or left_LR)");
  }
  if (found[0] == 0) {
    out.right = out.left;
    out.notes.push_back("no right-eye columns: the right eye gets the left eye's " + quantity + "s (conjugate)");
  }
  if (found[1] == 0) {
    out.left = out.right;
    out.notes.push_back("no left-eye columns: the left eye gets the right eye's " + quantity + "s (conjugate)");
  }
  return out;
}

double max_storage_input(const OculomotorModel& model) {
  double top = 0;
  for (const EyeModel* e : {&model.right, &model.left})
    for (Muscle m : kAllMuscles) top = std::max(top, max_dynamic_activation(e->muscles[m]));
  return top;
}

ExcitationFunction make_storage_excitation(const StorageTable& table, const StorageMuscleColumns& columns,
                                           const std::string& source, double max_value) {
  for (const auto* cols : {&columns.right, &columns.left})
    for (Muscle m : kAllMuscles) {
      if (!(*cols)[m]) throw InputError(source, "no column for " + std::string(muscle_name(m)));
      const size_t c = *(*cols)[m];
      for (size_t r = 0; r < table.rows.size(); ++r)
        if (!(table.rows[r][c] >= 0.0 && table.rows[r][c] <= max_value)) {
          char bound[32];
          std::snprintf(bound, sizeof bound, "%g", max_value);
          throw InputError(source, "column \"" + table.labels[c] + "\", row " + std::to_string(r + 1) + ": muscle input " +
                                       std::to_string(table.rows[r][c]) + " outside [0, " + bound + "]" +
                                       (max_value > 1 ? " (the model's burst ceiling)" : ""));
        }
    }
  auto shared = std::make_shared<const StorageTable>(table);
  return [shared, columns](double t, MuscleActivations& r, MuscleActivations& l) {
    for (Muscle m : kAllMuscles) {
      r[m] = interpolate_storage_column(*shared, *columns.right[m], t);
      l[m] = interpolate_storage_column(*shared, *columns.left[m], t);
    }
  };
}

StorageInitialState read_storage_initial_state(const StorageTable& table, const OculomotorModel& model,
                                               const std::string& source) {
  StorageInitialState out;
  if (table.rows.empty()) throw InputError(source, "the states table has no rows");
  const std::vector<double>& row = table.rows.front();
  for (int e = 0; e < 2; ++e) {
    const OpenSimNames& names = model.opensim_names[e];
    const std::string eye = e == 0 ? "right" : "left";
    double q[3];
    int found = 0;
    for (int k = 0; k < 3; ++k) {
      std::optional<size_t> c;
      double to_rad = 1, scale = 1;
      if (!names.joint.empty()) {
        c = table.column(names.joint + "/" + names.coordinates[k] + "/value");
        to_rad = table.in_degrees ? M_PI / 180 : 1.0;
        scale = names.coordinate_scale[k];
      }
      if (!c) {
        c = table.column(eye + "_" + std::string("hvt").substr(k, 1) + "_deg");
        to_rad = M_PI / 180;
        scale = 1;
      }
      if (c) {
        q[k] = scale * to_rad * row[*c];
        ++found;
      }
    }
    if (found == 3) out.pose[e] = FickAngles{q[0], q[1], q[2]};
    else if (found > 0) throw InputError(source, "the " + eye + " eye's pose needs all three coordinate columns");
  }
  bool any_activation = false;
  for (const std::string& l : table.labels)
    if (l.find("activation") != std::string::npos) any_activation = true;
  if (any_activation) {
    const StorageMuscleColumns cols = find_storage_muscle_columns(table, model, "activation", source);
    for (int e = 0; e < 2; ++e) {
      MuscleActivations a;
      for (Muscle m : kAllMuscles) a[m] = row[*(e == 0 ? cols.right : cols.left)[m]];
      out.activation[e] = a;
    }
  }
  return out;
}

}  // namespace eyesim
