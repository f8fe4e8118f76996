#include "teleassist/assist/phase_dynamics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "testing.hpp"

namespace teleassist::assist {
namespace {

// The discretisation is exact for a straight path (phase_dynamics.hpp), so the discrete phase and
// the closed form differ by round-off only: a few ulps per tick, accumulated over ≤ 5000 ticks of a
// phase of order 1.
constexpr double kExactTol = 1e-12;
constexpr double kDt = 1e-3;

// A straight path in n dimensions, μ̂(s) = a + b s (J = b), and an operator at x (velocity x_dot).
struct Line {
  Eigen::VectorXd a, b, w;
  // the phase x projects to in W's metric: bᵀW(x − a) / bᵀWb
  double Projection(const Eigen::VectorXd& x) const {
    return b.cwiseProduct(w).dot(x - a) / b.cwiseProduct(w).dot(b);
  }
  Eigen::VectorXd At(double s) const { return a + b * s; }
};

Line Scalar() {  // the brief's 1-D case: μ̂(s) = 0.2 + 0.5 s
  Line l;
  l.a = Eigen::VectorXd::Constant(1, 0.2);
  l.b = Eigen::VectorXd::Constant(1, 0.5);
  l.w = Eigen::VectorXd::Ones(1);
  return l;
}

Line Pose7() {  // a 7-D straight path with orientation entries weighted 0.3
  Line l;
  l.a.resize(7);
  l.b.resize(7);
  l.w.resize(7);
  l.a << 0.6, -0.5, 0.2, 0.9, 0.1, -0.2, 0.3;
  l.b << 0.1, -0.3, 0.2, -0.1, 0.05, 0.2, 0.0;
  l.w << 1, 1, 1, 0.3, 0.3, 0.3, 0.3;
  return l;
}

PhaseDynamicsOptions Gains(double K, double B, double max_rate) {
  PhaseDynamicsOptions o;
  o.K_sigma = K;
  o.B_sigma = B;
  o.max_rate = max_rate;
  return o;
}

// operator at rest: ṡ = (K(x − a − b s))/(B b) relaxes to s* = (x − a)/b at rate λ = K/B,
// s(t) = s* + (s0 − s*) e^{−λt}
// (max_rate high enough never to bind)
void CheckAtRest(const Line& line, double K, double B, double s0, double s_star) {
  PhaseDynamics dyn(Gains(K, B, 1e6));
  dyn.Reset(s0);
  const Eigen::VectorXd x = line.At(s_star);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(x.size());
  const double lambda = K / B;
  double worst = 0.0;
  for (int n = 1; n <= 2000; ++n) {
    const Eigen::VectorXd mu = line.At(dyn.s());
    ASSERT_EQ(dyn.Step(mu, line.b, x, zero, line.w, kDt), core::Status::kOk);
    const double closed = s_star + (s0 - s_star) * std::exp(-lambda * n * kDt);
    worst = std::max(worst, std::abs(dyn.s() - closed));
  }
  EXPECT_LE(worst, kExactTol) << "λ = " << lambda;
}

TEST(PhaseDynamicsTest, OperatorAtRestRelaxesExponentiallyAsTheClosedForm) {
  CheckAtRest(Scalar(), 4.0, 2.0, 0.1, 0.5);   // λ = 2/s, 2 s: e^{-4}
  CheckAtRest(Scalar(), 10.0, 1.0, 0.9, 0.3);  // backwards
  CheckAtRest(Pose7(), 3.0, 0.5, 0.2, 0.75);   // weighted 7-D
}

TEST(PhaseDynamicsTest, StiffFixtureStaysExactWhereExplicitEulerDiverges) {
  // λΔt = 5: explicit Euler's factor 1 − λΔt = −4 would blow up; the exponential step does not
  CheckAtRest(Scalar(), 5000.0, 1.0, 0.1, 0.6);
}

TEST(PhaseDynamicsTest, MovingOperatorIsTrackedAsTheClosedForm) {
  // x(t) = μ̂(s_x(t)) + d, d off the path (W-orthogonal to b), s_x(t) = s_x0 + v t:
  // s(t) = s_x(t) + (s0 − s_x0) e^{−λt}, forwards and backwards
  const Line line = Pose7();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(7);
  d(0) = 0.03;
  d -= line.b * line.Projection(line.a + d);  // remove its component along the path
  for (const double v : {0.2, -0.25}) {
    PhaseDynamics dyn(Gains(6.0, 1.5, 1.0));
    const double s0 = 0.45, s_x0 = 0.5, lambda = 4.0;
    dyn.Reset(s0);
    double worst = 0.0;
    for (int n = 0; n < 1000; ++n) {
      const double t = n * kDt;
      const Eigen::VectorXd x = line.At(s_x0 + v * t) + d;
      const Eigen::VectorXd x_dot = line.b * v;
      ASSERT_EQ(dyn.Step(line.At(dyn.s()), line.b, x, x_dot, line.w, kDt), core::Status::kOk);
      const double closed = s_x0 + v * (t + kDt) + (s0 - s_x0) * std::exp(-lambda * (t + kDt));
      worst = std::max(worst, std::abs(dyn.s() - closed));
    }
    EXPECT_LE(worst, kExactTol) << "v = " << v;
    if (v < 0) {
      EXPECT_LT(dyn.s(), s0);  // against the path: the cart goes backwards
    }
  }
}

TEST(PhaseDynamicsTest, RateIsLimited) {
  const Line line = Scalar();
  PhaseDynamics dyn(Gains(10.0, 1.0, 0.5));
  dyn.Reset(0.0);
  const Eigen::VectorXd x = line.At(1.0), zero = Eigen::VectorXd::Zero(1);
  for (int n = 1; n <= 100; ++n) {
    ASSERT_EQ(dyn.Step(line.At(dyn.s()), line.b, x, zero, line.w, kDt), core::Status::kOk);
    // unlimited ≈ λ (1 − s) ≥ 9.5 here: every tick moves exactly max_rate Δt
    EXPECT_GT(dyn.unlimited_rate(), 0.5);
    EXPECT_NEAR(dyn.rate(), 0.5, kExactTol);
    EXPECT_NEAR(dyn.s(), 0.5 * n * kDt, kExactTol);
  }
}

TEST(PhaseDynamicsTest, PhaseIsClampedToTheUnitInterval) {
  const Line line = Scalar();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  for (const double target : {1.6, -0.7}) {
    PhaseDynamics dyn(Gains(20.0, 1.0, 2.0));
    dyn.Reset(0.5);
    const Eigen::VectorXd x = line.At(target);
    for (int n = 0; n < 3000; ++n) {
      ASSERT_EQ(dyn.Step(line.At(dyn.s()), line.b, x, zero, line.w, kDt), core::Status::kOk);
      ASSERT_GE(dyn.s(), 0.0);
      ASSERT_LE(dyn.s(), 1.0);
    }
    EXPECT_EQ(dyn.s(), target > 1 ? 1.0 : 0.0);
    EXPECT_EQ(dyn.rate(), 0.0);  // pinned at the end: no feed-forward beyond it
  }
}

TEST(PhaseDynamicsTest, FlatPathHoldsThePhase) {
  const Line line = Scalar();
  PhaseDynamics dyn;
  dyn.Reset(0.3);
  const Eigen::VectorXd J = Eigen::VectorXd::Constant(1, 1e-7);  // JᵀJ = 1e-14 ≤ floor
  ASSERT_EQ(dyn.Step(line.At(0.3), J, line.At(0.9), Eigen::VectorXd::Ones(1), line.w, kDt),
            core::Status::kOk);
  EXPECT_TRUE(dyn.held());
  EXPECT_EQ(dyn.s(), 0.3);
  EXPECT_EQ(dyn.rate(), 0.0);
}

TEST(PhaseDynamicsTest, GivenProjectionOnAStraightPathIsTheFirstOrderStep) {
  // on a line the nearest point is the first-order projection and the tangent is J everywhere:
  // both steps agree to round-off, forwards and backwards
  const Line line = Pose7();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(7);
  d(1) = 0.02;
  d -= line.b * line.Projection(line.a + d);
  PhaseDynamics a(Gains(6.0, 1.5, 1.0)), b(Gains(6.0, 1.5, 1.0));
  a.Reset(0.45);
  b.Reset(0.45);
  for (int n = 0; n < 1000; ++n) {
    const double v = n < 500 ? 0.2 : -0.3;
    const Eigen::VectorXd x = line.At(0.5 + 0.1 * std::sin(n * kDt * 3.0)) + d;
    const Eigen::VectorXd x_dot = line.b * v;
    ASSERT_EQ(a.Step(line.At(a.s()), line.b, x, x_dot, line.w, kDt), core::Status::kOk);
    ASSERT_EQ(b.Step(line.Projection(x), line.b, x_dot, line.w, kDt), core::Status::kOk);
    ASSERT_NEAR(a.s(), b.s(), kExactTol) << "tick " << n;
  }
}

// A 3-D path with a dwell: along x over s ∈ [0, 0.4] (0.1 m), at one point over [0.4, 0.7],
// then down along −z over [0.7, 1] (0.09 m); sampled at 101 phases.
SampledPath DwellPath() {
  SampledPath path(3, 101);
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    const double along = std::min(s, 0.4) / 0.4 * 0.1, down = std::max(s - 0.7, 0.0) / 0.3 * 0.09;
    path.points().col(i) = Eigen::Vector3d(along, 0.0, -down);
  }
  return path;
}

TEST(PhaseDynamicsTest, NearestPointOnTheWholePathCrossesADwell) {
  SampledPath path = DwellPath();
  SampledPath::Projection p = path.MakeProjection();
  const Eigen::Vector3d w = Eigen::Vector3d::Ones();
  // the operator 3 cm down the last stretch, 2 mm to the side: s = 0.7 + 0.3 · 3/9, exactly
  const Eigen::Vector3d x(0.1, 0.002, -0.03);
  ASSERT_EQ(path.Nearest(x, w, 0.55, &p), core::Status::kOk);
  EXPECT_NEAR(p.s, 0.8, 1e-12);
  EXPECT_NEAR(p.distance, 0.002, 1e-12);
  EXPECT_TRUE(testing::CompareMatrices(p.tangent, Eigen::Vector3d(0, 0, -0.3), 1e-12));
  // Eq. (12)'s first-order step from the dwell holds the cart there (J = 0); with the projection
  // the cart relaxes to it: s(t) = 0.8 + (0.55 − 0.8) e^{−λt}
  PhaseDynamics first(Gains(10.0, 1.0, 10.0)), projected(Gains(10.0, 1.0, 10.0));
  first.Reset(0.55);
  projected.Reset(0.55);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int n = 1; n <= 500; ++n) {
    ASSERT_EQ(first.Step(path.points().col(55), zero, x, zero, w, kDt), core::Status::kOk);
    ASSERT_EQ(path.Nearest(x, w, projected.s(), &p), core::Status::kOk);
    ASSERT_EQ(projected.Step(p.s, p.tangent, zero, w, kDt), core::Status::kOk);
  }
  EXPECT_TRUE(first.held());
  EXPECT_EQ(first.s(), 0.55);
  EXPECT_NEAR(projected.s(), 0.8 - 0.25 * std::exp(-10.0 * 0.5), 1e-12);
}

