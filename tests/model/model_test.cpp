// Robot models: analytic Jacobians against finite differences, aliases, hold controls, angles.
#include "karc/model/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

/// A uniform sample inside [lo, hi], with free components drawn from [-free, free].
Vec sampleIn(const Vec &lo, const Vec &hi, double free, std::mt19937 &rng) {
  Vec v(lo.size());
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    const double a = std::isfinite(lo[i]) ? lo[i] : -free, b = std::isfinite(hi[i]) ? hi[i] : free;
    v[i] = std::uniform_real_distribution<double>(a, b)(rng);
  }
  return v;
}

TEST(Model, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(7);
  constexpr double h = 1e-6;
  for (const auto &name : modelNames()) {
    SCOPED_TRACE(name);
    const ModelPtr m = makeModel(name);
    ASSERT_NE(m, nullptr);
    const int n = m->stateDim(), k = m->controlDim();
    for (int trial = 0; trial < 20; ++trial) {
      const Vec x = sampleIn(m->stateLower(), m->stateUpper(), kPi, rng);
      const Vec u = sampleIn(m->controlLower(), m->controlUpper(), 1.0, rng);
      Mat fx, fu;
      m->jacobians(x, u, fx, fu);
      ASSERT_EQ(fx.rows(), n);
      ASSERT_EQ(fx.cols(), n);
      ASSERT_EQ(fu.rows(), n);
      ASSERT_EQ(fu.cols(), k);
      Mat nx(n, n), nu(n, k);
      for (int j = 0; j < n; ++j) {
        Vec xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        nx.col(j) = (m->dynamics(xp, u) - m->dynamics(xm, u)) / (2 * h);
      }
      for (int j = 0; j < k; ++j) {
        Vec up = u, um = u;
        up[j] += h;
        um[j] -= h;
        nu.col(j) = (m->dynamics(x, up) - m->dynamics(x, um)) / (2 * h);
      }
      // Entries reach 100 (quadrotor torques / inertia): compare relative to the scale.
      EXPECT_LE((fx - nx).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + fx.lpNorm<Eigen::Infinity>()))
          << "x " << x.transpose();
      EXPECT_LE((fu - nu).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + fu.lpNorm<Eigen::Infinity>()))
          << "u " << u.transpose();
    }
  }
}

TEST(Model, DimensionsAndBoundsAreConsistent) {
  for (const auto &name : modelNames()) {
    SCOPED_TRACE(name);
    const ModelPtr m = makeModel(name);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->name(), name);
    EXPECT_EQ(m->stateLower().size(), m->stateDim());
    EXPECT_EQ(m->stateUpper().size(), m->stateDim());
    EXPECT_EQ(m->controlLower().size(), m->controlDim());
    EXPECT_EQ(m->controlUpper().size(), m->controlDim());
    EXPECT_TRUE((m->stateLower().array() < m->stateUpper().array()).all());
    EXPECT_TRUE((m->controlLower().array() < m->controlUpper().array()).all());
    EXPECT_GT(m->radius(), 0.0);
    EXPECT_GT(m->maxSpeed(), 0.0);
    EXPECT_EQ(m->dynamics(Vec::Zero(m->stateDim()), Vec::Zero(m->controlDim())).size(), m->stateDim());
  }
}

TEST(Model, AliasesResolveToTheCanonicalModel) {
  const std::vector<std::pair<std::string, std::string>> aliases = {
      {"unicycle1_v0", "unicycle_first_order_0"},  {"unicycle_first_order", "unicycle_first_order_0"},
      {"unicycle2_v0", "unicycle_second_order_0"}, {"double_integrator_0", "double_integrator"},
      {"integrator2_2d_v0", "double_integrator"},  {"single_integrator", "integrator1_2d_v0"},
      {"single_integrator_0", "integrator1_2d_v0"}};
  for (const auto &[alias, canonical] : aliases) {
    SCOPED_TRACE(alias);
    const ModelPtr a = makeModel(alias);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->name(), canonical);
    EXPECT_EQ(a, makeModel(canonical));
  }
  // The sphere unicycle is its own model: faster turning and a larger disc.
  const ModelPtr s = makeModel("unicycle_first_order_0_sphere"), u = makeModel("unicycle1");
  EXPECT_NE(s, u);
  EXPECT_EQ(s->radius(), 0.4);
  EXPECT_EQ(u->radius(), 0.28);
  EXPECT_EQ(s->controlUpper()[1], 2.0);
  EXPECT_EQ(u->controlUpper()[1], 0.5);
  for (const char *unknown :
       {"", "unicycle_first_order_1", "car_first_order_with_2_trailers_0", "Unicycle1", "unicycle1 "})
    EXPECT_EQ(makeModel(unknown), nullptr) << unknown;
}

