#include "eyesim/engine/eye_model.hpp"

#include "eyesim/engine/finalize.hpp"

namespace eyesim {

Vec3 OculomotorModel::p_HEye(Side s) const {
  const double x = 0.5 * interpupillary_distance;
  return {s == Side::Right ? x : -x, 0.0, 0.0};
}

void build_muscle_curves(MuscleParameters& m) {
  m.curves.active_force_length = make_active_force_length_curve(m.active_force_length);
  m.curves.passive_force_length = make_passive_force_length_curve(m.passive_force_length);
  m.curves.force_velocity = make_force_velocity_curve(m.force_velocity);
  m.curves.force_velocity_at_rest = m.curves.force_velocity(0.0);
  m.curves.tendon_force_length = make_tendon_force_length_curve(m.tendon_force_length);
  m.curves.built = true;
  m.curves.built_active_force_length = m.active_force_length;
  m.curves.built_passive_force_length = m.passive_force_length;
  m.curves.built_force_velocity = m.force_velocity;
  m.curves.built_tendon_force_length = m.tendon_force_length;
}

EyeModel mirror_eye_model(const EyeModel& right) {
  EyeModel left = right;
  left.side = Side::Left;
  for (Muscle m : kAllMuscles) {
    MuscleParameters& p = left.muscles[m];
    p.p_OOri = mirror_to_left(p.p_OOri);
    p.p_OPul = mirror_to_left(p.p_OPul);
    p.p_EIns = mirror_to_left(p.p_EIns);
  }
  finalize_eye_model(left);  // a mirror keeps every invariant; this rebuilds the derived data
  return left;
}

}  // namespace eyesim
