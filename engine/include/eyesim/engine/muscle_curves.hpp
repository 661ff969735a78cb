#pragma once
/// The Millard 2012 muscle curves (active force–length, passive force–length, force–velocity,
/// tendon force–length) built from their OpenSim parameters (reference/model-physics.md §2.2–2.5,
/// docs/model.md §Muscle curves). All curves are dimensionless: lengths in units of the optimal
/// fibre length l_opt (or tendon slack length), forces in units of F_max, velocities in units of
/// v_max·l_opt with negative = shortening.
#include "eyesim/engine/curves.hpp"

namespace eyesim {

/// OpenSim ActiveForceLengthCurve parameters. Defaults are OpenSim's; the eye model files set
/// the UPAT values (0.55, 0.7, 1.8, 2.4, 0).
struct ActiveForceLengthParams {
  double min_norm_active_fiber_length = 0.4441;  ///< x0: force reaches minimum_value here
  double transition_norm_fiber_length = 0.73;    ///< x1: end of the shallow ascending limb
  double max_norm_active_fiber_length = 1.8123;  ///< x3
  double shallow_ascending_slope = 0.8616;
  double minimum_value = 0.1;
  bool operator==(const ActiveForceLengthParams&) const = default;
};

/// OpenSim FiberForceLengthCurve parameters. stiffness_at_one_norm_force <= 0 means "unset":
/// OpenSim's all-or-none rule then uses k_iso = 2/(e1 - e0), k_low = 0.2, curviness 0.75.
struct PassiveForceLengthParams {
  double strain_at_zero_force = 0.0;       ///< e0: passive force starts at l = 1 + e0
  double strain_at_one_norm_force = 0.7;   ///< e1: passive force equals F_max at l = 1 + e1
  double stiffness_at_one_norm_force = 0;  ///< k_iso (0 = OpenSim default rule)
  double stiffness_at_low_force = 0;       ///< k_low (0 = OpenSim default rule)
  double curviness = -1;                   ///< in [0, 1]; < 0 = OpenSim default rule
  bool operator==(const PassiveForceLengthParams&) const = default;
};

/// OpenSim ForceVelocityCurve parameters (defaults are OpenSim's).
struct ForceVelocityParams {
  double concentric_slope_at_vmax = 0.0;
  double concentric_slope_near_vmax = 0.25;
  double isometric_slope = 5.0;
  double eccentric_slope_at_vmax = 0.0;
  double eccentric_slope_near_vmax = 0.15;
  double max_eccentric_velocity_force_multiplier = 1.4;
  double concentric_curviness = 0.6;
  double eccentric_curviness = 0.9;
  bool operator==(const ForceVelocityParams&) const = default;
};

/// OpenSim TendonForceLengthCurve parameters; stiffness <= 0 means the default rule
/// k_iso = 1.375/e_iso, toe force 2/3, curviness 0.5.
struct TendonForceLengthParams {
  double strain_at_one_norm_force = 0.049;
  double stiffness_at_one_norm_force = 0;
  double norm_force_at_toe_end = 2.0 / 3.0;
  double curviness = 0.5;
  bool operator==(const TendonForceLengthParams&) const = default;
};

/// Each builder checks OpenSim's parameter constraints and throws std::invalid_argument naming
/// the parameter that violates them.
SmoothSegmentedCurve make_active_force_length_curve(const ActiveForceLengthParams& p);
SmoothSegmentedCurve make_passive_force_length_curve(const PassiveForceLengthParams& p);
SmoothSegmentedCurve make_force_velocity_curve(const ForceVelocityParams& p);
SmoothSegmentedCurve make_tendon_force_length_curve(const TendonForceLengthParams& p);

}  // namespace eyesim
