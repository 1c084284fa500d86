// Box footprints in the checker: dynobench's unicycle boxes and the car with its trailer,
// tested both ways (a valid motion passes, a touching one is caught), including contacts
// that only rotation makes and corners that graze an obstacle between two clear knots.
#include "karc/check/checker.hpp"
#include "karc/geometry/footprint.hpp"
#include "karc/io/error.hpp"
#include "karc/io/instance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace karc {
namespace {

constexpr double kPi = std::numbers::pi;

Instance parse(const std::string &robots, const std::string &obstacles = "[]") {
  return parseInstance(
      "environment:\n  min: [-2, -2]\n  max: [4, 4]\n  obstacles: " + obstacles + "\nrobots:\n" + robots, "box.yaml");
}

/// Turn a first-order unicycle in place at rate w for `steps` steps.
Trajectory turn(const Model &m, const Vec &x0, double w, int steps) {
  Trajectory t;
  t.states = {x0};
  Vec u(2);
  u << 0.0, w;
  for (int k = 0; k < steps; ++k)
    t.push(m, u, kMaxStepDuration);
  return t;
}

Trajectory stay(const Vec &x) {
  Trajectory t;
  t.states = {x};
  return t;
}

std::vector<std::string> kinds(const CheckReport &r) {
  std::vector<std::string> k;
  for (const auto &v : r.violations)
    k.push_back(kindName(v.kind));
  return k;
}

TEST(FootprintCheck, SeparationOfBoxes) {
  const FootprintPart a = FootprintPart::box({0.25, 0.125}, 2, {0, 0});
  const PartPose at0{{0, 0, 0}, 0.0};
  // Side by side, 0.05 m apart; then overlapping by 0.05 m.
  EXPECT_NEAR(separation(a, at0, a, PartPose{{0, 0.3, 0}, 0.0}), 0.05, 1e-12);
  EXPECT_NEAR(separation(a, at0, a, PartPose{{0, 0.2, 0}, 0.0}), -0.05, 1e-12);
  // Face to face with a quarter-turned box.
  EXPECT_NEAR(separation(a, at0, a, PartPose{{0.6, 0, 0}, kPi / 2}), 0.6 - 0.25 - 0.125, 1e-12);
  Obstacle o;
  o.center = {1, 1, 0};
  o.half = {0.25, 0.25, 0};
  const double d = std::hypot(0.75 - 0.25, 0.75 - 0.125);
  EXPECT_NEAR(separation(a, at0, o), d, 1e-12);
  const FootprintPart disc = FootprintPart::disc(0.1);
  EXPECT_NEAR(separation(disc, PartPose{{0.45, 0, 0}, 0}, a, at0), 0.1, 1e-12);
}

/// Every robot (unicycles) driving straight ahead at 0.5 m/s for `steps` steps.
Solution drive(const Instance &inst, int steps) {
  Solution s;
  for (const auto &r : inst.robots) {
    Trajectory t;
    t.states = {r.start};
    Vec u(2);
    u << 0.5, 0.0;
    for (int k = 0; k < steps; ++k)
      t.push(*r.model, u, kMaxStepDuration);
    s.result.push_back(t);
  }
  s.updateCost();
  return s;
}

TEST(FootprintCheck, BoxUnicyclesCloserThanTheirDiscsLoadAndPass) {
  // 0.3 m apart side by side: two 0.28 m discs would overlap, the 0.25 m wide boxes do not.
  const Instance inst = parse("  - {type: unicycle_first_order_0, start: [0, 0, 0], goal: [1, 0, 0]}\n"
                              "  - {type: unicycle_first_order_0, start: [0, 0.3, 0], goal: [1, 0.3, 0]}\n");
  const Solution s = drive(inst, 20);
  const CheckReport rep = checkSolution(inst, s);
  EXPECT_TRUE(rep.valid()) << (rep.valid() ? "" : describe(rep.violations[0]));
}

/// Turn in place by `steps` steps at rate w, then back by as many.
Trajectory turnAndBack(const Model &m, const Vec &x0, double w, int steps) {
  Trajectory t = turn(m, x0, w, steps);
  Vec u(2);
  u << 0.0, -w;
  for (int k = 0; k < steps; ++k)
    t.push(m, u, kMaxStepDuration);
  return t;
}

TEST(FootprintCheck, RotationAloneMakesContact) {
  // Centres 0.3 m apart on x, both across the line (heading pi/2): a 0.05 m gap. Robot 0
  // turns in place towards heading 0 and back, which swings its 0.25 m half-length
  // towards robot 1; its centre never moves. Turning 0.1 rad keeps it clear, 0.3 rad not.
  const Instance inst = parse("  - {type: unicycle_first_order_0, start: [0, 0, 1.5707963267948966], goal: [0, 0, "
                              "1.5707963267948966]}\n"
                              "  - {type: unicycle_first_order_0, start: [0.3, 0, 1.5707963267948966], goal: [0.3, "
                              "0, 1.5707963267948966]}\n");
  const Model &m = *inst.robots[0].model;
  Solution ok;
  ok.result = {turnAndBack(m, inst.robots[0].start, -0.5, 2), stay(inst.robots[1].start)};
  ok.updateCost();
  EXPECT_TRUE(checkSolution(inst, ok).valid());
  Solution bad;
  bad.result = {turnAndBack(m, inst.robots[0].start, -0.5, 6), stay(inst.robots[1].start)};
  bad.updateCost();
  const CheckReport rep = checkSolution(inst, bad);
  ASSERT_EQ(kinds(rep), std::vector<std::string>{"collision"});
  EXPECT_EQ(rep.violations[0].robot, 0);
  EXPECT_EQ(rep.violations[0].other, 1);
  // First contact when 0.25 sin(d) + 0.125 cos(d) = 0.175 (d: turned from pi/2).
  const double d = std::asin(0.175 / std::hypot(0.25, 0.125)) - std::atan2(0.125, 0.25);
  EXPECT_NEAR(rep.violations[0].time, d / 0.5, 1e-4);
}

TEST(FootprintCheck, CornerGrazingAnObstacleBetweenClearKnots) {
  // One turning step from -0.025 to +0.025 rad: the box corner (0.25, 0.125) passes through
  // (0.2499, 0.12495), the corner of an obstacle, only around heading 0, while at both
  // knots the box is clear of it.
  const std::string robot = "  - {type: unicycle_first_order_0, start: [0, 0, -0.025], goal: [0, 0, 0.025]}\n";
  const Instance grazed = parse(robot, "[{type: box, center: [0.37495, 0.312475], size: [0.2501, 0.37505]}]");
  const Model &m = *grazed.robots[0].model;
  const Trajectory t = turn(m, grazed.robots[0].start, 0.5, 1);
  const PlacedFootprint at0 = place(grazed.robots[0].footprint, m, t.states[0]);
  const PlacedFootprint at1 = place(grazed.robots[0].footprint, m, t.states[1]);
  ASSERT_GT(at0.separation(grazed.env.obstacles[0]), 0.0);
  ASSERT_GT(at1.separation(grazed.env.obstacles[0]), 0.0);
  Solution s;
  s.result = {t};
  s.updateCost();
  const CheckReport rep = checkSolution(grazed, s);
  ASSERT_EQ(kinds(rep), std::vector<std::string>{"obstacle"});
  EXPECT_EQ(rep.violations[0].step, 0);
  // Moved 1 mm outwards, the obstacle is clear of the whole sweep.
  const Instance clear = parse(robot, "[{type: box, center: [0.37595, 0.313475], size: [0.2501, 0.37505]}]");
  EXPECT_TRUE(checkSolution(clear, s).valid());
}

TEST(FootprintCheck, TrailerIsHitchedBehindTheCar) {
  // Straight: the trailer's box spans x in [-0.65, -0.35] behind a car at the origin; an
  // obstacle there is hit by the trailer, not by the car.
  const std::string car = "  - {type: car_first_order_with_1_trailers_0, start: [1, 1, 0, 0], goal: [1, 1, 0, 0]}\n";
  EXPECT_NO_THROW(parse(car, "[{type: box, center: [0.5, 1.5], size: [0.2, 0.2]}]"));
  try {
    parse(car, "[{type: box, center: [0.5, 1], size: [0.2, 0.2]}]");
    FAIL() << "the trailer overlaps the obstacle";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("0.5 x 0.25 box + 0.3 x 0.25 box"), std::string::npos) << e.what();
  }
}