TEST(PhaseDynamicsTest, OnADwellTheCartKeepsItsPhase) {
  // the operator at the dwell's point within the tremor, 0.2 mm nearer the last stretch: every
  // phase of [0.4, 0.69] (the samples' resolution) is as near, and the one nearest the hint wins
  // (SampledPath::kTieDistance)
  SampledPath path = DwellPath();
  SampledPath::Projection p = path.MakeProjection();
  const Eigen::Vector3d w = Eigen::Vector3d::Ones();
  for (const double hint : {0.45, 0.6, 0.65}) {
    ASSERT_EQ(path.Nearest(Eigen::Vector3d(0.1, 0.0003, -0.0002), w, hint, &p), core::Status::kOk);
    EXPECT_NEAR(p.s, hint, 1e-12) << hint;
  }
  // a start search (hint 0) takes the dwell's first phase
  ASSERT_EQ(path.Nearest(Eigen::Vector3d(0.1, 0.0, 0.0), w, 0.0, &p), core::Status::kOk);
  EXPECT_NEAR(p.s, 0.4, 1e-12);
  // sizes, values and construction are checked
  EXPECT_EQ(path.Nearest(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones(), 0.0, &p),
            core::Status::kSizeMismatch);
  EXPECT_EQ(path.Nearest(Eigen::Vector3d::Constant(std::nan("")), w, 0.0, &p),
            core::Status::kNotFinite);
  EXPECT_THAT([] { SampledPath bad(7, 1, 3); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("samples 1")));
}

