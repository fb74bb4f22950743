// fminsearch against MATLAB's documented behaviour, and the NLopt wrappers.
#include <gtest/gtest.h>

#include <cmath>

#include "hrimpact/estimation/optimize.hpp"

namespace hrimpact {
namespace {

double Rosenbrock(std::span<const double> x) {
  return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
}

// MATLAB: [x,fval,~,out] = fminsearch(@(x)100*(x(2)-x(1)^2)^2+(1-x(1))^2, [-1.2, 1])
// gives x = [1.0000 1.0000], fval = 8.1777e-10, 85 iterations, 159 funcCount.
TEST(FminsearchTest, RosenbrockMatchesMatlab) {
  const std::vector<double> x0{-1.2, 1.0};
  const OptimResult r = Fminsearch(Rosenbrock, x0);
  EXPECT_EQ(r.termination, TerminationType::kConvergence) << r.message;
  EXPECT_EQ(r.iterations, 85);
  EXPECT_EQ(r.evaluations, 159);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
  EXPECT_NEAR(r.fval, 8.1777e-10, 0.0001e-10 * 5);
}

// The budget MaxFunEvals = MaxIter = 200 n is honoured.
TEST(FminsearchTest, BudgetIs200TimesN) {
  const std::vector<double> x0{0.0, 0.0, 0.0, 0.0};
  // Unbounded below: the simplex expands until the budget stops it.
  auto f = [](std::span<const double> x) { return x[0] + 2 * x[1] + 3 * x[2] + 4 * x[3]; };
  FminsearchOptions o;
  o.tol_x = o.tol_fun = 1e-14;
  const OptimResult r = Fminsearch(f, x0, o);
  EXPECT_EQ(r.termination, TerminationType::kNoConvergence);
  EXPECT_EQ(TerminationTypeName(r.termination), "no_convergence");
  EXPECT_LE(r.iterations, 800);
  // An iteration may use up to n + 2 evaluations past the check.
  EXPECT_GE(r.evaluations, 800);
  EXPECT_LE(r.evaluations, 800 + 6);
}

TEST(FminsearchTest, QuadraticConverges) {
  auto f = [](std::span<const double> x) {
    return std::pow(x[0] - 3, 2) + 10 * std::pow(x[1] + 1, 2);
  };
  const OptimResult r = Fminsearch(f, std::vector<double>{1.0, 1.0});
  EXPECT_EQ(r.termination, TerminationType::kConvergence);
  EXPECT_NEAR(r.x[0], 3, 1e-3);
  EXPECT_NEAR(r.x[1], -1, 1e-3);
}

TEST(NloptMethodsTest, SbplxAndMlslFindRosenbrockMinimum) {
  NloptOptions o;
  o.lower = {-2, -2};
  o.upper = {2, 2};
  o.max_evals = 20000;
  o.xtol_rel = 1e-10;
  const OptimResult a = NloptSbplx(Rosenbrock, std::vector<double>{-1.2, 1}, o);
  EXPECT_NEAR(a.x[0], 1, 1e-3);
  EXPECT_NEAR(a.x[1], 1, 1e-3);
  o.max_evals = 5000;
  const OptimResult b = NloptMlsl(Rosenbrock, std::vector<double>{-1.2, 1}, o);
  EXPECT_NEAR(b.x[0], 1, 1e-2);
  EXPECT_NEAR(b.x[1], 1, 1e-2);
  EXPECT_LE(b.evaluations, 5000);
}

}  // namespace
}  // namespace hrimpact