TEST(Model, FootprintsAreDynobenchs) {
  // karc's own unicycles keep the paper's 0.28 m disc; dynobench's are 0.5 x 0.25 m boxes.
  for (const char *name : {"unicycle1", "unicycle2"}) {
    const ModelPtr m = makeModel(name);
    EXPECT_TRUE(m->footprint().isDisc()) << name;
    EXPECT_EQ(m->radius(), 0.28);
  }
  for (const char *name : {"unicycle_first_order_0", "unicycle_second_order_0"}) {
    const ModelPtr m = makeModel(name);
    ASSERT_EQ(m->footprint().parts.size(), 1u) << name;
    const FootprintPart &p = m->footprint().parts[0];
    EXPECT_EQ(p.shape, FootprintPart::Shape::Box);
    EXPECT_EQ(p.half, Eigen::Vector2d(0.25, 0.125));
    EXPECT_EQ(p.angle, 2);
    EXPECT_DOUBLE_EQ(m->radius(), std::hypot(0.25, 0.125));
  }
  const ModelPtr car = makeModel("car_first_order_with_1_trailers_0");
  ASSERT_EQ(car->footprint().parts.size(), 2u);
  const FootprintPart &body = car->footprint().parts[0], &trailer = car->footprint().parts[1];
  EXPECT_EQ(body.half, Eigen::Vector2d(0.25, 0.125));
  EXPECT_EQ(body.angle, 2);
  EXPECT_EQ(trailer.half, Eigen::Vector2d(0.15, 0.125));
  EXPECT_EQ(trailer.angle, 3);
  EXPECT_EQ(trailer.offset, Eigen::Vector2d(-0.5, 0.0)); // the hitch length, behind along theta1
  // The trailer's centre sits 0.5 m behind the car along the trailer's own heading.
  const PartPose tp = partPose(trailer, {1.0, 2.0, 0.0}, kPi / 2);
  EXPECT_NEAR(tp.centre.x(), 1.0, 1e-15);
  EXPECT_NEAR(tp.centre.y(), 1.5, 1e-15);
  EXPECT_DOUBLE_EQ(car->radius(), std::hypot(0.65, 0.125));
  for (const char *name : {"double_integrator", "integrator1_2d_v0", "integrator2_3d_v0"}) {
    EXPECT_TRUE(makeModel(name)->footprint().isDisc()) << name;
    EXPECT_EQ(makeModel(name)->radius(), 0.1) << name;
  }
}

TEST(Model, CarWithTrailerFollowsDynobench) {
  const ModelPtr m = makeModel("car_first_order_with_1_trailers_0");
  EXPECT_EQ(m->stateDim(), 4);
  EXPECT_EQ(m->controlDim(), 2);
  EXPECT_EQ(m->angleIndices(), (std::vector<int>{2, 3}));
  EXPECT_EQ(m->controlLower(), (Vec(2) << -0.1, -kPi / 3).finished());
  EXPECT_EQ(m->controlUpper(), (Vec(2) << 0.5, kPi / 3).finished());
  EXPECT_FALSE(m->stateLower().allFinite());
  const auto limits = m->angleLimits();
  ASSERT_EQ(limits.size(), 1u);
  EXPECT_EQ(limits[0].a, 2);
  EXPECT_EQ(limits[0].b, 3);
  EXPECT_DOUBLE_EQ(limits[0].limit, kPi / 4);
  Vec x(4), u(2);
  x << 1.0, 2.0, 0.4, 0.1;
  u << 0.5, 0.3;
  const Vec f = m->dynamics(x, u);
  EXPECT_DOUBLE_EQ(f[0], 0.5 * std::cos(0.4));
  EXPECT_DOUBLE_EQ(f[1], 0.5 * std::sin(0.4));
  EXPECT_DOUBLE_EQ(f[2], 0.5 / 0.25 * std::tan(0.3));      // wheelbase l = 0.25
  EXPECT_DOUBLE_EQ(f[3], 0.5 / 0.5 * std::sin(0.4 - 0.1)); // hitch length 0.5
  // Driving straight on pulls the trailer into line.
  Vec y = x;
  u << 0.5, 0.0;
  for (int k = 0; k < 200; ++k)
    y = m->step(y, u, kMaxStepDuration);
  EXPECT_NEAR(wrapAngle(y[2] - y[3]), 0.0, 1e-3);
}

