#include "eyesim/engine/validation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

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

std::string fmt_mm2(double x) {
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
  {
    ValidationRow r = row("innervation.listing_unreachable", "Listing targets out of reach in the ±30 deg field", "points",
                          unreachable, 0, 0.5, "a healthy eye reaches its whole ±30 deg field (clinical Hess outer field)",
                          "up-and-out/up-and-in corners (el >= 25 deg): the weak elevators (IO 26.6 g, SR 55.9 g) cannot "
                          "hold Listing's extorsion/intorsion there with these parameters; docs/validation.md");
    r.limitation = !r.pass;
    rows.push_back(r);
  }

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
                          "fixed (passive) pulleys do not: effort-optimal torsion follows the muscles' torque "
                          "directions (e.g. intorsion in straight upgaze); docs/validation.md");
    r.limitation = !r.pass;
    rows.push_back(r);
  }

  // Collins 1975: horizontal recti carry roughly 8-20 g in primary position, 8-12 g about 15°
  // out of their field. With the tonic law (effort about a0 = 0.1) and with pure Σa².
  const EyeModel& eye = model.right;
  InnervationOptions tonic;
  tonic.objective = InnervationObjective::Tonic;
  auto tension_g = [&](double az_deg, Muscle m, const InnervationOptions& o) {
    const InnervationResult r = innervate_gaze(eye, GazeDirection{deg_to_rad(az_deg), 0}, TorsionRule::Listing, o);
    return r.solved() ? units::N_to_gf(r.tensions[m]) : std::numeric_limits<double>::quiet_NaN();
  };
  const char* collins = "Collins 1975 (via issue #3): 8-20 g per horizontal rectus in primary position";
  const char* collins15 = "Collins 1975 (via issue #3): 8-12 g about 15 deg out of the muscle's field";
  rows.push_back(row("tension.primary.LR.tonic", "LR tension at primary, tonic law a0=0.1", "g",
                     tension_g(0, Muscle::LR, tonic), 14, 6, collins, "range 8-20 g"));
  rows.push_back(row("tension.primary.MR.tonic", "MR tension at primary, tonic law a0=0.1", "g",
                     tension_g(0, Muscle::MR, tonic), 14, 6, collins, "range 8-20 g"));
  rows.push_back(row("tension.out15.LR.tonic", "LR tension 15 deg out of field (adducted), tonic", "g",
                     tension_g(-15, Muscle::LR, tonic), 10, 2, collins15, "range 8-12 g; right eye az -15 = adduction"));
  {
    ValidationRow r = row("tension.out15.MR.tonic", "MR tension 15 deg out of field (abducted), tonic", "g",
                          tension_g(15, Muscle::MR, tonic), 10, 2, collins15,
                          "range 8-12 g; right eye az +15 = abduction");
    if (!r.pass) {
      // Investigated: almost all of it is passive — the stretched MR's UPAT passive curve (onset
      // 0.18 l_opt below the optimum) rises faster than Collins' muscles; docs/validation.md.
      r.limitation = true;
      r.note = "the stretched MR's passive force (UPAT's passive curve placed at the optimum) rises faster than "
               "Collins' data; docs/validation.md";
    }
    rows.push_back(r);
  }
  {
    ValidationRow r = row("tension.primary.LR.effort", "LR tension at primary, pure effort sum a^2", "g",
                          tension_g(0, Muscle::LR, InnervationOptions{}), 14, 6, collins,
                          "pure sum a^2 innervates almost nothing at primary because the passive forces balance "
                          "there: why the clinic uses the tonic law (DESIGN.md, docs/model.md)");
    r.limitation = !r.pass;
    rows.push_back(r);
  }
  // Collins' parabola: each horizontal rectus pulls harder 30° into its field than at primary.
  for (Muscle m : {Muscle::LR, Muscle::MR}) {
    const double in_field_az = m == Muscle::LR ? 30 : -30;  // right eye: LR abducts (az +), MR adducts
    const double rise = tension_g(in_field_az, m, tonic) - tension_g(0, m, tonic);
    const std::string name(muscle_name(m));
    ValidationRow r{"tension.rise30." + name, name + " tension rise, primary to 30 deg in field, tonic", "g", rise, 0,
                    0, "Collins 1975 (via issue #3): tension rises into the field (towards ~40 g at extreme gaze)",
                    "check: rise > 0", rise > 0};
    if (!r.pass) {
      r.limitation = true;
      r.note = "the agonist shortens to ~0.68 l_opt, on UPAT's steep ascending limb (f_L ~0.35), and the optimiser "
               "lowers its antagonist instead of raising it; docs/validation.md";
    }
    rows.push_back(r);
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
  const char* why = "nothing here is fitted to the main sequence: the burst's saturation constant (9 deg) is "
                    "Broomhead et al.'s, v_max OpenSim's default, the burst reserve UPAT's F_max, the viscosity "
                    "Robinson's 0.2 s; small saccades come out a little fast (VOG peak velocities are a lower "
                    "bound, the issue says); docs/validation.md";
  for (size_t k = 0; k < human.size(); ++k) {
    const Human& h = human[k];
    const std::string a = std::to_string(static_cast<int>(h.amplitude));
    if (h.peak > 0) {
      ValidationRow pv = row("saccade.peak_velocity." + a, a + " deg saccade: peak velocity", "deg/s",
                             ms[k].peak_velocity_dps, h.peak, h.sd,
                             "human main sequence (infrared VOG; issue #4): 213/352/455 deg/s +- SD at 5/15/30 deg",
                             "one SD of the normative values");
      if (!pv.pass) pv.limitation = true, pv.note = why;
      rows.push_back(pv);
    }
    const double human_duration = 2.2 * h.amplitude + 21;
    ValidationRow du = row("saccade.duration." + a, a + " deg saccade: duration (speed > 20 deg/s)", "ms",
                           ms[k].duration_ms, human_duration, 0.2 * human_duration,
                           "human main sequence: duration ~ 2.2*A + 21 ms", "+-20 %");
    if (!du.pass) du.limitation = true, du.note = why;
    rows.push_back(du);
    rows.push_back(row("saccade.landing." + a, a + " deg saccade: distance from the target where the eye stops", "deg",
                       ms[k].landing_error_deg, 0, 0.5, "issue #4: final position within 0.5 deg of the target",
                       "the pulse is solved per eye (solve_pulse); a failure means it could not be matched"));
    rows.push_back(row("saccade.drift." + a, a + " deg saccade: drift over the 500 ms after it stops", "deg",
                       ms[k].drift_deg, 0, 0.1, "issue #4: no drift beyond 0.1 deg over the following 500 ms",
                       "post-saccadic drift: the pulse-step mismatch left to the plant's slow time constant"));
  }
}

}  // namespace

