// eyesim report: the clinical Hess report as a PDF.
#include <cstdio>

#include "commands.hpp"
#include "eyesim/engine/atomic_file.hpp"
#include "eyesim/reports/hess_report.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim report PATIENT [--scenario NAME | --compare PRE,POST] [--units deg|pd]
                     [--paper a4|letter] [--date YYYY-MM-DD] -o FILE.pdf

The clinical Hess-Lancaster report: page 1 with the patient, date, model, disorders and surgeries
in clinical words, a reading derived from the charts, both Hess charts, both squint-angle tables
and an info box; with --compare a page of before/after charts and the change per gaze; a last page
with the muscle parameters that differ from the healthy reference. A4 by default.

  PATIENT          a patient file or an example id (eyesim hess --list)
  --scenario NAME  the plan to report (default pre-op)
  --compare A,B    report A and compare it with B (e.g. pre-op,post-op)
  --units U        pd (default) or deg
  -o FILE          the PDF (written atomically; nothing is left behind on failure)
)";

}  // namespace

int run_report(const Argv& argv) {
  const Args args(argv, {"--scenario", "--compare", "--units", "--paper", "--date", "-o"}, {});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (args.positionals().size() != 1) throw InputError("PATIENT", "give exactly one patient file or example id");
  if (!args.value("-o")) throw InputError("-o", "is required (the PDF to write)");
  reports::ReportOptions o;
  clinical::ReportRequest rq;
  const std::string units = args.value_or("--units", "pd");
  if (units != "pd" && units != "deg") throw InputError("--units", "must be deg or pd");
  rq.pd_units = units == "pd";
  const std::string paper = args.value_or("--paper", "a4");
  if (paper != "a4" && paper != "letter") throw InputError("--paper", "must be a4 or letter");
  o.letter = paper == "letter";
  o.date = args.value_or("--date", "");
  if (!o.date.empty() && (o.date.size() != 10 || o.date[4] != '-' || o.date[7] != '-'))
    throw InputError("--date", "must be YYYY-MM-DD");
  if (args.value("--scenario") && args.value("--compare"))
    throw InputError("--compare", "cannot be combined with --scenario");
  rq.scenario = args.value_or("--scenario", "pre-op");
  if (const auto c = args.value("--compare")) {
    const auto comma = c->find(',');
    if (comma == std::string::npos) throw InputError("--compare", "must be PRE,POST (e.g. pre-op,post-op)");
    rq.scenario = c->substr(0, comma);
    rq.compare_with = c->substr(comma + 1);
  }
  rq.patient = clinical::load_patient_input(args.positionals()[0]);
  const clinical::ReportData data =
      with_option_names({{"compare_with", "--compare"}}, [&] { return clinical::run_report_request(rq); });
  write_file_atomically(*args.value("-o"), reports::render_hess_report(data, o));
  return 0;
}

}  // namespace eyesim::cli
