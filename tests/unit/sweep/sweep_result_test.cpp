// The typed sweep result (src/sweep/sweep_result.cpp): the peak-force grid over depth x
// deceleration, from scattered points and from a plan's rows.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

// Points in any order; values equal to rounding are one grid value; a cell with several
// points (another swept input) keeps the largest; an empty cell is NaN.
TEST(SweepResultTest, PointsMakeTheGridWithTheLargestPeakPerCell) {
  const std::vector<double> depth{0.010, 0.005, 0.005 + 1e-15, 0.010, 0.005};
  const std::vector<double> decel{1, 1, 1, 2, 3};
  const std::vector<double> peak{50, 30, 35, 70, 90};
  const SweepResult r = SweepResultFromPoints(depth, decel, peak);
  ASSERT_EQ(r.depths, (std::vector<double>{0.005, 0.010}));
  ASSERT_EQ(r.decels, (std::vector<double>{1, 2, 3}));
  ASSERT_EQ(r.peak_force.size(), 6u);
  EXPECT_EQ(r.PeakForce(0, 0), 35);
  EXPECT_EQ(r.PeakForce(1, 0), 50);
  EXPECT_TRUE(std::isnan(r.PeakForce(0, 1)));
  EXPECT_EQ(r.PeakForce(1, 1), 70);
  EXPECT_EQ(r.PeakForce(0, 2), 90);
  EXPECT_THROW(SweepResultFromPoints(depth, decel, std::vector<double>{1}), InputError);
}

// A plan's rows give the same grid as simulating each cell: the plan's model, its depth
// and decel axes, the largest peak over a swept parameter.
TEST(SweepResultTest, RowsOfAPlanGiveItsGrid) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {{"depth", 0.01, 0.02, 0.01}, {"decel", 1, 3, 2}, {"Kr", 4000, 6000, 2000}};
  ASSERT_EQ(plan.Validate(), "");
  const std::vector<SweepRow> rows = RunChunk(plan, {0, plan.size()});
  const SweepResult r = SweepResultFromRows(plan, rows);
  EXPECT_EQ(r.model, "pmla");
  ASSERT_EQ(r.depths, (std::vector<double>{0.01, 0.02}));
  ASSERT_EQ(r.decels, (std::vector<double>{1, 3}));
  for (std::size_t ia = 0; ia < 2; ++ia)
    for (std::size_t id = 0; id < 2; ++id) {
      // Row-major, Kr fastest: the two Kr values of this cell.
      const std::size_t k = (id * 2 + ia) * 2;
      const double expected = std::max(rows[k].metrics.peak_force, rows[k + 1].metrics.peak_force);
      EXPECT_EQ(r.PeakForce(id, ia), expected) << id << " " << ia;
      EXPECT_GT(expected, 0);
    }
  SweepPlan no_decel = plan;
  no_decel.axes.erase(no_decel.axes.begin() + 1);
  EXPECT_THROW(SweepResultFromRows(no_decel, rows), InputError);
}

}  // namespace
}  // namespace hrimpact
