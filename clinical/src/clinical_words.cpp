#include "eyesim/clinical/clinical_words.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace eyesim::clinical {
namespace {

std::string pct(double x) { return std::to_string(static_cast<int>(std::lround(100 * x))) + " %"; }
std::string fixed(const char* format, double x) {
  if (std::abs(x) < 0.05) x = 0;  // no "-0.0"
  char b[32];
  std::snprintf(b, sizeof b, format, x);
  return b;
}
std::string mm(double x) { return fixed("%.1f mm", x); }
std::string muscle_words(const std::optional<Muscle>& m) {
  return m ? std::string(muscle_long_name(*m)) + " (" + std::string(muscle_name(*m)) + ")" : "";
}

}  // namespace

std::string describe_disorder(const Disorder& d) {
  switch (d.type) {
    case DisorderType::MusclePalsy: return muscle_words(d.muscle) + " palsy, " + pct(d.severity);
    case DisorderType::NervePalsy: {
      const std::string division = d.division == NerveDivision::Whole
                                       ? ""
                                       : " (" + std::string(division_name(d.division)) + " division)";
      return std::string(nerve_name(d.nerve)) + " nerve palsy" + division + ", " + pct(d.severity);
    }
    case DisorderType::Ino: return "internuclear ophthalmoplegia, " + pct(d.severity);
    case DisorderType::Duane: return "Duane syndrome type " + std::to_string(d.duane_type) + ", " + pct(d.severity);
    case DisorderType::Restriction: return muscle_words(d.muscle) + " restriction (fibrosis), " + pct(d.severity);
    case DisorderType::Brown: return "Brown syndrome, " + pct(d.severity);
    case DisorderType::PulleyDisplacement:
      return muscle_words(d.muscle) + " pulley displaced (" + fixed("%+.1f", d.displacement_mm.x()) + ", " +
             fixed("%+.1f", d.displacement_mm.y()) + ", " + fixed("%+.1f", d.displacement_mm.z()) + ") mm";
  }
  return "";
}

std::string describe_surgery(const Surgery& s) {
  switch (s.type) {
    case SurgeryType::Transposition: {
      std::string p(transposition_name(s.procedure));
      p[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(p[0])));
      return p + " transposition";
    }
    case SurgeryType::TangentialShift: return muscle_words(s.muscle) + " tangential shift " + mm(s.mm);
    case SurgeryType::Faden:
      return muscle_words(s.muscle) + " Faden (posterior fixation) " + mm(s.mm) + " behind the insertion";
    default: return muscle_words(s.muscle) + " " + std::string(surgery_type_name(s.type)) + " " + mm(s.mm);
  }
}

}  // namespace eyesim::clinical
