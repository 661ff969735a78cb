// The one reviewed table of known limitations (validation.hpp; docs/validation.md §Known
// limitations lists the same entries, and tests/validation checks that both agree and that the
// built-in model's LIMIT rows are exactly these). A row may be LIMIT only if it is here and misses
// in the stated direction; the note beside it is computed from the result (describe_miss).
#include <array>
#include <cmath>
#include <cstdio>

#include "eyesim/engine/validation.hpp"

namespace eyesim {
namespace {

constexpr std::array<KnownLimitation, 22> kKnownLimitations{{
    {"listing.free_torsion_worst", Miss::Above,
     "fixed (passive) pulleys do not produce Listing's law: with torsion free, the effort-optimal torsion follows "
     "the muscles' torque directions (intorsion in straight upgaze, extorsion in downgaze); Listing's law is "
     "imposed as the default torsion rule"},
    {"tension.out15.MR.tonic", Miss::Above,
     "almost all of it is passive: the stretched MR's passive force-length curve (UPAT's, placed at the optimum) "
     "rises faster than Collins' muscles"},
    {"tension.primary.LR.effort", Miss::Below,
     "pure sum a^2 innervates almost nothing at primary because the passive forces balance there: why the clinic "
     "uses the tonic law (DESIGN.md, docs/model.md)"},
    {"saccade.peak_velocity.5", Miss::Above,
     "the rectangular pulse at the initial motor error overstates the burst of small saccades most (docs/model.md "
     "§Saccades); VOG peak velocities are a lower bound; Broomhead et al.'s saturation constant is kept"},
    {"dose.lr_resection", Miss::Above,
     "the SEE++ surgical loss (+2 mm per resection) plus a passive force that stiffens quickly past the optimum make "
     "each mm of resection pull more than in patients"},
    {"hess.complete_vi_palsy", Miss::Below,
     "under the tonic law the LR carries little tension at primary, so losing it turns the eye less than in "
     "patients; large clinical palsy angles also involve MR contracture, which the bare palsy does not model"},
    {"surgery.hummelsheim_fraction", Miss::Above,
     "the transposition moves the whole SR and IR insertions half-way to the LR (one muscle stands for the "
     "transposed half of each), which overstates a half-tendon transposition (docs/clinical.md)"},
    // Issue 15 (clinical fidelity): rows the model does not meet; causes in docs/validation.md
    // §Clinical fidelity.
    {"hess.half_vi.vertical_incomitance", Miss::Above,
     "measured (docs/validation.md, Causes a): with fixed pulleys the horizontal recti gain vertical moment arms "
     "in vertical gaze (LR +2.2, MR +1.7 mm at 30 deg up) and the effort optimum recruits them (LR 0.10 -> 0.22, "
     "MR 0.10 -> 0.28), so a weakened LR loses more force there (7.6 g against 3.4 g at primary) on a horizontal "
     "stiffness with no active part (fibres on the f_L plateau)"},
    {"hess.half_vi.worst_ipsilateral", Miss::Below,
     "measured: the LR's larger command in 30 deg right gaze meets a stiffer eye there (1.36 g/deg, the stretched "
     "MR's passive 16.8 g), while in up/downgaze the co-contracting LR's loss meets 0.8 g/deg"},
    {"hess.complete_vi.vertical_incomitance", Miss::Above,
     "as for the partial palsy: fixed-pulley vertical moment arms of the horizontal recti recruit them in vertical"
     " gaze"},
    {"hess.chronic_vi.primary_et", Miss::Below,
     "measured: the acute palsy removes only the LR's active 6.85 g (a0 F_max) on 0.70 g/deg of horizontal "
     "stiffness, 0.62 of it the recti's passive curves; the MR's adaptation to its fixed point adds 4.1 deg"},
    {"hess.chronic_iii.primary_xt", Miss::Below,
     "measured: the palsied MR loses its active 7.7 g at primary and the stretched MR's passive force (4.0 -> 9.0 "
     "g) with the LR's kept 6.85 g balances it"},
    {"hess.chronic_iii.hypotropia", Miss::Below,
     "measured: SR and IO lose only 6.1 and 2.9 g of active force at primary"},
    {"hess.so.v_pattern", Miss::Above,
     "measured: the SO's command is 0.69 at 30 deg down and 0 (lower bound) up; in downgaze the paretic eye "
     "extorts 10 deg, which with fixed pulleys turns the IR (22.7 g) into an adductor"},
    {"hess.so_chronic.ht_contralateral_up", Miss::Below,
     "measured: the SO's reference command is 0 (lower bound) in upgaze, so the palsy changes nothing there, and "
     "the IO adapted to a habitual position 2.3 deg up gains only 0.14 g of passive force at (15, 15)"},
    {"dose.comitant.mr_recession", Miss::Below,
     "measured: a 6 mm recession removes the MR's passive force (3.9 -> 0.4 g) but keeps 92 % of its active force "
     "(OpenSim's broad f_L) and its wrapped lever arm"},
    {"dose.comitant.lr_resection", Miss::Above,
     "measured: the correction is passive (the LR's passive force 7.6 -> 21.2 g, its active force falls); the "
     "SEE++ surgical loss is a quarter of it"},
    {"surgery.chronic_vi.hummelsheim.post_op", Miss::Below,
     "the chronic ET is too small (hess.chronic_vi.primary_et) while the correction is of clinical size: the "
     "result overcorrects into exotropia"},
    {"surgery.chronic_vi.jensen.post_op", Miss::Below,
     "as for Hummelsheim: a clinical-size correction of a too-small chronic ET overcorrects"},
    {"surgery.chronic_vi.augmented-vrt.change", Miss::Above,
     "two whole tendons with Foster's suture acting from 16 mm behind the limbus with the pulleys turned to it: "
     "the stretched vertical recti's passive force is strong past the optimum"},
    {"surgery.chronic_vi.augmented-srt.post_op", Miss::Below,
     "a clinical-size correction of a too-small chronic ET overcorrects into exotropia"},
    {"surgery.chronic_vi.augmented-vrt.post_op", Miss::Below,
     "a too-strong correction of a too-small chronic ET overcorrects into exotropia"},
}};

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

}  // namespace

std::span<const KnownLimitation> known_limitations() { return kKnownLimitations; }

Miss miss_direction(const ValidationRow& row) {
  if (row.lower_bound) return Miss::Below;
  return row.ours > row.reference ? Miss::Above : Miss::Below;
}

std::string describe_miss(const ValidationRow& row) {
  if (row.pass) return "";
  if (!std::isfinite(row.ours)) return "not computed (not a finite number)";
  const std::string unit = row.unit == "1" ? "" : " " + row.unit;
  if (row.lower_bound)
    return "not above " + fmt(row.reference) + unit + " (ours " + fmt(row.ours) + unit + ", short by " +
           fmt(row.reference - row.ours) + unit + ")";
  const double lo = row.reference - row.tolerance, hi = row.reference + row.tolerance;
  const bool above = miss_direction(row) == Miss::Above;
  return (above ? row.above_word : row.below_word) + " by " + fmt(above ? row.ours - hi : lo - row.ours) + unit +
         " (ours " + fmt(row.ours) + ", band " + fmt(lo) + " to " + fmt(hi) + unit + ")";
}

void apply_known_limitations(std::vector<ValidationRow>& rows) {
  for (ValidationRow& r : rows) {
    r.limitation = false;
    r.limitation_reason.clear();
    r.miss = describe_miss(r);
    if (r.pass || r.informational || !std::isfinite(r.ours)) continue;
    for (const KnownLimitation& k : kKnownLimitations)
      if (k.id == r.id && k.direction == miss_direction(r)) {
        r.limitation = true;
        r.limitation_reason = std::string(k.reason);
      }
  }
}

const char* row_kind_name(RowKind kind) { return kind == RowKind::Calibration ? "calibration" : "validation"; }

const char* row_status(const ValidationRow& row) {
  if (row.informational) return "info";
  if (row.pass) return "pass";
  return row.limitation ? "LIMIT" : "FAIL";
}

}  // namespace eyesim
