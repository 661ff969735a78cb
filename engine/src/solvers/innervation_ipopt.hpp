#pragma once
// Ipopt (C++ TNLP interface) for the fixed-pose innervation problem (private to the engine).
#include <string>

#include "box_qp.hpp"

namespace eyesim::detail {

struct IpoptInnervationProblem {
  Mat36 A;            // torque balance A·a + b = 0 [N·m]
  Eigen::Vector3d b;
  Vec6 cap;
  // Objective: Σ w_i (a_i − c_i)² (quadratic) or, if metabolic, Σ k_i·((a_i + ε)^0.6 − ε^0.6).
  bool metabolic = false;
  Vec6 w = Vec6::Ones(), c = Vec6::Zero();
  Vec6 k = Vec6::Zero();
  double epsilon = 1e-6;
  Vec6 start = Vec6::Constant(0.1);
  double tolerance = 1e-10;
};

struct IpoptInnervationResult {
  bool succeeded = false;
  std::string status;  // Ipopt ApplicationReturnStatus name
  Vec6 a = Vec6::Zero();
  double objective = 0;
  int iterations = 0;
};

/// Solves with this thread's IpoptApplication (created once per thread, quiet options,
/// Initialize("") so a stray ./ipopt.opt cannot change them).
IpoptInnervationResult solve_innervation_ipopt(const IpoptInnervationProblem& problem);

}  // namespace eyesim::detail