TEST(Model, Integrator2_3dFollowsDynobench) {
  const ModelPtr m = makeModel("integrator2_3d_v0");
  EXPECT_EQ(m->stateDim(), 6);
  EXPECT_EQ(m->controlDim(), 3);
  EXPECT_EQ(m->workspaceDim(), 3);
  EXPECT_EQ(m->stateUpper().tail<3>(), Eigen::Vector3d::Constant(0.5));
  EXPECT_EQ(m->stateLower().tail<3>(), Eigen::Vector3d::Constant(-0.5));
  EXPECT_EQ(m->controlUpper(), Eigen::Vector3d::Constant(2.0));
  EXPECT_EQ(m->controlLower(), Eigen::Vector3d::Constant(-2.0));
  EXPECT_FALSE(m->stateUpper().head<3>().allFinite());
  EXPECT_TRUE(m->angleIndices().empty());
  Vec x(6), u(3);
  x << 1, 2, 3, 0.1, -0.2, 0.3;
  u << 1, -1, 2;
  EXPECT_EQ(m->dynamics(x, u), (Vec(6) << 0.1, -0.2, 0.3, 1, -1, 2).finished());
  Vec moving = m->restState({1, 2, 3}, 0);
  moving[5] = 0.2;
  EXPECT_FALSE(m->holdControl(moving).has_value());
  // Braking reaches rest within the control bounds.
  for (int k = 0; k < 3; ++k)
    moving = m->step(moving, *m->brakeControl(moving, kMaxStepDuration), kMaxStepDuration);
  EXPECT_TRUE(m->holdControl(moving).has_value());
}

TEST(Model, HoldControlKeepsTheStateBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(0.1, 9.9), yaw(-kPi, kPi);
  for (const auto &name : modelNames()) {
    SCOPED_TRACE(name);
    const ModelPtr m = makeModel(name);
    for (int trial = 0; trial < 20; ++trial) {
      const Vec x = m->restState({pos(rng), pos(rng), pos(rng)}, yaw(rng));
      ASSERT_EQ(x.size(), m->stateDim());
      const auto u = m->holdControl(x);
      ASSERT_TRUE(u.has_value());
      ASSERT_EQ(u->size(), m->controlDim());
      EXPECT_TRUE((u->array() >= m->controlLower().array()).all() && (u->array() <= m->controlUpper().array()).all());
      Vec y = x;
      for (int k = 0; k < 100; ++k)
        y = m->step(y, *u, kMaxStepDuration);
      EXPECT_EQ(std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<size_t>(x.size())), 0);
    }
  }
}

TEST(Model, MovingStatesHaveNoHoldControl) {
  Vec u2 = makeModel("unicycle2")->restState({1, 1, 0}, 0.3);
  u2[3] = 0.1;
  EXPECT_FALSE(makeModel("unicycle2")->holdControl(u2).has_value());
  u2[3] = 0.0;
  u2[4] = -0.1;
  EXPECT_FALSE(makeModel("unicycle2")->holdControl(u2).has_value());
  Vec di = makeModel("double_integrator")->restState({1, 1, 0}, 0);
  di[3] = 0.2;
  EXPECT_FALSE(makeModel("double_integrator")->holdControl(di).has_value());
  Vec q = makeModel("quadrotor")->restState({1, 1, 1}, 0);
  q[3] = 0.1; // tilted: thrust cannot cancel gravity alone
  EXPECT_FALSE(makeModel("quadrotor")->holdControl(q).has_value());
  q[3] = 0.0;
  q[8] = 0.5; // climbing
  EXPECT_FALSE(makeModel("quadrotor")->holdControl(q).has_value());
}

