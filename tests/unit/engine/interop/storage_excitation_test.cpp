// Muscle inputs from storage files (engine/src/interop/storage_excitation.cpp): which columns feed which
// muscle, the conjugate rule for an eye without columns, errors that name the column, and the
// initial state of a replay.
#include "eyesim/engine/storage_excitation.hpp"

#include <gtest/gtest.h>

#include "eyesim/engine/osim_import.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

const std::string kUpat = EYESIM_SOURCE_DIR "/data/upat/";

StorageTable table(const std::vector<std::string>& labels, const std::vector<std::vector<double>>& rows) {
  StorageTable t;
  t.labels = labels;
  t.rows = rows;
  return t;
}

std::vector<std::string> our_labels(const std::string& eye, const std::string& suffix = "") {
  std::vector<std::string> l;
  for (Muscle m : kAllMuscles) l.push_back(eye + "_" + std::string(muscle_name(m)) + suffix);
  return l;
}

TEST(StorageExcitation, OurColumnNamesBothEyesInterpolatedLinearly) {
  std::vector<std::string> labels{"time"};
  for (const auto& l : our_labels("right")) labels.push_back(l);
  for (const auto& l : our_labels("left", "_excitation")) labels.push_back(l);
  StorageTable t = table(labels, {{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0, 0, 0, 0, 0, 0},
                                  {1, 0.3, 0.2, 0.3, 0.4, 0.5, 0.6, 1, 1, 1, 1, 1, 1}});
  const StorageMuscleColumns cols = find_storage_muscle_columns(t, test::default_model(), "excitation", "t.sto");
  EXPECT_TRUE(cols.notes.empty());
  const ExcitationFunction u = make_storage_excitation(t, cols, "t.sto");
  MuscleActivations r, l;
  u(0.25, r, l);
  EXPECT_DOUBLE_EQ(r[Muscle::LR], 0.15);
  EXPECT_DOUBLE_EQ(r[Muscle::IO], 0.6);
  EXPECT_DOUBLE_EQ(l[Muscle::SO], 0.25);
  u(5.0, r, l);  // the end value is held
  EXPECT_DOUBLE_EQ(l[Muscle::MR], 1.0);
}

// UPAT's controls name the right eye's muscles only (r_Lateral_Rectus ...): the imported model's
// OpenSim names find them, and the left eye gets the same values (conjugate), with a note.
TEST(StorageExcitation, OpenSimNamesAndTheConjugateEye) {
  const OsimImport imp = import_osim_file(kUpat + "UPAT_Eye_Model_Passive_Pulleys_v4.osim");
  const StorageTable controls = read_storage_file(kUpat + "UPAT_Eye_Model_Passive_Pulleys_v4_Controls_v4.sto");
  const StorageMuscleColumns cols = find_storage_muscle_columns(controls, imp.model, "excitation", "controls");
  ASSERT_EQ(cols.notes.size(), 1u);
  EXPECT_NE(cols.notes[0].find("left"), std::string::npos);
  EXPECT_EQ(controls.labels[*cols.right[Muscle::SO]], "r_Superior_Oblique");
  EXPECT_EQ(cols.left[Muscle::SO], cols.right[Muscle::SO]);
  // The states file names activations "<muscle>/activation".
  const StorageTable states = read_storage_file(kUpat + "UPAT_Eye_Model_Passive_Pulleys_v4_States_v4.sto");
  const StorageMuscleColumns acts = find_storage_muscle_columns(states, imp.model, "activation", "states");
  EXPECT_EQ(states.labels[*acts.right[Muscle::IO]], "r_Inferior_Oblique/activation");
}

TEST(StorageExcitation, ErrorsNameTheFileAndTheColumn) {
  std::vector<std::string> labels{"time"};
  for (const auto& l : our_labels("right")) labels.push_back(l);
  labels.pop_back();  // no right_IO
  StorageTable partial = table(labels, {{0, 0, 0, 0, 0, 0}});
  try {
    find_storage_muscle_columns(partial, test::default_model(), "excitation", "p.sto");
    FAIL() << "partial columns accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "p.sto");
    EXPECT_NE(std::string(e.what()).find("IO"), std::string::npos);
  }
  EXPECT_THROW(find_storage_muscle_columns(table({"time", "foo"}, {{0, 0}}), test::default_model(), "excitation", "f.sto"),
               InputError);
  labels.push_back("right_IO");
  StorageTable bad = table(labels, {{0, 0, 0, 0, 0, 0, 1.5}});
  const StorageMuscleColumns cols = find_storage_muscle_columns(bad, test::default_model(), "excitation", "b.sto");
  try {
    make_storage_excitation(bad, cols, "b.sto");
    FAIL() << "value outside [0, 1] accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("right_IO"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("row 1"), std::string::npos);
  }
  // The default model's burst ceiling admits a burst level (its own saccade trajectories read back),
  // but nothing beyond it.
  EXPECT_EQ(max_storage_input(test::default_model()), 2.145);
  EXPECT_NO_THROW(make_storage_excitation(bad, cols, "b.sto", max_storage_input(test::default_model())));
  bad.rows[0].back() = 2.5;
  try {
    make_storage_excitation(bad, cols, "b.sto", 2.145);
    FAIL() << "value above the burst ceiling accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside [0, 2.145]"), std::string::npos) << e.what();
  }
}

// The first row of a states file: OpenSim coordinate columns mapped to Fick angles by the model's
// names and signs (t = −inc_exc for the right eye), or eyesim's own degree columns.
TEST(StorageExcitation, InitialStateFromOpenSimOrEyesimColumns) {
  const OsimImport imp = import_osim_file(kUpat + "UPAT_Eye_Model_Passive_Pulleys_v4.osim");
  const OpenSimNames& n = imp.model.opensim_names[0];
  StorageTable t = table({"time", n.joint + "/" + n.coordinates[0] + "/value", n.joint + "/" + n.coordinates[1] + "/value",
                          n.joint + "/" + n.coordinates[2] + "/value", "r_Medial_Rectus/activation"},
                         {{0, 0.1, -0.2, 0.03, 0.4}});
  // Only MR has an activation column: the other muscles' are missing, which is refused.
  EXPECT_THROW(read_storage_initial_state(t, imp.model, "s.sto"), InputError);
  t.labels.pop_back();
  for (auto& r : t.rows) r.pop_back();
  const StorageInitialState s = read_storage_initial_state(t, imp.model, "s.sto");
  ASSERT_TRUE(s.pose[0]);
  EXPECT_DOUBLE_EQ(s.pose[0]->h, 0.1 * n.coordinate_scale[0]);
  EXPECT_DOUBLE_EQ(s.pose[0]->t, 0.03 * n.coordinate_scale[2]);
  EXPECT_EQ(n.coordinate_scale[2], -1.0);  // UPAT's +inc_exc is excyclotorsion, ours is intorsion
  EXPECT_FALSE(s.pose[1]);
  EXPECT_FALSE(s.activation[0]);
  const StorageInitialState ours =
      read_storage_initial_state(table({"time", "left_h_deg", "left_v_deg", "left_t_deg"}, {{0, 10, 5, 1}}),
                                 test::default_model(), "o.sto");
  ASSERT_TRUE(ours.pose[1]);
  EXPECT_NEAR(ours.pose[1]->v, test::deg(5), 1e-15);
}

}  // namespace
}  // namespace eyesim
