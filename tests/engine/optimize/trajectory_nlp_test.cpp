// The optimiser's NLP (trajectory_nlp.hpp): its Jacobian and Hessian against central
// differences, for every model and every kind of row.
#include "karc/engine/optimize/trajectory_nlp.hpp"

#include "karc/model/model.hpp"
#include "worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace karc {
namespace {

using namespace test;

/// eval_jac_g against central differences of eval_g, eval_h against central differences of
/// the Lagrangian gradient, at a random point, with every kind of row present.
void checkDerivatives(const char *modelName, int dim) {
  const Model &m = *makeModel(modelName);
  Environment env = world(dim, 5);
  Obstacle sphere;
  sphere.type = Obstacle::Type::Sphere;
  sphere.center = {2.0, 2.0, dim == 3 ? 2.0 : 0.0};
  sphere.radius = 0.4;
  Obstacle b = box(3.0, 2.5, 0.3, 0.5);
  if (dim == 3)
    b.half.z() = 0.4, b.center.z() = 2.0;
  env.obstacles = {b, sphere};
  Motion other;
  other.radius = 0.2;
  for (int k = 0; k <= 10; ++k) {
    other.times.push_back(0.13 * k);
    other.pos.push_back({1.0 + 0.2 * k, 3.0 - 0.1 * k, dim == 3 ? 1.5 : 0.0});
  }
  const std::vector<Motion> motions = {other};
  detail::NlpSetup s;
  s.model = &m;
  s.steps = 6;
  s.t0 = 0.05;
  s.dtMin = 0.01;
  s.dtMax = 0.1;
  s.beta = 0.7;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  s.start = m.restState({1, 1, dim == 3 ? 1.0 : 0.0}, 0.3);
  s.goal = m.restState({3, 2, dim == 3 ? 2.0 : 0.0}, 1.0);
  s.goalRadius = 0.2;
  s.controlScale = Vec::Ones(m.controlDim());
  for (int j = 0; j < m.controlDim(); ++j)
    s.controlScale[j] = std::max(std::abs(m.controlLower()[j]), std::abs(m.controlUpper()[j]));
  s.stateLower = m.stateLower();
  s.stateUpper = m.stateUpper();
  s.obstacles = &env.obstacles;
  s.motions = &motions;
  // A box footprint: obstacle rows for each disc of its cover (turned by the state's angles).
  if (!m.footprint().isDisc())
    s.discs = m.footprint().cover().parts;
  for (int k = 1; k <= s.steps; ++k) {
    for (int d = -1; d < static_cast<int>(s.discs.size()); ++d) {
      s.obstacleRows.push_back({k, 0, 0.3, d});
      s.obstacleRows.push_back({k, 1, 0.3, d});
    }
    // Keep-out rows for the footprint centre and for each cover disc.
    for (int d = -1; d < static_cast<int>(s.discs.size()); ++d)
      s.clearanceRows.push_back({k, 0, {}, 0.5, 0.8, d});
  }
  for (int d = -1; d < static_cast<int>(s.discs.size()); ++d)
    s.clearanceRows.push_back({s.steps, -1, {2.5, 1.5, dim == 3 ? 1.0 : 0.0}, 0.4, 0.25, d});
  detail::TrajectoryNlp nlp(s, Deadline::never());
  const int n = nlp.numVariables(), ng = nlp.numConstraints();
  std::vector<double> z(static_cast<size_t>(n));
  for (int k = 0; k <= s.steps; ++k)
    for (int i = 0; i < m.stateDim(); ++i)
      z[static_cast<size_t>(nlp.stateIndex(k) + i)] = (i < dim ? 2.2 : 0.0) + (i < dim ? 1.5 : 0.5) * U(rng);
  for (int k = 0; k < s.steps; ++k)
    for (int j = 0; j < m.controlDim(); ++j)
      z[static_cast<size_t>(nlp.controlIndex(k) + j)] = 0.5 + 0.4 * U(rng);
  z.back() = 0.06;
  std::vector<double> lambda(static_cast<size_t>(ng));
  for (auto &l : lambda)
    l = U(rng);
  const double sigma = 0.8;

  Ipopt::Index nn, mm, nnzJ, nnzH;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(nn, mm, nnzJ, nnzH, style);
  std::vector<Ipopt::Index> jr(static_cast<size_t>(nnzJ)), jc(static_cast<size_t>(nnzJ));
  std::vector<Ipopt::Index> hr(static_cast<size_t>(nnzH)), hc(static_cast<size_t>(nnzH));
  nlp.eval_jac_g(n, z.data(), true, ng, nnzJ, jr.data(), jc.data(), nullptr);
  nlp.eval_h(n, z.data(), true, sigma, ng, lambda.data(), true, nnzH, hr.data(), hc.data(), nullptr);
  auto jacobian = [&](const std::vector<double> &x) {
    std::vector<double> v(static_cast<size_t>(nnzJ));
    nlp.eval_jac_g(n, x.data(), true, ng, nnzJ, nullptr, nullptr, v.data());
    Mat J = Mat::Zero(ng, n);
    for (size_t e = 0; e < v.size(); ++e)
      J(jr[e], jc[e]) += v[e];
    return J;
  };
  auto lagrangianGradient = [&](const std::vector<double> &x) {
    Vec g(n);
    nlp.eval_grad_f(n, x.data(), true, g.data());
    return Vec(sigma * g + jacobian(x).transpose() * Eigen::Map<const Vec>(lambda.data(), ng));
  };
  const Mat J = jacobian(z);
  std::vector<double> hv(static_cast<size_t>(nnzH));
  nlp.eval_h(n, z.data(), true, sigma, ng, lambda.data(), true, nnzH, nullptr, nullptr, hv.data());
  Mat H = Mat::Zero(n, n);
  for (size_t e = 0; e < hv.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);
    H(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e])
      H(hc[e], hr[e]) += hv[e];
  }
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(z[static_cast<size_t>(j)]));
    std::vector<double> zp = z, zm = z;
    zp[static_cast<size_t>(j)] += h;
    zm[static_cast<size_t>(j)] -= h;
    Vec gp(ng), gm(ng);
    nlp.eval_g(n, zp.data(), true, ng, gp.data());
    nlp.eval_g(n, zm.data(), true, ng, gm.data());
    const Vec fdJ = (gp - gm) / (2 * h);
    const Vec fdH = (lagrangianGradient(zp) - lagrangianGradient(zm)) / (2 * h);
    for (int i = 0; i < ng; ++i)
      ASSERT_NEAR(J(i, j), fdJ[i], 1e-5 * std::max(1.0, std::abs(fdJ[i]))) << "jacobian row " << i << " col " << j;
    for (int i = 0; i < n; ++i)
      ASSERT_NEAR(H(i, j), fdH[i], 2e-4 * std::max(1.0, std::abs(fdH[i]))) << "hessian " << i << ", " << j;
  }
}

TEST(OptimizerNlp, DerivativesUnicycle1) { checkDerivatives("unicycle1", 2); }
TEST(OptimizerNlp, DerivativesUnicycle2) { checkDerivatives("unicycle2", 2); }
TEST(OptimizerNlp, DerivativesDoubleIntegrator) { checkDerivatives("double_integrator", 2); }
TEST(OptimizerNlp, DerivativesQuadrotor) { checkDerivatives("quadrotor", 3); }
TEST(OptimizerNlp, DerivativesBoxUnicycle) { checkDerivatives("unicycle_first_order_0", 2); }
TEST(OptimizerNlp, DerivativesCarWithTrailer) { checkDerivatives("car_first_order_with_1_trailers_0", 2); }

} // namespace
} // namespace karc
