#include "box_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace eyesim::detail {

double zonotope_violation(const Mat36& A, const Eigen::Vector3d& r, const Vec6& lo, const Vec6& hi,
                          bool* degenerate) {
  double worst = -1e300;
  int normals = 0;
  const double scale = A.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      Eigen::Vector3d n = A.col(i).cross(A.col(j));
      const double len = n.norm();
      if (len <= 1e-12 * scale * scale) continue;  // parallel generators: no facet
      n /= len;
      ++normals;
      // Support function h(±n) of the zonotope, both signs from one set of dot products: the dot
      // products with −n are exactly the negated ones with n (IEEE negation is exact).
      double p[6];
      for (int k = 0; k < 6; ++k) p[k] = n.dot(A.col(k));
      const double nr = n.dot(r);
      double h_minus = 0, h_plus = 0;
      for (int k = 0; k < 6; ++k) h_minus += std::max(-p[k] * lo[k], -p[k] * hi[k]);
      for (int k = 0; k < 6; ++k) h_plus += std::max(p[k] * lo[k], p[k] * hi[k]);
      worst = std::max(worst, -nr - h_minus);
      worst = std::max(worst, nr - h_plus);
    }
  }
  if (degenerate) *degenerate = normals < 3;
  return worst;
}

namespace {

struct DualPoint {
  Vec6 a;
  Eigen::Vector3d grad;  // A·a − r
  double value;          // dual function d(λ)
};

DualPoint dual_at(const BoxQp& qp, const Eigen::Vector3d& lambda) {
  DualPoint p;
  const Vec6 unclamped = qp.c - (qp.A.transpose() * lambda).cwiseQuotient(qp.w);
  p.a = unclamped.cwiseMax(qp.lo).cwiseMin(qp.hi);
  p.grad = qp.A * p.a - qp.r;
  p.value = 0.5 * (qp.w.array() * (p.a - qp.c).array().square()).sum() + lambda.dot(p.grad);
  return p;
}

}  // namespace

// The zonotope test decides infeasibility exactly, but a dual that converges proves feasibility
// (|A·a − r| <= tol with a in the box puts r within tol of every facet: n·r − h(n) <= −n·(A·a − r)),
// so the test runs only for a dual not yet converged after this many iterations, or not at all:
// the same result as testing first, bit for bit (the iterations are the same either way), without
// the 15 facet normals of the test in the common case (~10 % of a Hess request's CPU).
constexpr int kIterationsBeforeTest = 10;

BoxQpResult solve_box_qp(const BoxQp& qp, double tol, int max_iterations) {
  BoxQpResult res;
  bool degenerate = false, tested = false;
  const auto infeasible = [&] {  // exactly decided
    tested = true;
    const double violation = zonotope_violation(qp.A, qp.r, qp.lo, qp.hi, &degenerate);
    return !degenerate && violation > tol;
  };
  if (max_iterations <= kIterationsBeforeTest && infeasible()) return BoxQpResult{};
  res.feasible = true;
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  DualPoint p = dual_at(qp, lambda);
  for (int it = 0; it < max_iterations; ++it) {
    if (it == kIterationsBeforeTest && !tested && infeasible()) return BoxQpResult{};
    res.iterations = it;
    if (p.grad.norm() <= tol) {
      res.converged = true;
      break;
    }
    // Generalized Hessian of the dual: −Σ_free A_i A_iᵀ / w_i.
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    const Vec6 unclamped = qp.c - (qp.A.transpose() * lambda).cwiseQuotient(qp.w);
    for (int i = 0; i < 6; ++i)
      if (unclamped[i] > qp.lo[i] && unclamped[i] < qp.hi[i]) M += qp.A.col(i) * qp.A.col(i).transpose() / qp.w[i];
    const double reg = 1e-14 * (qp.A.squaredNorm() / qp.w.minCoeff()) + 1e-300;
    Eigen::LDLT<Eigen::Matrix3d> ldlt(M + reg * Eigen::Matrix3d::Identity());
    Eigen::Vector3d step = ldlt.solve(p.grad);
    if (!step.allFinite()) step = p.grad;
    // Backtracking ascent on the concave dual.
    const double slope = p.grad.dot(step);
    double t = 1.0;
    bool moved = false;
    for (int ls = 0; ls < 60; ++ls) {
      const DualPoint trial = dual_at(qp, lambda + t * step);
      if (trial.value >= p.value + 1e-4 * t * slope || trial.grad.norm() < 1e-3 * p.grad.norm()) {
        lambda += t * step;
        p = trial;
        moved = true;
        break;
      }
      t *= 0.5;
    }
    if (!moved) break;
  }
  if (!res.converged && p.grad.norm() <= tol) res.converged = true;
  if (!res.converged && !tested && infeasible()) return BoxQpResult{};
  res.a = p.a;
  res.lambda = lambda;
  res.residual = p.grad.norm();
  if (degenerate && !res.converged) res.feasible = false;
  return res;
}

}  // namespace eyesim::detail