// Nearest() reuses the segments' projections while x and the weight repeat and the points are
// untouched (phase_dynamics.hpp): every call must give the bits a fresh path gives, after the
// points were rewritten, the weight changed, a bad call, or with another hint.
TEST(PhaseDynamicsTest, RepeatedNearestGivesTheBitsOfAFreshPath) {
  SampledPath path = DwellPath();
  const auto shifted = [](SampledPath* p) {
    for (int i = 0; i <= 100; ++i) p->points().col(i) += Eigen::Vector3d(0.0, 0.004, 0.01);
  };
  const Eigen::Vector3d x(0.1, 0.002, -0.03), w = Eigen::Vector3d::Ones();
  const Eigen::Vector3d w_z(0.0, 0.0, 1.0), bad = Eigen::Vector3d::Constant(std::nan(""));
  struct Call {
    const Eigen::Vector3d* x;
    const Eigen::Vector3d* w;
    double hint;
    bool shift;  // rewrite the points first
  };
  const std::vector<Call> calls = {
      {&x, &w, 0.55, false},  {&x, &w, 0.9, false}, {&x, &w, 0.55, true}, {&x, &w_z, 0.55, false},
      {&bad, &w, 0.5, false}, {&x, &w, 0.2, false}, {&x, &w, 0.2, false}};
  SampledPath fresh = DwellPath();
  for (std::size_t i = 0; i < calls.size(); ++i) {
    if (calls[i].shift) {
      shifted(&path);
      shifted(&fresh);
    }
    SampledPath once = fresh;  // a copy that has never seen a call
    SampledPath::Projection p = path.MakeProjection(), q = once.MakeProjection();
    const core::Status status = path.Nearest(*calls[i].x, *calls[i].w, calls[i].hint, &p);
    ASSERT_EQ(status, once.Nearest(*calls[i].x, *calls[i].w, calls[i].hint, &q)) << "call " << i;
    if (status != core::Status::kOk) continue;
    EXPECT_EQ(p.s, q.s) << "call " << i;
    EXPECT_EQ(p.distance, q.distance) << "call " << i;
    EXPECT_TRUE(p.tangent == q.tangent) << "call " << i;
  }
}

