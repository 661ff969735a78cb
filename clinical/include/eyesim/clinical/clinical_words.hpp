#pragma once
/// Disorders and surgical steps in a clinician's words, for reports and the UI:
/// "lateral rectus (LR) palsy, 50 %", "medial rectus (MR) recession 5.0 mm",
/// "Hummelsheim transposition". Amounts as given in the patient file (mm, severity in %).
#include <string>
#include <vector>

#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"

namespace eyesim::clinical {

/// e.g. "VI nerve palsy, 50 %", "III nerve palsy (inferior division), 100 %",
/// "superior rectus (SR) pulley displaced (+0.0, +0.0, +2.0) mm".
std::string describe_disorder(const Disorder& d);
/// e.g. "medial rectus (MR) recession 5.0 mm", "medial rectus (MR) Faden (posterior fixation)
/// 12.0 mm behind the insertion", "Knapp transposition".
std::string describe_surgery(const Surgery& s);
/// The muscle parameters and innervation of `eye` that differ from its healthy reference, one line
/// each: "LR: innervation gain 50 %", "MR: insertion moved 5.0 mm", "LR: co-innervated by the MR
/// command (40 %)". Empty for a healthy eye.
std::vector<std::string> describe_parameter_changes(const PatientEye& eye);

}  // namespace eyesim::clinical
