#pragma once
/// The clinical rows of `eyesim validate` (docs/validation.md): Hess patterns and surgical
/// dose–response against published clinical and model figures.
#include <vector>

#include "eyesim/engine/validation.hpp"

namespace eyesim::clinical {

/// Runs the clinical checks on the example patients with the built-in model.
std::vector<ValidationRow> run_clinical_validation();

}  // namespace eyesim::clinical
