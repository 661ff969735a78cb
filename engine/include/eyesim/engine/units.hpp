#pragma once
/// The only place where clinical units meet SI (DESIGN.md §2).
/// Inside the engine every quantity is SI (m, N, s, rad, kg); mm, gram-force, degrees and prism
/// dioptres exist only in files, CLI/HTTP input/output and reports, and cross over here.
#include <cmath>
#include <numbers>

namespace eyesim::units {

inline constexpr double kGramForce = 9.80665e-3;  ///< N per gram-force (standard gravity)
inline constexpr double kPi = std::numbers::pi;

constexpr double mm_to_m(double mm) { return mm * 1e-3; }
constexpr double m_to_mm(double m) { return m * 1e3; }
constexpr double gf_to_N(double gf) { return gf * kGramForce; }
constexpr double N_to_gf(double n) { return n / kGramForce; }
constexpr double g_to_kg(double g) { return g * 1e-3; }
constexpr double kg_to_g(double kg) { return kg * 1e3; }
constexpr double ms_to_s(double ms) { return ms * 1e-3; }
constexpr double s_to_ms(double s) { return s * 1e3; }
constexpr double s_to_us(double s) { return s * 1e6; }
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// Prism dioptres of an angle: PD = 100·tan(angle) (Prentice; per component, never summed).
inline double rad_to_pd(double rad) { return 100.0 * std::tan(rad); }
inline double pd_to_rad(double pd) { return std::atan(pd / 100.0); }

}  // namespace eyesim::units
