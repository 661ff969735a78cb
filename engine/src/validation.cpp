#include "eyesim/engine/validation.hpp"

#include <cmath>
#include <cstdio>

#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/orbital_tissue.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {
namespace {

ValidationRow row(std::string id, std::string quantity, std::string unit, double ours, double reference,
                  double tolerance, std::string source, std::string note) {
  ValidationRow r{std::move(id), std::move(quantity), std::move(unit), ours, reference, tolerance,
                  std::move(source), std::move(note), false};
  r.pass = std::isfinite(ours) && std::abs(ours - reference) <= tolerance;
  return r;
}

std::string JsonFmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

}  // namespace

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
      r.note = "the published length is " + JsonFmt(units::m_to_mm(straight - published)) +
               " mm below the straight-line lower bound " + JsonFmt(units::m_to_mm(straight)) +
               " mm through the published origin, pulley and insertion: no path through those points "
               "has it (docs/validation.md)";
    } else if (m == Muscle::IO) {
      // Investigated in docs/validation.md: 34.03 mm lies between the straight origin-insertion
      // line and the full geodesic, so it fits only a partial wrap, which the paper's (unpublished)
      // OpenSim wrap object must have produced. Reported, not checked; nothing is tuned to it.
      r.informational = true;
      r.note = "the published length lies between the straight line (" + JsonFmt(units::m_to_mm(straight)) +
               " mm) and the full geodesic over the globe: the paper's OpenSim wrap object (not "
               "published) wrapped the IO less; docs/validation.md";
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace eyesim
