// TimeFunction: prescribed wall displacement d(t) with its velocity and acceleration, analytic for
// the sinusoid and parsed (muparser) for an expression of t.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/constants.h"
#include "core/input_error.h"
#include "core/time_function.h"

using namespace airgrain;
using constants::pi;

namespace {
constexpr double eps = std::numeric_limits<double>::epsilon();
}

TEST(TimeFunction, NoneIsAtRest) {
  const TimeFunction f = TimeFunction::none();
  EXPECT_EQ(f.kind(), TimeFunction::Kind::none);
  for (double t : {0.0, 0.37, 12.0}) {
    EXPECT_EQ(f.value(t), 0.0);
    EXPECT_EQ(f.derivative(t), 0.0);
    EXPECT_EQ(f.second_derivative(t), 0.0);
  }
  EXPECT_EQ(TimeFunction().kind(), TimeFunction::Kind::none);
  EXPECT_EQ(f.describe(), "at rest");
}

TEST(TimeFunction, SinusoidAtItsCharacteristicPoints) {
  const double A = 0.002, w = 2 * pi * 25, phase = 0.3;
  const TimeFunction f = TimeFunction::sinusoidal(A, w, phase);
  EXPECT_EQ(f.kind(), TimeFunction::Kind::sinusoidal);
  // At t = 0: A sin(phase), A w cos(phase), -A w^2 sin(phase).
  EXPECT_DOUBLE_EQ(f.value(0), A * std::sin(phase));
  EXPECT_DOUBLE_EQ(f.derivative(0), A * w * std::cos(phase));
  EXPECT_DOUBLE_EQ(f.second_derivative(0), -A * w * w * std::sin(phase));
  // Where the phase is pi/2 the displacement is at its crest: d = A, d' = 0, d'' = -A w^2.
  // Tolerances: one rounding of w t + phase (a few eps relative to pi/2) times the slope.
  const double t_crest = (pi / 2 - phase) / w;
  EXPECT_NEAR(f.value(t_crest), A, 4 * eps * A);
  EXPECT_NEAR(f.derivative(t_crest), 0.0, 16 * eps * A * w);
  EXPECT_NEAR(f.second_derivative(t_crest), -A * w * w, 4 * eps * A * w * w);
  // One period later the same state.
  const double T = 2 * pi / w;
  for (double t : {0.001, 0.0123})
    EXPECT_NEAR(f.value(t + T), f.value(t), 64 * eps * A) << t; // rounding of w (t + T), ~1e2 eps
}

TEST(TimeFunction, SinusoidDerivativesAreConsistent) {
  // d' and d'' against central differences of d and d' (truncation h^2/6 A w^3, h^2/6 A w^4).
  const double A = 0.0017, w = 2 * pi * 30.8;
  const TimeFunction f = TimeFunction::sinusoidal(A, w);
  const double h = 1e-6;
  for (double t = 0; t < 0.05; t += 0.00313) {
    const double dv = (f.value(t + h) - f.value(t - h)) / (2 * h);
    const double da = (f.derivative(t + h) - f.derivative(t - h)) / (2 * h);
    EXPECT_NEAR(f.derivative(t), dv, h * h / 6 * A * w * w * w + 8 * eps * A / h) << t;
    EXPECT_NEAR(f.second_derivative(t), da,
                h * h / 6 * A * std::pow(w, 4) + 8 * eps * A * w / h)
        << t;
  }
}

TEST(TimeFunction, ExpressionMatchesTheSinusoid) {
  const double A = 0.001, w = 2 * pi * 30;
  const TimeFunction s = TimeFunction::sinusoidal(A, w);
  const TimeFunction e =
      TimeFunction::expression("0.001*sin(2*pi*30*t)", "", "case.prm", "cell/displacement");
  EXPECT_EQ(e.kind(), TimeFunction::Kind::expression);
  EXPECT_EQ(e.describe(), "0.001*sin(2*pi*30*t)");
  const double h = 1e-7; // the step TimeFunction documents for the central difference
  for (double t = 0; t < 0.1; t += 0.000737) {
    // Same double operations in another order: differences of a few eps * A * w t, far below 1e-12.
    EXPECT_NEAR(e.value(t), s.value(t), 1e-12) << t;
    // Documented accuracy of the numerical velocity: truncation h^2/6 |d'''| <= 1e-14 |d'''|, plus
    // rounding of d over 2h (a few eps A / h) and of t +- h (eps t / 2h relative to d').
    EXPECT_NEAR(e.derivative(t), s.derivative(t),
                1e-14 * A * w * w * w + 4 * eps * A / h + eps * t / h * A * w)
        << t;
    // d'' by a second difference with step 1e-5: truncation h^2/12 |d''''|, rounding 4 eps A / h^2.
    const double h2 = 1e-5;
    EXPECT_NEAR(e.second_derivative(t), s.second_derivative(t),
                2 * h2 * h2 / 12 * A * std::pow(w, 4) + 16 * eps * A / (h2 * h2))
        << t;
  }
}

TEST(TimeFunction, GivenVelocityExpressionIsUsed) {
  const double A = 0.001, w = 2 * pi * 30;
  const TimeFunction s = TimeFunction::sinusoidal(A, w);
  const TimeFunction e = TimeFunction::expression(
      "0.001*sin(2*pi*30*t)", "0.001*2*pi*30*cos(2*pi*30*t)", "case.prm", "cell/displacement");
  for (double t = 0; t < 0.05; t += 0.0011)
    EXPECT_NEAR(e.derivative(t), s.derivative(t), 1e-13) << t; // same formula, rounding only
  const TimeFunction marked =
      TimeFunction::expression("t*t", "42", "case.prm", "cell/displacement");
  EXPECT_EQ(marked.derivative(0.5), 42.0) << "the parsed velocity, not a difference of d";
  EXPECT_EQ(marked.value(0.5), 0.25);
}

TEST(TimeFunction, CopiesEvaluateIndependently) {
  TimeFunction copy;
  {
    const TimeFunction e = TimeFunction::expression("3*t+1", "", "f", "e");
    copy = e;
  }
  EXPECT_EQ(copy.value(2.0), 7.0);
  // Exact for a line up to rounding: (eps 7 + 3 eps 2) / 2h ~ 1.5e-8 with h = 1e-7.
  EXPECT_NEAR(copy.derivative(2.0), 3.0, 1e-7);
  TimeFunction moved = std::move(copy);
  EXPECT_EQ(moved.value(1.0), 4.0);
}

TEST(TimeFunction, BadExpressionsAreInputErrors) {
  for (const std::string bad : {"0.001*sin(2*pi*30*t", "y*t", "sin(", "2**t", ""}) {
    try {
      TimeFunction::expression(bad, "", "case.prm", "cell/displacement");
      ADD_FAILURE() << "'" << bad << "' parsed";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "case.prm");
      EXPECT_EQ(e.entry(), "cell/displacement");
      EXPECT_EQ(e.value(), bad);
      EXPECT_NE(std::string(e.what()).find("case.prm"), std::string::npos);
    }
  }
  try {
    TimeFunction::expression("sin(t)", "cos(t", "case.prm", "cell/displacement");
    ADD_FAILURE() << "bad velocity expression parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.value(), "cos(t");
    EXPECT_NE(e.entry().find("velocity"), std::string::npos) << e.entry();
  }
}
