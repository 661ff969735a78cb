// Prepared base models (prepared_model.hpp): built once with the unprepared code, then only read.
#include "eyesim/clinical/prepared_model.hpp"

#include <cmath>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/engine/model_io.hpp"
#include "hess_drive.hpp"

namespace eyesim::clinical {
namespace {

bool same_bits(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

}  // namespace

const PreparedDrive* PreparedEye::find(const GazeDirection& gaze) const {
  for (const PreparedDrive& d : drives)
    if (same_bits(d.gaze.az, gaze.az) && same_bits(d.gaze.el, gaze.el)) return &d;
  return nullptr;
}

const InnervationResult* PreparedEye::find_command(const GazeDirection& gaze) const {
  if (const PreparedDrive* d = find(gaze)) return &d->command;
  for (const PreparedCommand& p : probes)
    if (same_bits(p.gaze.az, gaze.az) && same_bits(p.gaze.el, gaze.el)) return &p.command;
  return nullptr;
}

bool uses_prepared_law(const HessOptions& o) {
  // Every field of InnervationOptions (innervation.hpp): a field added there must be added here.
  // Except compute_metabolic_rate: the Hess procedure turns it off for every command, prepared or not
  // (hess_command_options), so it does not change what a drive is.
  const InnervationOptions& a = o.innervation;
  const InnervationOptions b = HessOptions{}.innervation;
  return counter_roll(Side::Right, o) == 0 && a.objective == b.objective && a.solver == b.solver &&
         a.weights.values == b.weights.values && a.tonic_level == b.tonic_level && a.tolerance == b.tolerance &&
         a.warm_start == nullptr && b.warm_start == nullptr &&
         a.find_nearest_if_unreachable == b.find_nearest_if_unreachable && a.free_torsion_range == b.free_torsion_range;
}

PreparedModels::PreparedModels(std::vector<std::shared_ptr<const PreparedModel>> models) : models_(std::move(models)) {}

const PreparedModel* PreparedModels::find(const std::string& model_name) const {
  const std::string& name = model_name.empty() ? std::string(default_model_name()) : model_name;
  for (const auto& m : models_)
    if (m->name == name) return m.get();
  return nullptr;
}

std::shared_ptr<const PreparedModel> prepare_model(const std::string& name) {
  auto m = std::make_shared<PreparedModel>();
  m->name = name;
  Patient healthy;  // no edits, disorders, surgeries or globe radius
  healthy.model = name;
  const PatientEyes eyes = build_patient_eyes(healthy, "pre-op");
  m->base = eyes.base;
  const std::vector<HessTarget> targets = default_hess_targets();
  for (const Side side : {Side::Right, Side::Left}) {
    const PatientEye& e = eyes.eye(side);
    PreparedEye& p = side == Side::Right ? m->right : m->left;
    p.reference = e.reference;
    p.primary_command = e.innervation.primary_command;
    for (const HessTarget& t : targets) {
      p.drives.push_back(detail::compute_prepared_drive(e, t.target));
      for (int k = 0; k < 2; ++k) {
        const GazeDirection probe = detail::fd_probe_gaze(t.target, k);
        p.probes.push_back({probe, detail::reference_command(e, probe, HessOptions{})});
      }
    }
  }
  return m;
}

PreparedModels prepare_builtin_models() {
  std::vector<std::shared_ptr<const PreparedModel>> models;
  for (const std::string& name : builtin_model_names()) models.push_back(prepare_model(name));
  return PreparedModels(std::move(models));
}

}  // namespace eyesim::clinical
