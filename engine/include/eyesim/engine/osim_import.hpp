#pragma once
/// Import of OpenSim eye models (.osim, OpenSim 3.3 and 4.x XML; docs/interop.md). The file is the
/// source of the parameters: nothing is typed by hand. What is read, what each element becomes,
/// the defaults applied to empty properties and what is refused are listed in docs/interop.md.
///
/// Frames: OpenSim's ground frame G (for musculoskeletal models, and UPAT: X anterior, Y superior,
/// Z to the subject's right; metres, radians) is turned into eyesim's head/orbit axes by
/// osim_to_eyesim_axes() — the one place where that mapping lives. Points of the eye carrying the
/// muscles are expressed relative to its joint centre; a left eye's are mirrored into the
/// canonical right-eye frame (frames.hpp), so the model's right eye is always the canonical one.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// OpenSim ground axes -> eyesim head axes (H, and every eye's O): x = subject's right = G's Z,
/// y = anterior = G's X, z = superior = G's Y. A proper rotation (a cyclic permutation,
/// det = +1), applied to points, free vectors and rotation axes alike; lengths are unchanged.
Vec3 osim_to_eyesim_axes(const Vec3& v_G);
/// The inverse of osim_to_eyesim_axes().
Vec3 eyesim_to_osim_axes(const Vec3& v_H);

/// How one eye's three OpenSim coordinates give its anatomical Fick angles (frames.hpp):
/// fick[k] = scale[k] · value of coordinate names[k], k = 0 h (+adduction), 1 v (+elevation),
/// 2 t (+intorsion). UPAT right eye: h = r_eye_add_abd, v = r_eye_sup_inf, t = −r_eye_inc_exc
/// (its +inc_exc is excyclotorsion).
struct OsimCoordinateMap {
  Side side = Side::Right;
  std::string joint;                   ///< the CustomJoint's name
  std::array<std::string, 3> names;    ///< OpenSim coordinate names for h, v, t
  std::array<double, 3> scale{1, 1, 1};  ///< ±1 (times a LinearFunction slope)
};

/// A linear CoordinateCouplerConstraint in anatomical terms:
/// Fick component `dependent` of eye `dependent_side` = ratio · component `independent` of
/// eye `independent_side` (components 0 h, 1 v, 2 t). eyesim has no inter-eye constraints; see
/// OsimImport::couplings for what the model does instead.
struct OsimCoupling {
  std::string element;  ///< XML path of the constraint
  Side dependent_side = Side::Left;
  int dependent = 0;
  Side independent_side = Side::Right;
  int independent = 0;
  double ratio = 1;
};

/// Everything the import learned. `model` is ready for the solvers; the rest says where its
/// numbers came from and what in the file has no counterpart in it.
struct OsimImport {
  OculomotorModel model;
  /// The eye whose muscles the file defines. The other eye is the mirror image of it (the
  /// canonical eyesim model, mirror_eye_model), with its own mass from the file — unless
  /// `both_muscled`: then each eye has its own muscles in the file (eyesim's export) and is imported
  /// with its own parameters; muscled_side is then the eye of the first muscle in the ForceSet.
  Side muscled_side = Side::Right;
  bool both_muscled = false;
  PerMuscle<std::string> muscle_names;     ///< OpenSim force names, e.g. "r_Lateral_Rectus"
  PerMuscle<std::string> other_muscle_names;  ///< the other eye's, when both_muscled (else empty)
  std::vector<OsimCoordinateMap> coordinates;  ///< one per eye joint in the file
  /// Linear couplings of the file (UPAT v4: h_L = −h_R, v_L = v_R, t_L = −t_R, i.e. conjugate
  /// version). Not enforced: each eyesim eye is driven by its own innervation; a mirror-image eye
  /// given the mirrored commands makes exactly this conjugate movement.
  std::vector<OsimCoupling> couplings;
  /// Elements that were skipped and are not part of the model's physics (ControllerSet, probes,
  /// the non-muscled eye's locked coordinates, ...), one line each, naming the XML element.
  std::vector<std::string> warnings;
};

/// Parses .osim XML text. `source` names it in messages and becomes model.source.
/// Throws InputError whose where() is the XML path of the offending element, e.g.
/// "OpenSimDocument/Model/ForceSet/objects/Thelen2003Muscle[name=r_LR]" with reason
/// "unsupported force type", for anything physical eyesim cannot represent, and for XML errors
/// (where() = "<source>:<line>"). Visual-only elements are ignored without a word.
OsimImport parse_osim_model(std::string_view xml, const std::string& source);

/// Reads a .osim file; InputError(path, "cannot open .osim file") if unreadable.
OsimImport import_osim_file(const std::string& path);

/// The model alone: import_osim_file(path).model (its notes carry the warnings, prefixed "osim:").
OculomotorModel load_osim_model(const std::string& path);

}  // namespace eyesim
