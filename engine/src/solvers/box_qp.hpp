#pragma once
// The fixed-pose innervation QP with box bounds, solved exactly (private to the engine):
//     minimise ½ Σ w_i (a_i − c_i)²   s.t.  A·a = r,  lo <= a <= hi,
// with 3 equality constraints and 6 variables. Feasibility is decided first, exactly: the set
// {A·a : lo <= a <= hi} is a zonotope in R³ whose facet normals are the cross products of pairs of
// columns of A; r is inside iff n·r <= h(n) for every such normal n (h = support function).
// The QP is then solved by semismooth Newton on its concave dual (a(λ) = clamp(c − W⁻¹Aᵀλ)),
// which is exact once the active set is found (2–8 steps).
#include <Eigen/Core>

namespace eyesim::detail {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

struct BoxQp {
  Mat36 A;
  Eigen::Vector3d r;
  Vec6 w, c, lo, hi;
};

struct BoxQpResult {
  bool feasible = false;
  bool converged = false;
  Vec6 a = Vec6::Zero();
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  double residual = 0;  // |A·a − r|
  int iterations = 0;
};

/// Largest violation max_n (n·r − h(n))/|n| of the zonotope facet inequalities [units of r];
/// <= 0 inside. `degenerate` is set if A has rank < 3 (the test is then not decisive).
double zonotope_violation(const Mat36& A, const Eigen::Vector3d& r, const Vec6& lo, const Vec6& hi,
                          bool* degenerate = nullptr);

/// Solves the QP; `tol` is on |A·a − r|. If r is outside the zonotope (by more than tol) returns
/// feasible = false without iterating.
BoxQpResult solve_box_qp(const BoxQp& qp, double tol, int max_iterations = 100);

}  // namespace eyesim::detail
