#pragma once
/// Export of an eyesim model (both eyes, each its own EyeModel) as an OpenSim 4 model (.osim XML;
/// docs/interop.md §Export). The document is the format OpenSim 4.0 ran UPAT v4 in
/// (`Version="30516"`, socket `_connectee_name` properties), which OpenSim 4.x loads and
/// parse_osim_model() reads back: export → import gives the same statics and dynamics.
///
/// Frames: the ground origin is the head frame H's origin; its axes are OpenSim's (X anterior,
/// Y superior, Z to the right), eyesim_to_osim_axes() (osim_import.hpp) maps every point. Each eye
/// is a body on a CustomJoint in Fick order with UPAT's coordinate names and axes.
#include <string>
#include <vector>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// The document and what in it is not exactly the eyesim model.
struct OsimExport {
  std::string xml;
  /// One line each; empty when the file is exact. E.g. the RotationAxis tissue law written as its
  /// per-coordinate counterpart (the same text is an XML comment in the file).
  std::vector<std::string> warnings;
};

/// Writes `model` as .osim XML. Per eye: a body (globe mass, inertia 2/5·m·R²) with a WrapSphere of
/// the globe radius, a Fick-ordered CustomJoint to ground, six Millard2012EquilibriumMuscles
/// (rigid tendon; origin and pulley on ground, insertion on the eye) and three
/// ExpressionBasedCoordinateForces for the orbital tissue. Exact mappings (docs/interop.md):
/// curve_length_offset δ → tendon slack l_ts + δ·l_opt; activation_cap → max_control;
/// active/passive force scales k_a = k_p → F_max·k; k_a < k_p → a second, passive muscle
/// "<name>_passive" on the same path with F_max·(k_p − k_a) and max_control 0.
/// Throws InputError naming the eye and muscle ("right/LR/passive_force_scale") for what OpenSim
/// cannot represent: an elastic tendon, k_a > k_p, k_a = 0. TissueLaw::RotationAxis is written as
/// its per-coordinate counterpart (same coefficients) with a warning. Pure; thread-safe.
OsimExport export_osim_model(const OculomotorModel& model);

/// export_osim_model(model) written atomically to `path` (atomic_file.hpp); returns the warnings.
/// Throws InputError as above (nothing written) and WriteError when `path` cannot be written.
std::vector<std::string> write_osim_file(const OculomotorModel& model, const std::string& path);

}  // namespace eyesim