TEST(FootprintCheck, TrailerCannotFoldIntoItsCar) {
  // dynobench checks every pair of parts, a car against its own trailer too; its hitch
  // bound |theta0 - theta1| <= pi/4 keeps them apart, so karc checks the bound.
  const ModelPtr m = makeModel("car_first_order_with_1_trailers_0");
  const Footprint &f = m->footprint();
  for (double gap = -kPi / 4; gap <= kPi / 4; gap += kPi / 400) {
    Vec x(4);
    x << 0, 0, 0.3, 0.3 - gap;
    const PlacedFootprint p = place(f, *m, x);
    EXPECT_GT(separation(f.parts[0], p.poses[0], f.parts[1], p.poses[1]), 0.0) << gap;
  }
  const Instance inst = parse("  - {type: car_first_order_with_1_trailers_0, start: [1, 1, 0, 0], goal: [1, 1, 0, "
                              "0]}\n");
  // Steering hard left while reversing folds the trailer beyond the bound.
  Trajectory t;
  t.states = {inst.robots[0].start};
  Vec u(2);
  u << -0.1, kPi / 3;
  for (int k = 0; k < 20; ++k)
    t.push(*m, u, kMaxStepDuration);
  ASSERT_GT(std::abs(wrapAngle(t.states.back()[2] - t.states.back()[3])), kPi / 4);
  Solution s;
  s.result = {t};
  s.updateCost();
  bool folded = false;
  for (const auto &v : checkSolution(inst, s).violations)
    folded |= v.kind == ViolationKind::State && v.message.find("differ by") != std::string::npos;
  EXPECT_TRUE(folded);
  EXPECT_THROW(parse("  - {type: car_first_order_with_1_trailers_0, start: [1, 1, 0, 1], goal: [1, 1, 0, 0]}\n"),
               InputError);
}

