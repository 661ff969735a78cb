// Chronic palsies (docs/clinical.md §Chronic palsies): the antagonists' sarcomeres adapt to the
// position in which the palsy holds the eye.
#include <algorithm>
#include <cmath>

#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/finalize.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/statics.hpp"

namespace eyesim::clinical {

std::vector<Muscle> palsied_muscles(const Disorder& d) {
  if (d.type == DisorderType::MusclePalsy) return {*d.muscle};
  if (d.type != DisorderType::NervePalsy) return {};
  switch (d.nerve) {
    case Nerve::VI: return {Muscle::LR};
    case Nerve::IV: return {Muscle::SO};
    case Nerve::III: {
      std::vector<Muscle> out;
      if (d.division != NerveDivision::Inferior) out.push_back(Muscle::SR);
      if (d.division != NerveDivision::Superior) out.insert(out.end(), {Muscle::MR, Muscle::IR, Muscle::IO});
      return out;
    }
  }
  return {};
}

Muscle ipsilateral_antagonist(Muscle m) {
  switch (m) {
    case Muscle::LR: return Muscle::MR;
    case Muscle::MR: return Muscle::LR;
    case Muscle::SR: return Muscle::IR;
    case Muscle::IR: return Muscle::SR;
    case Muscle::SO: return Muscle::IO;
    case Muscle::IO: return Muscle::SO;
  }
  return m;
}

std::vector<Muscle> adapt_chronic_antagonists(PatientEye& eye, const std::vector<Disorder>& disorders) {
  std::vector<Muscle> paretic, adapted, contracted;
  bool chronic = false;
  for (const Disorder& d : disorders)
    for (Muscle m : palsied_muscles(d)) {
      paretic.push_back(m);
      chronic = chronic || d.onset == Onset::Chronic;
    }
  if (!chronic) return adapted;
  auto contains = [](const std::vector<Muscle>& v, Muscle m) { return std::find(v.begin(), v.end(), m) != v.end(); };
  for (const Disorder& d : disorders) {
    if (d.onset != Onset::Chronic) continue;
    for (Muscle m : palsied_muscles(d)) {
      const Muscle a = ipsilateral_antagonist(m);
      if (!contains(paretic, a) && !contains(adapted, a)) adapted.push_back(a);
    }
  }
  // The habitual position: where the palsied eye rests when the other eye fixes straight ahead,
  // i.e. under the healthy primary-position command (Hering's law; the Hess chart's centre).
  // Serial sarcomeres are removed until the fibre at the habitual length has the sarcomere length
  // it had in primary position (rigid tendon: fibre = path − tendon slack). The contracted muscle
  // moves the habitual position further, so the adaptation is repeated on the adapted eye until the
  // position no longer moves: the chronic state is the fixed point of the rule, not its first step.
  // The rounds converge geometrically (the chronic complete VI palsy: 10.1, 12.8, 13.7, ... 14.2 deg,
  // each move ~0.37 of the last; 11 rounds to 1e-5 rad).
  EyeModel acute = eye.model;
  finalize_eye_model(acute);
  PerMuscle<MusclePath> at_primary, at_habitual;
  compute_muscle_paths(acute, FickAngles{}, false, at_primary);
  const EyeModel original = eye.model;
  FickAngles previous{};
  constexpr int kMaxRounds = 50;
  constexpr double kSettled = 1e-5;  // rad
  for (int round = 0; round < kMaxRounds; ++round) {
    EyeModel current = eye.model;
    finalize_eye_model(current);
    PatientEye probe{current, eye.reference, eye.innervation};
    const EquilibriumResult habitual = solve_equilibrium(current, route_innervation(probe, eye.innervation.primary_command));
    if (habitual.status != EquilibriumStatus::Converged) {
      eye.model = original;  // as before any round: the palsy stays acute
      return {};
    }
    const double moved = std::max({std::abs(habitual.pose.h - previous.h), std::abs(habitual.pose.v - previous.v),
                                   std::abs(habitual.pose.t - previous.t)});
    if (round > 0 && moved < kSettled) break;
    previous = habitual.pose;
    compute_muscle_paths(acute, habitual.pose, false, at_habitual);
    contracted.clear();
    for (Muscle a : adapted) {
      const MuscleParameters& o = original.muscles[a];
      MuscleParameters& p = eye.model.muscles[a];
      const double fibre_primary = at_primary[a].length - o.tendon_slack_length;
      const double fibre_habitual = at_habitual[a].length - o.tendon_slack_length;
      if (!(fibre_primary > 0 && fibre_habitual > 0) || fibre_habitual >= fibre_primary) continue;  // not shortened
      p.optimal_fiber_length = o.optimal_fiber_length * fibre_habitual / fibre_primary;
      p.max_contraction_velocity = o.max_contraction_velocity * o.optimal_fiber_length / p.optimal_fiber_length;  // the same absolute speed
      contracted.push_back(a);
    }
    if (contracted.empty()) break;
  }
  return contracted;
}

}  // namespace eyesim::clinical
