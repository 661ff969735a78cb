// libFuzzer target for the patient pipeline: the loader and validator (clinical/src/patient.cpp),
// then the edits that turn a patient into eyes (build_patient_eyes: muscle edits, disorders,
// surgeries, scenarios) and a nine-point Hess chart of both fixing eyes (compute_hess), so that
// the whole edit pipeline is fuzzed, not only the parser.
//
// Any bytes must either parse or throw InputError; whatever parses must round-trip exactly through
// patient_to_json; building its eyes may refuse an edit with InputError (a clear error at the
// patient file's JSON path), nothing else; and every chart point flagged as converged must be
// finite. A crash, a sanitizer report, another exception or a NaN in a converged point aborts:
// that is a finding (libFuzzer writes the input as an artifact).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "patient_fuzz finding: %s\n", what.c_str());
  std::abort();
}

bool finite_point(const eyesim::clinical::HessPoint& p) {
  for (double x : {p.hd, p.vd, p.torsion, p.intended.az, p.intended.el, p.fixing_eye.gaze.az, p.fixing_eye.gaze.el,
                   p.fixing_eye.torsion, p.following_eye.gaze.az, p.following_eye.gaze.el, p.following_eye.torsion,
                   p.fixation_error})
    if (!std::isfinite(x)) return false;
  return true;
}

// Builds the eyes of `scenario` and charts the nine diagnostic positions with both eyes fixing.
void chart(const eyesim::clinical::Patient& p, const std::string& scenario) {
  using namespace eyesim::clinical;
  PatientEyes eyes;
  try {
    eyes = build_patient_eyes(p, scenario);
  } catch (const eyesim::InputError&) {
    return;  // the edit was refused with its JSON path: the documented answer to a bad edit
  }
  for (const HessChart& c : compute_hess(eyes, nine_position_targets()))
    for (const HessPoint& pt : c.points) {
      if (pt.converged && !finite_point(pt))
        finding("a converged Hess point is not finite (patient " + p.id + ", scenario '" + scenario + "')");
      if (!pt.converged && pt.message.empty()) finding("a non-converged Hess point does not say why");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace eyesim::clinical;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Patient p;
  try {
    p = parse_patient_json(text);
  } catch (const eyesim::InputError&) {
    return 0;
  }
  const std::string canonical = patient_to_json(p);
  const Patient q = parse_patient_json(canonical);  // must not throw: the canonical form is valid
  if (!(p == q) || patient_to_json(q) != canonical) finding("the canonical form does not round-trip");
  try {
    chart(p, "");
    // The first scenario too (its surgeries are added to the patient's own): bounded work per input.
    if (!p.scenarios.empty()) chart(p, p.scenarios.begin()->first);
  } catch (const std::exception& e) {
    finding(std::string("an exception other than InputError escaped: ") + e.what());
  }
  return 0;
}
