// The Hess report PDF (reports/src/hess_report.cpp) and the chart reading (clinical/src/
// hess_reading.cpp): the PDF opens with the expected pages, and its text holds the patient's name,
// the reading sentence and the table's numbers; the reading names the paretic muscle and says
// "No significant deviation" for a normal patient.
#include "eyesim/reports/hess_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "eyesim/clinical/hess_reading.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::reports {
namespace {

std::string shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  pclose(p);
  return out;
}

std::string write_temp(const std::string& bytes, const std::string& name) {
  const std::string path = ::testing::TempDir() + name + "_" + std::to_string(getpid()) + ".pdf";
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(HessReading, NamesThePareticMuscle) {
  struct Case {
    const char* id;
    const char* muscle;
  };
  for (const Case& c : {Case{"r-vi-palsy", "right lateral rectus"}, Case{"r-mr-palsy", "right medial rectus"},
                        Case{"r-ino", "right medial rectus"}, Case{"r-duane-i", "right lateral rectus"}}) {
    const auto charts = clinical::compute_hess(clinical::build_patient_eyes(clinical::load_patient(c.id), ""),
                                               clinical::default_hess_targets());
    const clinical::HessReading r = clinical::read_hess(charts);
    EXPECT_TRUE(r.significant) << c.id;
    EXPECT_EQ(r.muscle, c.muscle) << c.id << ": " << r.sentence;
    ASSERT_TRUE(r.paretic.has_value());
    EXPECT_EQ(*r.paretic, Side::Right);
  }
  const auto normal = clinical::compute_hess(clinical::build_patient_eyes(clinical::load_patient("normal"), ""),
                                             clinical::default_hess_targets());
  const clinical::HessReading n = clinical::read_hess(normal);
  EXPECT_FALSE(n.significant);
  EXPECT_EQ(n.sentence.rfind("No significant deviation", 0), 0u);
  // Esotropia for the VI palsy, with the amount in prism dioptres.
  const auto vi = clinical::compute_hess(clinical::build_patient_eyes(clinical::load_patient("r-vi-palsy"), ""),
                                         clinical::default_hess_targets());
  EXPECT_NE(clinical::read_hess(vi).sentence.find("Esotropia 9.1 PD"), std::string::npos);
}

TEST(HessReport, PdfHasPagesNameReadingAndNumbers) {
  ReportOptions o;
  o.date = "2026-12-12";
  o.compare_with = "post-op";
  const clinical::Patient p = clinical::load_patient("r-esotropia-plan");
  const std::string path = write_temp(render_hess_report(p, o), "report");
  const std::string info = shell("pdfinfo " + path);
  EXPECT_NE(info.find("Pages:           3"), std::string::npos) << info;
  EXPECT_NE(info.find("A4"), std::string::npos);
  EXPECT_NE(info.find("Hess-Lancaster report: Right esotropia with a surgical plan"), std::string::npos);
  const std::string text = shell("pdftotext -layout " + path + " -");
  std::remove(path.c_str());
  EXPECT_NE(text.find("Right esotropia with a surgical plan"), std::string::npos);
  EXPECT_NE(text.find("VI nerve palsy, 40 %"), std::string::npos);
  EXPECT_NE(text.find("Comparison: pre-op vs post-op"), std::string::npos);
  EXPECT_NE(text.find("Muscle parameters that differ"), std::string::npos);
  // The reading and the primary-position table entry, as the library computes them.
  const auto charts = clinical::compute_hess(clinical::build_patient_eyes(p, ""), clinical::default_hess_targets());
  const std::string first_words = clinical::read_hess(charts).sentence.substr(0, 30);
  EXPECT_NE(text.find(first_words), std::string::npos) << first_words;
  char hd[32];
  std::snprintf(hd, sizeof hd, "HD %+.1f", units::rad_to_pd(charts[1].points[4].hd));
  EXPECT_NE(text.find(hd), std::string::npos) << hd;
}

TEST(HessReport, LetterPaperAndUnknownScenario) {
  ReportOptions o;
  o.letter = true;
  const std::string path = write_temp(render_hess_report(clinical::load_patient("normal"), o), "letter");
  EXPECT_NE(shell("pdfinfo " + path).find("letter"), std::string::npos);
  EXPECT_NE(shell("pdftotext " + path + " -").find("No significant deviation"), std::string::npos);
  std::remove(path.c_str());
  ReportOptions bad;
  bad.scenario = "fantasy";
  EXPECT_THROW(render_hess_report(clinical::load_patient("normal"), bad), InputError);
}

}  // namespace
}  // namespace eyesim::reports