TEST(Model, RestStateAndPosition) {
  const Eigen::Vector3d p(1.5, -2.0, 3.0);
  for (const auto &name : modelNames()) {
    SCOPED_TRACE(name);
    const ModelPtr m = makeModel(name);
    const Vec x = m->restState(p, 0.7);
    const Eigen::Vector3d q = m->position(x);
    EXPECT_EQ(q.x(), 1.5);
    EXPECT_EQ(q.y(), -2.0);
    EXPECT_EQ(q.z(), m->workspaceDim() == 3 ? 3.0 : 0.0);
    if (m->maxTurnRate() > 0)
      EXPECT_EQ(m->heading(x), 0.7);
  }
}

TEST(Model, WrapAngle) {
  EXPECT_EQ(wrapAngle(0.0), 0.0);
  EXPECT_EQ(wrapAngle(kPi), kPi);
  EXPECT_EQ(wrapAngle(-kPi), kPi); // (-pi, pi]: -pi maps to +pi
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5 + 2 * kPi), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5 - 4 * kPi), -0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(1.5 * kPi), -0.5 * kPi, 1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(-100, 100);
  for (int i = 0; i < 1000; ++i) {
    const double a = any(rng), w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9);
  }
}

TEST(Model, DifferenceWrapsOnlyAngles) {
  const ModelPtr u1 = makeModel("unicycle1");
  Vec a(3), b(3);
  a << 10.0, -7.0, 3.0;
  b << 0.0, 0.0, -3.0;
  const Vec d = u1->difference(a, b);
  EXPECT_EQ(d[0], 10.0);
  EXPECT_EQ(d[1], -7.0);
  EXPECT_NEAR(d[2], 6.0 - 2 * kPi, 1e-12);
  EXPECT_NEAR(u1->distance(a, b), std::sqrt(149.0 + std::pow(6.0 - 2 * kPi, 2)), 1e-12);

  const ModelPtr q = makeModel("quadrotor");
  Vec x = Vec::Zero(12), y = Vec::Zero(12);
  x[2] = 7.0; // z: not an angle
  x[5] = 3.1; // yaw
  y[5] = -3.1;
  x[11] = 7.0; // yaw rate: not an angle
  const Vec e = q->difference(x, y);
  EXPECT_EQ(e[2], 7.0);
  EXPECT_NEAR(e[5], 6.2 - 2 * kPi, 1e-12);
  EXPECT_EQ(e[11], 7.0);

  const ModelPtr di = makeModel("double_integrator");
  Vec p(4), r(4);
  p << 4.0, 0.0, 0.0, 0.0;
  r << -4.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(di->difference(p, r)[0], 8.0);
  EXPECT_TRUE(di->angleIndices().empty());
}

TEST(Model, EulerStepIsExplicit) {
  const ModelPtr m = makeModel("unicycle2");
  Vec x(5), u(2);
  x << 1.0, 2.0, 0.3, 0.4, -0.2;
  u << 0.1, -0.25;
  const Vec y = m->step(x, u, 0.05);
  const Vec expect = x + m->dynamics(x, u) * 0.05;
  EXPECT_EQ(y, expect);
  EXPECT_DOUBLE_EQ(y[0], 1.0 + 0.4 * std::cos(0.3) * 0.05);
  EXPECT_DOUBLE_EQ(y[3], 0.4 + 0.1 * 0.05);
}

TEST(Model, ClampControl) {
  const ModelPtr m = makeModel("quadrotor");
  Vec u(4);
  u << 100.0, -1.0, 0.05, 1.0;
  const Vec c = m->clampControl(u);
  EXPECT_EQ(c[0], m->controlUpper()[0]);
  EXPECT_EQ(c[1], -0.1);
  EXPECT_EQ(c[2], 0.05);
  EXPECT_EQ(c[3], 0.1);
}

} // namespace
} // namespace karc
