#pragma once
// The Hess procedure's inner steps (private to clinical/): the drive of one eye for an intended
// gaze c (steps (B), (E)–(F): the reference command for c, routed through the eye's innervation
// map, and where the eye settles), and step (A), the search for the c that brings the fixing eye
// onto its target. compute_hess_point (hess.cpp) and prepare_model (prepared_model.cpp) call the
// same code, so that a prepared drive is bit for bit the one it replaces.
#include <Eigen/Core>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/prepared_model.hpp"

namespace eyesim::clinical::detail {

/// Where a drive's equilibrium solve starts when it is not warm-started.
enum class ColdStart {
  CommandPose,  ///< the pose the command holds the healthy reference eye at (where a healthy eye settles)
  Primary,      ///< primary position (the original search, kept for the points it decides)
};

/// One drive: the activations the eye received and where it settled (gaze in the head frame [rad]).
/// When `has_statics`, also the statics step (A)'s sensitivity needs at the settled pose, as the
/// equilibrium solve last evaluated them (bit for bit evaluate_statics(eye.model, activations,
/// pose, true)): the Hessian H = ∂²V/∂q² and ∂G/∂a, column m = (∂T_m/∂a_m)·∂L_m/∂q.
struct Settled {
  bool converged = false;
  FickAngles pose;
  GazeDirection gaze;
  MuscleActivations activations{};
  bool has_statics = false;
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, kNumMuscles> dG_da = Eigen::Matrix<double, 3, kNumMuscles>::Zero();
};

/// The reference command for gaze c [rad, head frame] on `eye`'s healthy reference (Listing torsion
/// plus the options' counter-roll), sent through the eye's innervation map, and the pose the eye
/// settles at under it, solved from `warm` or, when null, from `cold`. `prepared`: the eye's
/// PreparedEye when the options are the prepared law (prepared_model.hpp), else null; a prepared
/// target then gives the command and, for a healthy eye started from ColdStart::CommandPose, the
/// whole answer. Not converged (never a throw) if the command's solver or the equilibrium fails.
Settled drive(const PatientEye& eye, const GazeDirection& c, const HessOptions& o, const FickAngles* warm,
              const PreparedEye* prepared, ColdStart cold);

/// The reference command for gaze c [rad, head frame] on `eye`'s healthy reference: Listing torsion
/// plus the options' counter-roll, the options' law without the metabolic rate. Never prepared
/// (what a prepared command is computed with).
InnervationResult reference_command(const PatientEye& eye, const GazeDirection& c, const HessOptions& o);

/// c moved by the forward-difference step of step (A)'s Jacobians (1e-4 rad) in az (k = 0) or el
/// (k = 1): the gaze whose command both searches difference against c's.
GazeDirection fd_probe_gaze(const GazeDirection& c, int k);

/// Step (A): the intended gaze c that brings eye F onto target T (gaze_F(c) = T), or as close as the
/// search got. `err` = |gaze_F − T| [rad]; `from_primary`: the drives the answer came from started
/// from ColdStart::Primary (the following eye's drive is then started the same way).
struct IntendedGaze {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Settled fixing;
  double err = 1e9;
  bool from_primary = false;
};

/// Newton on c from c = T, each step's Jacobian ∂gaze/∂c from the equilibrium's implicit-function
/// derivative and forward differences of the command alone (hess_drive.cpp); where that search does
/// not reach T to options.tolerance within 12 iterations and 20 backtracking halvings (an
/// unreachable target, an eye with coordinated pulleys), the original search (a finite-difference
/// Jacobian of whole drives, ColdStart::Primary, from c = T) decides.
IntendedGaze find_intended_gaze(const PatientEye& fixing, const Eigen::Vector2d& T, const HessOptions& o,
                                const PreparedEye* prepared);

/// The innervation options of the Hess procedure's commands: options.innervation without the
/// metabolic rate, which Hess never reads (InnervationOptions::compute_metabolic_rate); every
/// activation is bit for bit the same.
InnervationOptions hess_command_options(const HessOptions& options);

/// The reference command for gaze c [rad, H] on `eye`'s reference (Listing torsion, the clinic's
/// law, no head tilt) and where `eye` settles under it solved from ColdStart::CommandPose: Hess
/// steps (B) and (E)–(F) with HessOptions{}. `eye` must not itself be prepared (its `prepared` null).
PreparedDrive compute_prepared_drive(const PatientEye& eye, const GazeDirection& c);

}  // namespace eyesim::clinical::detail
