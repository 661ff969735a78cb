#include "eyesim/engine/muscle_curves.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace eyesim {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

SmoothSegmentedCurve make_active_force_length_curve(const ActiveForceLengthParams& p) {
  // reference/model-physics.md §2.2 (OpenSim createFiberActiveForceLengthCurve, curviness 1).
  const double x0 = p.min_norm_active_fiber_length, x1 = p.transition_norm_fiber_length;
  const double x2 = 1.0, x3 = p.max_norm_active_fiber_length;
  const double ylow = p.minimum_value, dydx = p.shallow_ascending_slope;
  require(x0 >= 0 && x0 < x1, "min_norm_active_fiber_length must be >= 0 and < transition_norm_fiber_length");
  require(x1 < 1, "transition_norm_fiber_length must be < 1");
  require(x3 > 1, "max_norm_active_fiber_length must be > 1");
  require(ylow >= 0 && ylow < 1, "minimum_value must be in [0, 1)");
  require(dydx >= 0 && dydx < (1 - ylow) / (x2 - x1),
          "shallow_ascending_slope must be >= 0 and < (1 - minimum_value)/(1 - transition_norm_fiber_length)");
  const double c = 1.0;
  const double xDelta = 0.05 * x2;
  const double xs = x2 - xDelta;
  const double y0 = 0.0;
  const double y1 = 1 - dydx * (xs - x1);
  const double dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
  const double x01 = x0 + 0.5 * (x1 - x0), y01 = y0 + 0.5 * (y1 - y0);
  const double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1 - y1);
  const double x23 = (x2 + xDelta) + 0.5 * (x3 - (x2 + xDelta)), y23 = 0.5;
  const double dydx23 = (0 - 1) / ((x3 - xDelta) - (x2 + xDelta));
  return SmoothSegmentedCurve({{x0, ylow, 0, x01, y01, dydx01, c},
                               {x01, y01, dydx01, x1s, y1s, dydx, c},
                               {x1s, y1s, dydx, x2, 1, 0, c},
                               {x2, 1, 0, x23, y23, dydx23, c},
                               {x23, y23, dydx23, x3, ylow, 0, c}});
}

SmoothSegmentedCurve make_passive_force_length_curve(const PassiveForceLengthParams& p) {
  // reference/model-physics.md §2.3 (OpenSim createFiberForceLengthCurve).
  const double e0 = p.strain_at_zero_force, e1 = p.strain_at_one_norm_force;
  require(e1 > e0, "strain_at_one_norm_force must be > strain_at_zero_force");
  const bool use_default = p.stiffness_at_one_norm_force <= 0;
  const double kIso = use_default ? 2.0 / (e1 - e0) : p.stiffness_at_one_norm_force;
  const double kLow = use_default ? 0.2 : p.stiffness_at_low_force;
  const double curv = use_default ? 0.75 : p.curviness;
  require(kIso > 1.0 / (e1 - e0), "stiffness_at_one_norm_force must be > 1/(e1 - e0)");
  require(kLow > 0 && kLow < 1.0 / (e1 - e0), "stiffness_at_low_force must be in (0, 1/(e1 - e0))");
  require(curv >= 0 && curv <= 1, "curviness must be in [0, 1]");
  const double xZ = 1 + e0, xI = 1 + e1;
  const double delta = std::min(0.1 / kIso, 0.1 * (xI - xZ));
  const double xL = xZ + delta, xFoot = xZ + 0.5 * delta;
  const double yL = kLow * (xL - xFoot);
  return SmoothSegmentedCurve({{xZ, 0, 0, xL, yL, kLow, curv}, {xL, yL, kLow, xI, 1, kIso, curv}});
}

SmoothSegmentedCurve make_force_velocity_curve(const ForceVelocityParams& p) {
  // reference/model-physics.md §2.4 (OpenSim createFiberForceVelocityCurve).
  const double dC = p.concentric_slope_at_vmax, dNC = p.concentric_slope_near_vmax;
  const double dIso = p.isometric_slope, dE = p.eccentric_slope_at_vmax;
  const double dNE = p.eccentric_slope_near_vmax, fE = p.max_eccentric_velocity_force_multiplier;
  require(fE > 1, "max_eccentric_velocity_force_multiplier must be > 1");
  require(dC >= 0 && dC < 1, "concentric_slope_at_vmax must be in [0, 1)");
  require(dNC > dC && dNC <= 1, "concentric_slope_near_vmax must be in (concentric_slope_at_vmax, 1]");
  require(dIso > 1, "isometric_slope must be > 1");
  require(dE >= 0 && dE < fE - 1, "eccentric_slope_at_vmax must be in [0, fmax_ecc - 1)");
  require(dNE >= dE && dNE < fE - 1, "eccentric_slope_near_vmax must be in [eccentric_slope_at_vmax, fmax_ecc - 1)");
  require(p.concentric_curviness >= 0 && p.concentric_curviness <= 1, "concentric_curviness must be in [0, 1]");
  require(p.eccentric_curviness >= 0 && p.eccentric_curviness <= 1, "eccentric_curviness must be in [0, 1]");
  const double xC = -1, yC = 0, xNC = -0.9;
  const double yNC = yC + 0.5 * dNC * (xNC - xC) + 0.5 * dC * (xNC - xC);
  const double xE = 1, yE = fE, xNE = 0.9;
  const double yNE = yE + 0.5 * dNE * (xNE - xE) + 0.5 * dE * (xNE - xE);
  const double cC = p.concentric_curviness, cE = p.eccentric_curviness;
  return SmoothSegmentedCurve({{xC, yC, dC, xNC, yNC, dNC, cC},
                               {xNC, yNC, dNC, 0, 1, dIso, cC},
                               {0, 1, dIso, xNE, yNE, dNE, cE},
                               {xNE, yNE, dNE, xE, yE, dE, cE}});
}

SmoothSegmentedCurve make_tendon_force_length_curve(const TendonForceLengthParams& p) {
  // reference/model-physics.md §2.5 (OpenSim createTendonForceLengthCurve).
  const double eIso = p.strain_at_one_norm_force;
  require(eIso > 0, "strain_at_one_norm_force must be > 0");
  const double kIso = p.stiffness_at_one_norm_force > 0 ? p.stiffness_at_one_norm_force : 1.375 / eIso;
  const double fToe = p.norm_force_at_toe_end;
  require(kIso > 1.0 / eIso, "stiffness_at_one_norm_force must be > 1/strain_at_one_norm_force");
  require(fToe > 0 && fToe < 1, "norm_force_at_toe_end must be in (0, 1)");
  require(p.curviness >= 0 && p.curviness <= 1, "curviness must be in [0, 1]");
  const double x0 = 1, y0 = 0, dydx0 = 0;
  const double xIso = 1 + eIso;
  const double xToe = (fToe - 1) / kIso + xIso;
  const double xFoot = 1 + (xToe - 1) / 10.0;
  const double yToeMid = 0.5 * fToe;
  const double xToeMid = (yToeMid - 1) / kIso + xIso;
  const double dydxToeMid = yToeMid / (xToeMid - xFoot);
  const double xToeCtrl = xFoot + 0.5 * (xToeMid - xFoot);
  const double yToeCtrl = dydxToeMid * (xToeCtrl - xFoot);
  return SmoothSegmentedCurve({{x0, y0, dydx0, xToeCtrl, yToeCtrl, dydxToeMid, p.curviness},
                               {xToeCtrl, yToeCtrl, dydxToeMid, xToe, fToe, kIso, p.curviness}});
}

}  // namespace eyesim
