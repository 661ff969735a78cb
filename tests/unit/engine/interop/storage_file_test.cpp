// OpenSim storage files (engine/src/interop/storage_file.cpp): what we write OpenSim reads back exactly,
// what OpenSim wrote (the UPAT run) we read, and a broken file names its line and its fault.
#include "eyesim/engine/storage_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace eyesim {
namespace {

const std::string kUpatDir = std::string(EYESIM_SOURCE_DIR) + "/data/upat/";

std::string where_of(const std::string& text) {
  try {
    parse_storage(text, "bad.sto");
  } catch (const InputError& e) {
    return e.where() + " | " + e.reason();
  }
  return "no error";
}

// A table survives write -> parse bit for bit (%.17g), name, units flag and labels included.
TEST(StorageFile, RoundTripIsExact) {
  StorageTable t;
  t.name = "states";
  t.in_degrees = true;
  t.labels = {"time", "r_eye_add_abd", "a label with spaces"};
  t.rows = {{0.0, 0.1, 1.0 / 3.0}, {0.001, -2.5e-300, 6.02214076e23}, {0.5, std::nextafter(1.0, 2.0), -0.0}};
  const std::string text = write_storage(t);
  EXPECT_NE(text.find("version=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\n"), std::string::npos);
  const StorageTable back = parse_storage(text, "<string>");
  EXPECT_EQ(back.name, "states");
  EXPECT_TRUE(back.in_degrees);
  EXPECT_EQ(back.labels, t.labels);
  ASSERT_EQ(back.rows.size(), 3u);
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 3; ++c) EXPECT_EQ(back.rows[r][c], t.rows[r][c]) << r << "," << c;
  EXPECT_EQ(*back.column("r_eye_add_abd"), 1u);
  EXPECT_FALSE(back.column("nope"));
}

TEST(StorageFile, WriterRefusesNonFiniteValues) {
  StorageTable t;
  t.labels = {"time", "x"};
  t.rows = {{0.0, std::nan("")}};
  EXPECT_THROW(write_storage(t), NonFiniteError);
}

// Linear interpolation between rows, end values held outside the table.
TEST(StorageFile, InterpolatesLinearlyAndHoldsTheEnds) {
  const StorageTable t = parse_storage("version=1\nendheader\ntime\tu\n0\t0\n1\t10\n3\t30\n", "<string>");
  constexpr double kExact = 1e-12;  // two multiplications and an addition
  EXPECT_NEAR(interpolate_storage_column(t, 1, 0.25), 2.5, kExact);
  EXPECT_NEAR(interpolate_storage_column(t, 1, 2.0), 20.0, kExact);
  EXPECT_EQ(interpolate_storage_column(t, 1, 1.0), 10.0);
  EXPECT_EQ(interpolate_storage_column(t, 1, -1.0), 0.0);
  EXPECT_EQ(interpolate_storage_column(t, 1, 9.0), 30.0);
}