TEST(FootprintCheck, CrossingBoxesCollideAndTheRadiusOverrideIsADisc) {
  // Two boxes driving through the same point: caught mid-way (no knot needed to overlap).
  const Instance inst = parse("  - {type: unicycle_first_order_0, start: [0, 0, 0], goal: [2, 0, 0]}\n"
                              "  - {type: unicycle_first_order_0, start: [1, -1, 1.5707963267948966], goal: [1, 1, "
                              "1.5707963267948966]}\n");
  const Solution s = drive(inst, 40);
  EXPECT_EQ(kinds(checkSolution(inst, s)), std::vector<std::string>{"collision"});
  const Instance discs = parse("  - {type: unicycle_first_order_0, start: [0, 0, 0], goal: [1, 0, 0], radius: 0.1}\n");
  EXPECT_TRUE(discs.robots[0].footprint.isDisc());
  EXPECT_EQ(discs.robots[0].radius, 0.1);
}

/// The planners keep a box's cover discs clear (Footprint::cover): every point of every part
/// lies in a cover disc at any pose, and each disc is much smaller than the covering disc.
TEST(FootprintCheck, FirstContactIsBoundedAndConservative) {
  // A gap of 1 mm over a 10 km sweep would take 10^7 evaluations to prove: the bound stops
  // it early and counts the step as a possible contact, as does a gap that is not a number.
  int calls = 0;
  const auto grazing = [&](double) {
    ++calls;
    return 1e-3;
  };
  const double at = firstContact(grazing, 0.0, 1.0, 1e4, kFootprintTolerance);
  EXPECT_GE(at, 0.0); // the start of the first stretch not proven clear
  EXPECT_LT(at, 1.0);
  EXPECT_LE(calls, kMaxContactEvaluations + 1);
  EXPECT_EQ(firstContact([](double) { return std::nan(""); }, 2.0, 3.0, 1.0, kFootprintTolerance), 2.0);
  EXPECT_EQ(
      firstContact([](double) { return 1.0; }, 0.0, 1.0, std::numeric_limits<double>::infinity(), kFootprintTolerance),
      0.0);
  // A real step stays exact: clear when the gap exceeds the reach, the contact found otherwise.
  EXPECT_EQ(firstContact([](double) { return 0.5; }, 0.0, 1.0, 0.5, kFootprintTolerance), -1.0);
  EXPECT_NEAR(firstContact([](double t) { return 0.5 - t; }, 0.0, 1.0, 1.0, kFootprintTolerance), 0.5, 1e-5);
}

