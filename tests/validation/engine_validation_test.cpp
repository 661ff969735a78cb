// Every row of `eyesim validate` for the default model must pass, and the table must be
// complete (each check reports a finite number and names its source).
#include <gtest/gtest.h>

#include <cmath>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/validation.hpp"

namespace eyesim {
namespace {

TEST(EngineValidation, AllRowsPassOnTheDefaultModel) {
  const std::vector<ValidationRow> rows = run_engine_validation(load_builtin_model(default_model_name()));
  ASSERT_GE(rows.size(), 10u);
  for (const ValidationRow& r : rows) {
    SCOPED_TRACE(r.id);
    EXPECT_TRUE(std::isfinite(r.ours));
    EXPECT_FALSE(r.source.empty());
    EXPECT_GE(r.tolerance, 0);
    if (r.informational) continue;
    if (r.limitation) {
      // A known limitation must be a real disagreement with an explanation, never a pass.
      EXPECT_FALSE(r.pass);
      EXPECT_FALSE(r.note.empty());
      continue;
    }
    EXPECT_TRUE(r.pass) << r.quantity << ": ours " << r.ours << " vs " << r.reference << " ± " << r.tolerance;
  }
}

}  // namespace
}  // namespace eyesim