ValidationRow make_validation_row(std::string id, std::string quantity, std::string unit, double ours,
                                  double reference, double tolerance, std::string source, std::string note) {
  ValidationRow r{std::move(id), std::move(quantity), std::move(unit), ours, reference, tolerance,
                  std::move(source), std::move(note), false};
  r.pass = std::isfinite(ours) && std::abs(ours - reference) <= tolerance;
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

  // Orbital tissue: the seed's claim about the cubic term, and UPAT's unit conversion.
  {
    const double e = 20.0;  // deg
    const double linear = 0.48 * e, cubic = 1.56e-4 * e * e * e;
    rows.push_back(row("tissue.cubic_share_20deg", "cubic share of tissue force at 20 deg (k_p=0.48)", "%",
                       100 * cubic / (linear + cubic), 11.0, 1.0,
                       "OpenEyeSim paper, 'Other components': 'around 11% of total elasticity force'",
                       "holds with Robinson's k_p = 0.48 g/deg; with the model's k_p = 0.32 the share is " +
                           std::to_string(100 * cubic / (0.32 * e + cubic)).substr(0, 4) + "% (docs/validation.md)"));
  }
  {
    const double R = model.right.globe_radius;
    const double deg = 180.0 / units::kPi;
    // Same conversion as the loader, applied to UPAT's inputs (0.33 g/deg, 1.56 g/deg³·1e-4).
    const double k_lin = 0.33 * units::kGramForce * deg * R;
    const double k_cub = 1.56e-4 * units::kGramForce * deg * deg * deg * R;
    rows.push_back(row("tissue.k_linear_upat", "tissue k_linear from 0.33 g/deg", "mN*m/rad", k_lin * 1e3, 2.225,
                       0.001, "UPAT eye model (Filip et al. 2018) ms.tex / Simulation.cpp: 0.002225 N*m/rad",
                       "checks our g/deg -> N*m/rad conversion at R = 12 mm"));
    rows.push_back(row("tissue.k_cubic_upat", "tissue k_cubic from 1.56e-4 g/deg^3", "mN*m/rad^3", k_cub * 1e3,
                       3.45297, 0.0005, "UPAT Simulation.cpp: 34.5297e-4 N*m/rad^3",
                       "checks the cubic conversion including the 1e-4 factor"));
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
  return rows;
}

}  // namespace eyesim