TEST(PhaseDynamicsTest, BadInputsLeaveThePhaseAndSayWhy) {
  const Line line = Scalar();
  PhaseDynamics dyn;
  dyn.Reset(0.4);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1), two = Eigen::VectorXd::Ones(2);
  EXPECT_EQ(dyn.Step(one, two, one, one, one, kDt), core::Status::kSizeMismatch);
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(1, std::nan(""));
  EXPECT_EQ(dyn.Step(one, one, nan, one, one, kDt), core::Status::kNotFinite);
  EXPECT_EQ(dyn.Step(one, one, one, one, one, 0.0), core::Status::kNotFinite);
  EXPECT_EQ(dyn.s(), 0.4);
  EXPECT_EQ(dyn.rate(), 0.0);
  dyn.Reset(7.0);
  EXPECT_EQ(dyn.s(), 1.0);

  EXPECT_THAT([] { PhaseDynamics d(Gains(1.0, 0.0, 1.0)); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("PhaseDynamics(): B_sigma is 0.000000, expected > 0")));
  EXPECT_THAT([] { PhaseDynamics d(Gains(-1.0, 1.0, 1.0)); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("K_sigma is -1.000000, expected >= 0")));
  EXPECT_THAT([] { PhaseDynamics d(Gains(1.0, 1.0, std::nan(""))); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("max_rate")));
}

}  // namespace
}  // namespace teleassist::assist
