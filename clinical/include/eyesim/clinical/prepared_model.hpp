#pragma once
/// What every request on one base model shares and no patient changes (docs/benchmarks.md
/// §Request breakdown): the model as loaded, each eye's healthy reference (finalized, with its
/// primary-position command u0) and, at every default Hess target, the reference eye's command for
/// that gaze and where a healthy eye settles under it. Built once (prepare_builtin_models: the
/// server at start-up, `eyesim batch` per run), then immutable: many threads read one PreparedModels
/// by const& and share nothing else. A request through a prepared model gives bit-for-bit the
/// result of the same request without it (tests/unit/clinical/prepared_model_test.cpp); it skips
/// parsing the model and repeating solves whose inputs are the same for every patient.
///
/// Which solves are shared: Hess step (A) starts at c = T and step (E) sends the other eye the
/// reference command for c, so for the default targets the reference command at c = T is the same
/// for every patient whose eye keeps the model's globe radius; and a healthy eye (no edit, disorder
/// or surgery) settles under it where every healthy eye does. Only the clinic's innervation law
/// (clinic_innervation_law) at zero head tilt is prepared; any other law or tilt, any other target,
/// any warm-started solve is computed as before.
#include <memory>
#include <string>
#include <vector>

#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/innervation.hpp"

namespace eyesim::clinical {

struct HessOptions;

/// One healthy reference evaluation of Hess steps (B) and (E)–(F) for one target gaze: the
/// command innervate_gaze gives the reference eye (Listing torsion, the clinic's law), and the
/// pose a healthy eye of the model settles at under it, solved from primary position.
struct PreparedDrive {
  GazeDirection gaze;          ///< the target [rad, head frame], bit for bit one of default_hess_targets()
  InnervationResult command;   ///< innervate_gaze(reference, gaze, TorsionRule::Listing, clinic law); metabolic_rate 0 (not computed: Hess never reads it)
  bool settled = false;        ///< the healthy eye's equilibrium converged (false also if the command failed)
  FickAngles pose;             ///< the healthy eye's equilibrium [rad]
  GazeDirection settled_gaze;  ///< its line of sight [rad, head frame]
  MuscleActivations activations{};  ///< what its muscles received (route_innervation of `command`)
};

/// The reference command at a gaze Hess step (A) asks for on every patient besides the targets:
/// a default target moved by the search's forward-difference step in az or in el (the first
/// Jacobian of both searches starts at c = T, hess_drive.hpp fd_probe_gaze). Only the command: a
/// probe's equilibrium starts from the patient's own pose.
struct PreparedCommand {
  GazeDirection gaze;         ///< fd_probe_gaze(target, k), bit for bit [rad, head frame]
  InnervationResult command;  ///< as PreparedDrive::command, at `gaze`
};

/// One eye of a prepared model.
struct PreparedEye {
  EyeModel reference;                  ///< the model's eye, finalized: the healthy reference
  MuscleActivations primary_command{};  ///< u0: the reference's primary-position command, clinic's law
  std::vector<PreparedDrive> drives;    ///< one per default Hess target, in default_hess_targets() order
  std::vector<PreparedCommand> probes;  ///< two per default Hess target (k = 0 az, 1 el), in the same order
  /// The drive of `gaze` if it is bit for bit a prepared target (same az, el and signs), else null.
  const PreparedDrive* find(const GazeDirection& gaze) const;
  /// The reference command at `gaze` if it is bit for bit a target's or a probe's, else null.
  const InnervationResult* find_command(const GazeDirection& gaze) const;
};

/// One base model, prepared.
struct PreparedModel {
  std::string name;         ///< the name patients give it in "model" (a built-in model name)
  OculomotorModel base;     ///< load_model(name)
  PreparedEye right, left;
  const PreparedEye& eye(Side s) const { return s == Side::Right ? right : left; }
};

/// Whether `options` are the ones a PreparedModel's drives were computed with: the clinic's
/// innervation law (every field of clinic_innervation_law(), no warm start) and no head tilt.
bool uses_prepared_law(const HessOptions& options);

/// The prepared models of a server or a batch run. Read-only after construction; thread-safe.
class PreparedModels {
 public:
  PreparedModels() = default;  ///< none: every request takes the unprepared path
  explicit PreparedModels(std::vector<std::shared_ptr<const PreparedModel>> models);
  /// The prepared model a patient's "model" names ("" = the default model), or null (a model file
  /// path, or a model not prepared): the caller then builds without it.
  const PreparedModel* find(const std::string& model_name) const;

 private:
  std::vector<std::shared_ptr<const PreparedModel>> models_;
};

/// Loads the built-in model `name` (load_model) and prepares it: both healthy eyes built as
/// build_patient_eyes builds an eye without edits, u0, and the drives of the default Hess targets.
/// Throws InputError("/model", ...) for an unknown name. Cost: one model load and 2 × 17 reference
/// innervations and equilibria and 2 × 34 probe commands (a few ms).
std::shared_ptr<const PreparedModel> prepare_model(const std::string& name);
/// Every built-in model (builtin_model_names()), prepared.
PreparedModels prepare_builtin_models();

/// build_patient_eyes through `models`: when they hold the patient's model, its base model is
/// copied instead of loaded, an eye that keeps the model's globe radius takes the prepared
/// reference and u0 (and points to the PreparedEye, which compute_hess then reads), and each
/// eye's `healthy` flag is set. Same result, same errors as build_patient_eyes(patient, scenario);
/// the PatientEyes must not outlive `models`.
PatientEyes build_patient_eyes(const PreparedModels& models, const Patient& patient, const std::string& scenario);

}  // namespace eyesim::clinical
