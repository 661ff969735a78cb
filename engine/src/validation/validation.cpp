#include "eyesim/engine/validation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/main_sequence.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/orbital_tissue.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {
namespace {

constexpr auto row = make_validation_row;

std::string fmt_mm2(double x) {  // two decimals
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

// Minimum-effort innervation: round trip through statics, and the tensions Collins measured.
void add_innervation_rows(const OculomotorModel& model, std::vector<ValidationRow>& rows) {
  using units::deg_to_rad;
  // Solve, then apply the activations with solve_equilibrium from primary position: the pose
  // reached must be the target (5° grid of the ±30° field, both eyes, Listing torsion).
  double worst = 0;
  int unreachable = 0, total = 0;
  for (Side side : {Side::Right, Side::Left}) {
    for (double az = -30; az <= 30; az += 5) {
      for (double el = -30; el <= 30; el += 5) {
        ++total;
        const InnervationResult r =
            innervate_gaze(model.eye(side), GazeDirection{deg_to_rad(az), deg_to_rad(el)}, TorsionRule::Listing);
        if (!r.solved()) {
          ++unreachable;
          continue;
        }
        const EquilibriumResult e = solve_equilibrium(model.eye(side), r.activations);
        const double d = e.converged() ? std::max({std::abs(e.pose.h - r.pose.h), std::abs(e.pose.v - r.pose.v),
                                                   std::abs(e.pose.t - r.pose.t)})
                                       : 1.0;
        worst = std::max(worst, d);
      }
    }
  }
  rows.push_back(row("innervation.statics_round_trip", "innervate then statics: worst pose error (5 deg grid)", "deg",
                     units::rad_to_deg(worst), 0.0, 0.01, "issue #3 acceptance: within 0.01 deg of the target",
                     "reachable grid points, both eyes, Listing torsion; the unreachable ones are the next row"));
  rows.push_back(row("innervation.listing_unreachable", "Listing targets out of reach in the ±30 deg field", "points",
                     unreachable, 0, 0.5, "a healthy eye reaches its whole ±30 deg field (clinical Hess outer field)",
                     "both eyes, 5 deg grid, Listing torsion"));

  // Listing's law from the mechanics? With torsion free, how far does the effort-optimal torsion
  // land from Listing's plane over the ±30° field (10° grid, right eye)?
  {
    double worst_free = 0;
    for (double az = -30; az <= 30; az += 10)
      for (double el = -30; el <= 30; el += 10) {
        const InnervationResult r =
            innervate_gaze(model.right, GazeDirection{deg_to_rad(az), deg_to_rad(el)}, TorsionRule::Free);
        worst_free = std::max(worst_free, r.solved() ? std::abs(r.pose.t - compute_listing_torsion(r.pose.h, r.pose.v))
                                                     : units::kPi);
      }
    ValidationRow r = row("listing.free_torsion_worst", "free-torsion minimum effort: worst distance from Listing",
                          "deg", units::rad_to_deg(worst_free), 0, 1.0,
                          "Listing's plane is ~1 deg thick in humans (Haslwanter 1995); the seed and Miller argue "
                          "pulleys produce Listing's law",
                          "10 deg grid of the ±30 deg field, right eye, torsion free");
    r.above_word = "farther from Listing's plane";
    rows.push_back(r);
  }

  // Collins 1975: horizontal recti carry roughly 8-20 g in primary position, 8-12 g about 15°
  // out of their field. With the tonic law (effort about a0 = 0.1) and with pure Σa².
  const EyeModel& eye = model.right;
  const InnervationOptions tonic = clinic_innervation_law();
  auto tension_g = [&](double az_deg, Muscle m, const InnervationOptions& o) {
    const InnervationResult r = innervate_gaze(eye, GazeDirection{deg_to_rad(az_deg), 0}, TorsionRule::Listing, o);
    return r.solved() ? units::N_to_gf(r.tensions[m]) : std::numeric_limits<double>::quiet_NaN();
  };
  const char* collins = "Collins 1975 (via issue #3): 8-20 g per horizontal rectus in primary position";
  const char* collins15 = "Collins 1975 (via issue #3): 8-12 g about 15 deg out of the muscle's field";
  // a0 was calibrated on these four (docs/model.md §Innervation): calibration rows, kept as
  // regression checks.
  auto tension_row = [&](std::string id, std::string quantity, double ours, double reference, double tolerance,
                         const char* source, std::string note, RowKind kind) {
    ValidationRow r = row(std::move(id), std::move(quantity), "g", ours, reference, tolerance, source, std::move(note));
    r.kind = kind;
    r.above_word = "too strong";
    r.below_word = "too weak";
    rows.push_back(r);
  };
  tension_row("tension.primary.LR.tonic", "LR tension at primary, tonic law a0=0.1", tension_g(0, Muscle::LR, tonic),
              14, 6, collins, "range 8-20 g; a0 was calibrated on it (docs/model.md)", RowKind::Calibration);
  tension_row("tension.primary.MR.tonic", "MR tension at primary, tonic law a0=0.1", tension_g(0, Muscle::MR, tonic),
              14, 6, collins, "range 8-20 g; a0 was calibrated on it (docs/model.md)", RowKind::Calibration);
  tension_row("tension.out15.LR.tonic", "LR tension 15 deg out of field (adducted), tonic",
              tension_g(-15, Muscle::LR, tonic), 10, 2, collins15,
              "range 8-12 g; right eye az -15 = adduction; a0 was calibrated on it", RowKind::Calibration);
  tension_row("tension.out15.MR.tonic", "MR tension 15 deg out of field (abducted), tonic",
              tension_g(15, Muscle::MR, tonic), 10, 2, collins15,
              "range 8-12 g; right eye az +15 = abduction; a0 was calibrated on it", RowKind::Calibration);
  tension_row("tension.primary.LR.effort", "LR tension at primary, pure effort sum a^2",
              tension_g(0, Muscle::LR, InnervationOptions{}), 14, 6, collins,
              "range 8-20 g; pure sum a^2 has no tuned parameter", RowKind::Validation);
  // Collins' parabola: each horizontal rectus pulls harder 30° into its field than at primary.
  for (Muscle m : {Muscle::LR, Muscle::MR}) {
    const double in_field_az = m == Muscle::LR ? 30 : -30;  // right eye: LR abducts (az +), MR adducts
    const double rise = tension_g(in_field_az, m, tonic) - tension_g(0, m, tonic);
    const std::string name(muscle_name(m));
    rows.push_back(make_lower_bound_row(
        "tension.rise30." + name, name + " tension rise, primary to 30 deg in field, tonic", "g", rise, 0,
        "Collins 1975 (via issue #3): tension rises into the field (towards ~40 g at extreme gaze)", "check: rise > 0"));
  }
}

// Saccade main sequence (horizontal, right eye, from primary position; main_sequence.hpp): peak
// velocity against the normative values at 5/15/30° and duration against 2.2·A + 21 ms at
// 5/10/15/20/30°.
void add_dynamics_rows(const OculomotorModel& model, std::vector<ValidationRow>& rows) {
  struct Human {
    double amplitude, peak, sd;  // peak 0: no normative peak velocity at this amplitude
  };
  const std::vector<Human> human{{5, 213, 29}, {10, 0, 0}, {15, 352, 50}, {20, 0, 0}, {30, 455, 67}};
  std::vector<double> amplitudes;
  for (const Human& h : human) amplitudes.push_back(h.amplitude);
  const std::vector<SaccadeMetrics> ms = compute_main_sequence(model, amplitudes);
  // Nothing here is fitted to the main sequence: the burst's saturation constant (9 deg) is
  // Broomhead et al.'s, v_max OpenSim's default, the burst reserve UPAT's F_max, the viscosity
  // Robinson's 0.2 s (docs/validation.md).
  for (size_t k = 0; k < human.size(); ++k) {
    const Human& h = human[k];
    const std::string a = std::to_string(static_cast<int>(h.amplitude));
    if (h.peak > 0) {
      ValidationRow pv = row("saccade.peak_velocity." + a, a + " deg saccade: peak velocity", "deg/s",
                             ms[k].peak_velocity_dps, h.peak, h.sd,
                             "human main sequence (infrared VOG; issue #4): 213/352/455 deg/s +- SD at 5/15/30 deg",
                             "one SD of the normative values");
      pv.above_word = "too fast";
      pv.below_word = "too slow";
      rows.push_back(pv);
    }
    const double human_duration = 2.2 * h.amplitude + 21;
    ValidationRow du = row("saccade.duration." + a, a + " deg saccade: duration (speed > 20 deg/s)", "ms",
                           ms[k].duration_ms, human_duration, 0.2 * human_duration,
                           "human main sequence: duration ~ 2.2*A + 21 ms", "+-20 %");
    du.above_word = "too long";
    du.below_word = "too short";
    rows.push_back(du);
    rows.push_back(row("saccade.landing." + a, a + " deg saccade: distance from the target where the eye stops", "deg",
                       ms[k].landing_error_deg, 0, 0.5, "issue #4: final position within 0.5 deg of the target",
                       "the pulse is solved per eye (solve_pulse); a failure means it could not be matched"));
    rows.push_back(row("saccade.drift." + a, a + " deg saccade: drift over the 500 ms after it stops", "deg",
                       ms[k].drift_deg, 0, 0.1, "issue #4: no drift beyond 0.1 deg over the following 500 ms",
                       "post-saccadic drift: the pulse-step mismatch left to the plant's slow time constant"));
  }
}

// The tissue viscosity was bisected to Robinson's 0.2 s (docs/model.md §Tissue viscosity): a
// calibration row.
void add_plant_time_constant_row(const OculomotorModel& model, std::vector<ValidationRow>& rows) {
  const double t63 = compute_plant_time_constant(model);
  ValidationRow r = row("plant.time_constant", "plant time constant (63 % of the return from 20 deg)", "s", t63, 0.2,
                        0.02, "Robinson 1964: the oculomotor plant's dominant time constant ~0.2 s",
                        "the tissue viscosity was bisected to it (docs/model.md): a regression check");
  r.kind = RowKind::Calibration;
  r.above_word = "too slow";
  r.below_word = "too fast";
  rows.push_back(r);
}

}  // namespace

double compute_plant_time_constant(const OculomotorModel& model) {
  using units::deg_to_rad;
  constexpr double kStepTime = 0.005;  // s: the innervation steps back to primary here
  const InnervationOptions law = clinic_innervation_law();
  const ExcitationFunction u = make_gaze_sequence(model.right, model.left,
                                                  {{0, {deg_to_rad(20), 0}, false}, {kStepTime, {0, 0}, false}}, law);
  SimulationOptions o;
  o.simulate_left = false;
  const auto traj = simulate(model.right, model.left, u, 1.5, 2000, o);
  const double h0 = traj.front().right.pose.h, h1 = traj.back().right.pose.h;
  for (const auto& s : traj)
    if ((s.right.pose.h - h0) > 0.632 * (h1 - h0)) return s.time - kStepTime;
  return std::numeric_limits<double>::quiet_NaN();
}

ValidationRow make_validation_row(std::string id, std::string quantity, std::string unit, double ours,
                                  double reference, double tolerance, std::string source, std::string note) {
  ValidationRow r;
  r.id = std::move(id);
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.ours = ours;
  r.reference = reference;
  r.tolerance = tolerance;
  r.source = std::move(source);
  r.note = std::move(note);
  r.pass = std::isfinite(ours) && std::abs(ours - reference) <= tolerance;
  return r;
}

ValidationRow make_lower_bound_row(std::string id, std::string quantity, std::string unit, double ours, double bound,
                                   std::string source, std::string note) {
  ValidationRow r = make_validation_row(std::move(id), std::move(quantity), std::move(unit), ours, bound, 0,
                                        std::move(source), std::move(note));
  r.lower_bound = true;
  r.pass = std::isfinite(ours) && ours > bound;
  return r;
}

std::vector<ValidationRow> run_engine_validation(const OculomotorModel& model) {
  using units::deg_to_rad;
  using units::rad_to_deg;
  std::vector<ValidationRow> rows;

  // Listing's law: Fick torsion of the Listing pose at 30° adduction + 30° elevation.
  rows.push_back(row("listing.torsion_30_30", "Listing torsion at h=30, v=30", "deg",
                     rad_to_deg(compute_listing_torsion(deg_to_rad(30), deg_to_rad(30))), 8.2, 0.05,
                     "SEE++ manual (false torsion 8.2 deg at 30/30), reference/clinical-conventions.md b4",
                     "closed form tan(t/2)=tan(h/2)tan(v/2); SEE++ prints one decimal"));
  rows.push_back(row("listing.torsion_40_40", "Listing torsion at h=40, v=40", "deg",
                     rad_to_deg(compute_listing_torsion(deg_to_rad(40), deg_to_rad(40))), 15.0, 0.5,
                     "Duane's text via reference/clinical-conventions.md b4 (~15 deg at 40/40)",
                     "the source gives whole degrees"));

  // Orbital tissue: the seed's claim about the cubic term, on the loaded model's tissue. The share
  // is a ratio of torques, so it needs no unit conversion: k3·θ³ / (k·θ + k3·θ³) at θ = 20°.
  {
    const OrbitalTissueParameters& tissue = model.right.tissue;
    const double e = deg_to_rad(20);
    const double linear = tissue.k_linear * e, cubic = tissue.k_cubic * e * e * e;
    const double k_p_g_per_deg = units::N_to_gf(tissue.k_linear * deg_to_rad(1) / model.right.globe_radius);
    ValidationRow r = row("tissue.cubic_share_20deg", "cubic share of the model's tissue force at 20 deg", "%",
                          linear + cubic > 0 ? 100 * cubic / (linear + cubic) : std::numeric_limits<double>::quiet_NaN(),
                          11.0, 1.0, "OpenEyeSim paper, 'Other components': 'around 11% of total elasticity force'",
                          "the paper's figure holds for Robinson's k_p = 0.48 g/deg, not for the 0.32 g/deg the paper "
                          "itself uses; the model's k_p is " + fmt_mm2(k_p_g_per_deg) +
                              " g/deg (docs/validation.md): shown, not checked");
    r.informational = true;
    rows.push_back(r);
  }

  // Primary-position path lengths against the seed's Table 1 "Length" row. Several Table 1
  // coordinates are whole millimetres, so ±0.5 mm rounding per coordinate gives up to ~1 mm of
  // length: that is the resolution of the published data, and the tolerance.
  PerMuscle<MusclePath> paths;
  compute_muscle_paths(model.right, FickAngles{}, false, paths);
  for (Muscle m : kAllMuscles) {
    const double published = model.published_path_length[m];
    if (!std::isfinite(published) || m == Muscle::SO) continue;  // SO row is not a path length
    const MuscleParameters& p = model.right.muscles[m];
    const double straight = (p.p_OPul - p.p_OOri).norm() + (p.p_EIns - p.p_OPul).norm();
    const std::string name(muscle_name(m));
    ValidationRow r = row("path_length." + name, name + " path length at primary", "mm", paths[m].length * 1e3,
                          published * 1e3, 1.0, "OpenEyeSim paper Table 1, 'Length'",
                          "ours from the Table 1 coordinates with the analytic globe wrap; tolerance = the "
                          "~1 mm resolution of the whole-millimetre coordinates");
    if (published < straight - 1e-3 * 0.5) {
      r.informational = true;
      r.note = "the published length is " + fmt_mm2(units::m_to_mm(straight - published)) +
               " mm below the straight-line lower bound " + fmt_mm2(units::m_to_mm(straight)) +
               " mm through the published origin, pulley and insertion: no path through those points "
               "has it (docs/validation.md)";
    } else if (m == Muscle::IO) {
      // Investigated in docs/validation.md: 34.03 mm lies between the straight origin-insertion
      // line and the full geodesic, so it fits only a partial wrap, which the paper's (unpublished)
      // OpenSim wrap object must have produced. Reported, not checked; nothing is tuned to it.
      r.informational = true;
      r.note = "the published length lies between the straight line (" + fmt_mm2(units::m_to_mm(straight)) +
               " mm) and the full geodesic over the globe: the paper's OpenSim wrap object (not "
               "published) wrapped the IO less; docs/validation.md";
    }
    rows.push_back(r);
  }
  add_innervation_rows(model, rows);
  add_dynamics_rows(model, rows);
  add_plant_time_constant_row(model, rows);
  apply_known_limitations(rows);
  return rows;
}

}  // namespace eyesim
