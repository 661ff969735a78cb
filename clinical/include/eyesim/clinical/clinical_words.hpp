#pragma once
/// Disorders and surgical steps in a clinician's words, for reports and the UI:
/// "lateral rectus (LR) palsy, 50 %", "medial rectus (MR) recession 5.0 mm",
/// "Hummelsheim transposition". Amounts as given in the patient file (mm, severity in %).
#include <string>

#include "eyesim/clinical/patient.hpp"

namespace eyesim::clinical {

/// e.g. "VI nerve palsy, 50 %", "III nerve palsy (inferior division), 100 %",
/// "superior rectus (SR) pulley displaced (+0.0, +0.0, +2.0) mm".
std::string describe_disorder(const Disorder& d);
/// e.g. "medial rectus (MR) recession 5.0 mm", "medial rectus (MR) Faden (posterior fixation)
/// 12.0 mm behind the insertion", "Knapp transposition".
std::string describe_surgery(const Surgery& s);

}  // namespace eyesim::clinical