// Each fault names the file and the line where it is, and says what is wrong.
TEST(StorageFile, ErrorsNameFileLineAndFault) {
  EXPECT_EQ(where_of("version=1\nnRows=1\ntime\tx\n0\t1\n"), "bad.sto:4 | no \"endheader\" line: not an OpenSim storage file");
  EXPECT_EQ(where_of("x\nendheader\ntime\ta\tb\n0\t1\t2\n1\t2\n"),
            "bad.sto:5 | row has 2 values, expected 3 (one per column label)");
  EXPECT_EQ(where_of("endheader\ntime\ta\n0\t1\n0.1\tabc\n"), "bad.sto:4 | column \"a\": \"abc\" is not a finite number");
  EXPECT_EQ(where_of("endheader\ntime\ta\n0\tnan\n"), "bad.sto:3 | column \"a\": \"nan\" is not a finite number");
  EXPECT_EQ(where_of("endheader\ntime\ta\n0\t1\n0.2\t1\n0.2\t1\n"),
            "bad.sto:5 | time 0.2 does not increase (previous row 0.200000)");
  EXPECT_EQ(where_of("nRows=3\nendheader\ntime\ta\n0\t1\n1\t1\n"), "bad.sto:5 | header says nRows=3 but the table has 2 rows");
  EXPECT_EQ(where_of("nColumns=3\nendheader\ntime\ta\n0\t1\n"), "bad.sto:3 | header says nColumns=3 but there are 2 column labels");
  EXPECT_EQ(where_of("endheader\nt\ta\n0\t1\n"), "bad.sto:2 | first column must be \"time\", got \"t\"");
  EXPECT_EQ(where_of("endheader\ntime\ta\ta\n"), "bad.sto:2 | duplicate column \"a\"");
  EXPECT_EQ(where_of("inDegrees=maybe\nendheader\ntime\n"), "bad.sto:1 | inDegrees must be yes or no, got \"maybe\"");
  EXPECT_EQ(where_of("endheader\n\n"), "bad.sto:2 | no column labels after endheader");
}

TEST(StorageFile, MissingFileIsAnInputErrorNamingThePath) {
  try {
    read_storage_file("/nonexistent/x.sto");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/nonexistent/x.sto");
  }
}

// The UPAT run as OpenSim 4.0 wrote it (reference/upat/README.md): 759 rows over 1 s, radians,
// the six right-eye excitations; the states file's right eye ends at +14.9 deg adduction and
// -14.9 deg depression, the left eye equal (it is coupled coordinate by coordinate).
TEST(StorageFile, ReadsTheUpatControlsAndStates) {
  constexpr double kPrinted = 5e-9;  // the files print 8 decimals
  const StorageTable controls = read_storage_file(kUpatDir + "UPAT_Eye_Model_Passive_Pulleys_v4_Controls_v4.sto");
  EXPECT_EQ(controls.name, "controls");
  EXPECT_FALSE(controls.in_degrees);
  EXPECT_EQ(controls.labels, (std::vector<std::string>{"time", "r_Lateral_Rectus", "r_Medial_Rectus", "r_Superior_Rectus",
                                                       "r_Inferior_Rectus", "r_Superior_Oblique", "r_Inferior_Oblique"}));
  ASSERT_EQ(controls.rows.size(), 759u);
  EXPECT_EQ(controls.rows.front()[0], 0.0);
  EXPECT_EQ(controls.rows.back()[0], 1.0);
  EXPECT_NEAR(controls.rows.back()[controls.require_column("r_Superior_Oblique")], 0.10091812, kPrinted);

  const StorageTable states = read_storage_file(kUpatDir + "UPAT_Eye_Model_Passive_Pulleys_v4_States_v4.sto");
  EXPECT_EQ(states.name, "states");
  ASSERT_EQ(states.labels.size(), 19u);
  ASSERT_EQ(states.rows.size(), 759u);
  const size_t h = states.require_column("Right_Eye_Joint/r_eye_add_abd/value");
  const size_t v = states.require_column("Right_Eye_Joint/r_eye_sup_inf/value");
  const size_t hl = states.require_column("Left_Eye_Joint/l_eye_add_abd/value");
  states.require_column("r_Inferior_Oblique/activation");
  EXPECT_NEAR(states.rows.back()[h], 0.26037779, kPrinted);
  EXPECT_NEAR(states.rows.back()[v], -0.26047792, kPrinted);
  EXPECT_EQ(states.rows.back()[hl], states.rows.back()[h]);
  // Between the rows at 0.74911097 s and 0.75092459 s (checked by hand from the two rows).
  EXPECT_NEAR(interpolate_storage_column(states, h, 0.75), 0.25995083, 1e-8);
  EXPECT_THROW(states.require_column("r_eye_add_abd"), InputError);
}

}  // namespace
}  // namespace eyesim