TEST(Footprint, CoverDiscsContainEveryPartAtAnyPose) {
  for (const char *name : {"unicycle_first_order_0", "car_first_order_with_1_trailers_0"}) {
    const ModelPtr m = makeModel(name);
    const Footprint &f = m->footprint();
    const Footprint c = f.cover();
    EXPECT_LT(c.coverRadius(), 0.6 * f.coveringRadius()) << name;
    for (double a0 : {0.0, 0.7, -2.0})
      for (double a1 : {0.0, 0.5, -0.6}) {
        Vec x = m->restState({1.0, 2.0, 0.0}, a0);
        if (x.size() == 4)
          x[3] = a0 + a1;
        const PlacedFootprint pf = place(f, *m, x), pc = place(c, *m, x);
        for (size_t i = 0; i < f.parts.size(); ++i) {
          const FootprintPart &part = f.parts[i];
          const double ca = std::cos(pf.poses[i].angle), sa = std::sin(pf.poses[i].angle);
          for (double u = -1.0; u <= 1.0; u += 0.125)
            for (double v = -1.0; v <= 1.0; v += 0.25) {
              const Eigen::Vector2d local(u * part.half.x(), v * part.half.y());
              const Eigen::Vector2d p = pf.poses[i].centre.head<2>() + Eigen::Vector2d(ca * local.x() - sa * local.y(),
                                                                                       sa * local.x() + ca * local.y());
              bool inside = false;
              for (size_t j = 0; j < c.parts.size() && !inside; ++j)
                inside = (pc.poses[j].centre.head<2>() - p).norm() <= c.parts[j].radius + 1e-12;
              EXPECT_TRUE(inside) << name << " part " << i << " point " << u << "," << v;
            }
        }
      }
  }
  const Footprint disc = Footprint::disc(0.3);
  EXPECT_EQ(disc.cover().parts.size(), 1u);
  EXPECT_DOUBLE_EQ(disc.coverRadius(), 0.3);
}

TEST(Footprint, DiscOfRadiusIsNoPartsOrOneCentredDisc) {
  EXPECT_TRUE(Footprint{}.isDiscOfRadius());
  EXPECT_TRUE(Footprint::disc(0.3).isDiscOfRadius());
  Footprint offCentre = Footprint::disc(0.3);
  offCentre.parts[0].offset = Eigen::Vector2d(0.1, 0.0);
  EXPECT_FALSE(offCentre.isDiscOfRadius());
  const Footprint box = Footprint::box(0.5, 0.25, 2);
  EXPECT_FALSE(box.isDiscOfRadius());
  EXPECT_DOUBLE_EQ(passRadius(Footprint{}, 0.4), 0.4);
  EXPECT_DOUBLE_EQ(passRadius(box, 0.6), box.coverRadius());
  const RobotQuery q{nullptr, 0.4, {}, {}, 0.2, {}};
  EXPECT_TRUE(q.shape().isDisc());
  EXPECT_DOUBLE_EQ(q.shape().parts[0].radius, 0.4);
}

} // namespace
} // namespace karc
