// eyesim export osim: a model, or a patient's edited eyes, as an OpenSim 4 model file.
#include <cstdio>

#include "commands.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/osim_export.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim export osim [--model NAME|FILE | --patient P [--scenario S]] -o FILE.osim

Writes the plant as an OpenSim 4 model that OpenSim loads and `--model FILE.osim` reads back:
per eye a globe body (mass, inertia 2/5 m r^2) with a wrap sphere of the globe radius, a
Fick-ordered CustomJoint (UPAT's coordinate names and axes), six Millard2012EquilibriumMuscles
(rigid tendon; origin and pulley on ground, insertion on the eye) and the orbital tissue as
ExpressionBasedCoordinateForces. Each eye is written with its own parameters.

  --model M        a built-in model name or a model file (.json or .osim; default openeyesim-2016)
  --patient P      a patient's eyes instead (file or example id): their disorders, surgeries and
                   edits; the healthy reference and the innervation map (palsy gains, Duane routing,
                   INO) are not part of the plant and are not written
  --scenario S     with --patient: add the surgeries of plan S (default pre-op)
  -o FILE.osim     the file (written atomically; nothing is left behind on failure)

Exact except the tissue law: eyesim's own rotation-axis tissue law has no stock OpenSim force and
is written as its per-coordinate counterpart, with a warning on stderr and a comment in the file
(docs/interop.md, Export). Refused (exit 2, naming eye/muscle/field): an elastic tendon, a muscle
with no active force, or a passive force scaled below the active one.
)";

}  // namespace

int run_export(const Argv& argv) {
  const Args args(argv, {"--model", "--patient", "--scenario", "-o"}, {});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (args.positionals().empty()) throw InputError("FORMAT", "give the format to write: eyesim export osim ...");
  if (args.positionals()[0] != "osim")
    throw InputError("FORMAT", "unknown format \"" + args.positionals()[0] + "\" (supported: osim)");
  if (args.positionals().size() > 1) throw InputError(args.positionals()[1], "unexpected argument");
  const auto out = args.value("-o");
  if (!out) throw InputError("-o", "is required (the .osim file to write)");
  if (out->size() < 6 || out->compare(out->size() - 5, 5, ".osim") != 0)
    throw InputError("-o", "must name a .osim file, got \"" + *out + "\"");
  if (args.value("--patient") && args.value("--model")) throw InputError("--patient", "cannot be combined with --model");
  if (args.value("--scenario") && !args.value("--patient")) throw InputError("--scenario", "needs --patient");

  OculomotorModel model;
  std::string option = "--model";
  std::vector<std::string> notes;
  if (const auto p = args.value("--patient")) {
    option = "--patient";
    clinical::Patient patient;
    try {
      patient = clinical::load_patient(*p);
    } catch (const InputError& e) {
      throw InputError("--patient", e.what());
    }
    const std::string scenario = args.value_or("--scenario", "pre-op");
    const clinical::PatientEyes eyes = clinical::build_patient_eyes(patient, scenario);
    model = eyes.base;
    model.right = eyes.right.model;
    model.left = eyes.left.model;
    model.name = "eyesim-patient-" + patient.id + (scenario == "pre-op" ? "" : "-" + scenario);
    for (Side s : {Side::Right, Side::Left}) {
      const clinical::InnervationMap& map = eyes.eye(s).innervation;
      bool plain = map.routing.isIdentity();
      for (Muscle mu : kAllMuscles) plain = plain && map.gain[mu] == 1 && map.phasic_gain[mu] == 1;
      if (!plain)
        notes.push_back(std::string(side_name(s)) +
                        " eye: its innervation map (palsy gains, Duane routing or INO) acts on the commands, not on "
                        "the plant, and is not in the file; an OpenSim controller must apply it (activation caps are "
                        "written as max_control)");
    }
  } else {
    model = load_model_option(args);
  }
  std::vector<std::string> warnings;
  try {
    warnings = write_osim_file(model, *out);
  } catch (const InputError& e) {
    throw InputError(option, std::string("cannot be exported exactly: ") + e.what());
  }
  for (const auto& w : warnings) std::fprintf(stderr, "eyesim export: warning: %s\n", w.c_str());
  for (const auto& n : notes) std::fprintf(stderr, "eyesim export: note: %s\n", n.c_str());
  return 0;
}

}  // namespace eyesim::cli
