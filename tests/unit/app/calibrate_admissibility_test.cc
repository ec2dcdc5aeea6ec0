// The calibration report says when a calibrated point is one the Couette flows will refuse
// (a negative c4: fem::CouetteSolver::check_well_posed), instead of leaving it to the flow.
#include <gtest/gtest.h>

#include "app/calibrate/pipeline.h"

namespace grainflow::calibration {
namespace {

TEST(CalibrateAdmissibility, NegativeC4IsNotedForTheFlows) {
  CalibrationPoint p;
  p.c[3] = {-305.9, 194.5, "estimate"};  // the steady inversion of a DEM realisation (docs/flow.md)
  const auto notes = flow_admissibility_notes(p, "steady");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("c4 = -305.9 +- 194.5"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("Couette flows refuse"), std::string::npos) << notes[0];
  p.c[3] = {459.9, 31, "estimate"};
  EXPECT_TRUE(flow_admissibility_notes(p, "steady").empty());
  p.c[3] = {0.0, 0, "exact"};  // the Maxwell limit is admissible
  EXPECT_TRUE(flow_admissibility_notes(p, "transient").empty());
}

}  // namespace
}  // namespace grainflow::calibration
