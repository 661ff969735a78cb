// The Hess report PDF (reports/src/hess_report.cpp) and the chart reading (clinical/src/
// hess_reading.cpp): the PDF opens with the expected pages, and its text holds the patient's name,
// the reading sentence and the table's numbers; the reading names the paretic muscle and says
// "No significant deviation" for a normal patient.
#include "eyesim/reports/hess_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "eyesim/clinical/hess_reading.hpp"
#include "eyesim/engine/units.hpp"
#include "png_pixels.hpp"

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

// Page 1 rasterised by poppler (not our own PNG path): the red point of two known targets is where
// the chart's numbers put it.
TEST(HessReport, RasterisedPageShowsRedPointsWhereTheNumbersSay) {
  ReportOptions o;
  o.date = "2026-12-12";
  const clinical::Patient p = clinical::load_patient("r-vi-palsy");
  ReportChartPlacement at;
  const std::string pdf = write_temp(render_hess_report(p, o, &at), "raster");
  const std::string png_base = pdf + "_page";
  const double dpi = 144, px_per_pt = dpi / 72;
  ASSERT_EQ(std::system(("pdftoppm -f 1 -l 1 -singlefile -r 144 -png " + pdf + " " + png_base).c_str()), 0);
  std::ifstream in(png_base + ".png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(pdf.c_str());
  std::remove((png_base + ".png").c_str());
  const testing::PngImage img(png);
  ASSERT_EQ(img.status(), CAIRO_STATUS_SUCCESS);
  const auto charts = clinical::compute_hess(clinical::build_patient_eyes(p, ""), clinical::default_hess_targets());
  for (const auto& chart : charts) {
    const int panel = chart.plotted == Side::Left ? 0 : 1;
    for (size_t i : {size_t{4}, size_t{5}}) {  // primary position and 15° right gaze
      const auto& g = chart.points[i].following_eye.gaze;
      const Point2 q = hess_chart_position(charts, at.chart_style, panel, units::rad_to_deg(g.az), units::rad_to_deg(g.el));
      const testing::Rgb c = img.at((at.x_pt + at.scale * q.x) * px_per_pt, (at.y_pt + at.scale * q.y) * px_per_pt);
      EXPECT_GT(c.r, 170) << "panel " << panel << " point " << i;
      EXPECT_LT(c.g, 100);
      EXPECT_LT(c.b, 100);
    }
  }
}

// The SVG chart parses as XML and has one red marker per plotted point and one blue marker per
// target (each plus the legend's), counted by their fill colours in cairo's SVG.
TEST(HessChart, SvgParsesAndHasOneMarkerPerTarget) {
  const auto charts = clinical::compute_hess(clinical::build_patient_eyes(clinical::load_patient("r-vi-palsy"), ""),
                                             clinical::default_hess_targets());
  const std::string svg = render_hess_charts(charts, {}, ImageFormat::Svg);
  const std::string path = write_temp(svg, "chart_svg");
  EXPECT_EQ(std::system(("xmllint --noout " + path).c_str()), 0) << "xmllint rejected the SVG";
  std::remove(path.c_str());
  auto count = [&](const std::string& needle) {
    size_t n = 0;
    for (size_t k = svg.find(needle); k != std::string::npos; k = svg.find(needle, k + 1)) ++n;
    return n;
  };
  size_t targets = 0, plotted = 0;
  for (const auto& c : charts) {
    targets += c.points.size();
    for (const auto& pt : c.points) plotted += pt.converged ? 1 : 0;
  }
  EXPECT_EQ(count("fill:rgb(85%,10%,10%)"), plotted + 1);
  EXPECT_EQ(count("fill:rgb(10%,30%,90%)"), targets + 1);
}

// Every nine-position entry of both squint-angle tables is printed as the library computes it.
TEST(HessReport, EveryTableEntryIsPrinted) {
  ReportOptions o;
  o.date = "2026-12-12";
  const clinical::Patient p = clinical::load_patient("l-iv-palsy");
  const std::string path = write_temp(render_hess_report(p, o), "table");
  const std::string text = shell("pdftotext -f 1 -l 1 -raw " + path + " -");
  std::remove(path.c_str());
  const auto charts = clinical::compute_hess(clinical::build_patient_eyes(p, ""), clinical::default_hess_targets());
  int checked = 0;
  for (const auto& c : charts)
    for (const auto& pt : c.points) {
      if (pt.field != "inner" || !pt.converged) continue;
      // Values that round to zero are printed "+0.0" (no negative zero on a clinical form).
      auto one = [](double x) { return std::abs(x) < 0.05 ? 0.0 : x; };
      char entry[64];
      std::snprintf(entry, sizeof entry, "HD %+.1f VD %+.1f", one(units::rad_to_pd(pt.hd)), one(units::rad_to_pd(pt.vd)));
      EXPECT_NE(text.find(entry), std::string::npos) << entry;
      ++checked;
    }
  EXPECT_EQ(checked, 18);
  EXPECT_EQ(text.find("-0.0"), std::string::npos) << "negative zero printed";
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
