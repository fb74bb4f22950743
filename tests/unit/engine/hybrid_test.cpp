// The event root finder (src/engine/hybrid.hpp RootIllinois): its bracket contract and how
// many evaluations it needs.
#include "engine/hybrid.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hrimpact::detail {
namespace {

struct Counted {
  double (*g)(double);
  int calls = 0;
  double operator()(double t) {
    ++calls;
    return g(t);
  }
};

// Contract: returns b' with f(b') <= 0; the root lies within tol below b'.
void ExpectBracket(double (*g)(double), double root, double a, double b, double tol,
                   int max_calls) {
  Counted f{g};
  const double r = RootIllinois(f, a, g(a), b, g(b), tol);
  EXPECT_LE(g(r), 0.0);
  EXPECT_LE(r - root, tol * 1.0000001);
  EXPECT_GE(r - root, -1e-15);
  EXPECT_LE(f.calls, max_calls);
}

TEST(RootIllinois, LinearWitnessInFewEvaluations) {
  // The robot-stop witness t_imp - t: the secant is exact at once, then one trial
  // tol/2 beyond closes the bracket.
  ExpectBracket([](double t) { return 0.11547005383792516 - t; }, 0.11547005383792516, 0.1113,
                0.1163, 1e-12, 3);
  ExpectBracket([](double t) { return 0.3 - 2.0 * t; }, 0.15, 0.0, 1.0, 1e-12, 3);
}

TEST(RootIllinois, ExactZeroEndsTheSearch) {
  // f(c) == 0 exactly at the first secant point: no more evaluations.
  Counted f{[](double t) { return 0.5 - t; }};
  const double r = RootIllinois(f, 0.0, 0.5, 1.0, -0.5, 1e-12);
  EXPECT_EQ(r, 0.5);
  EXPECT_EQ(f.calls, 1);
}

TEST(RootIllinois, SmoothNonlinearWitnesses) {
  // Curved witnesses like ω(t) approaching a stick, or N_s - |Q(t)|.
  ExpectBracket([](double t) { return std::cos(t); }, M_PI / 2, 1.0, 2.0, 1e-12, 8);
  ExpectBracket([](double t) { return 1.0 - std::exp(8.0 * t); }, 0.0, -0.5, 0.3, 1e-12, 16);
  ExpectBracket([](double t) { return 1e-3 - t * t * t; }, 0.1, 0.0, 1.0, 1e-13, 20);
}

TEST(RootIllinois, FlatThenSteep) {
  // A witness nearly flat over most of the bracket (a tangency-like approach): the
  // bisection safeguard keeps the count bounded.
  ExpectBracket([](double t) { return 1e-9 - std::pow(t, 9); }, std::pow(1e-9, 1.0 / 9), 0.0, 1.0,
                1e-12, 60);
}

}  // namespace
}  // namespace hrimpact::detail
