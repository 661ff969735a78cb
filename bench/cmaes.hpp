#pragma once
// A small (μ/μ_w, λ)-CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016), written
// for the baseline benchmark only: the OpenEyeSim paper found innervations with CMA-ES.
#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace eyesim::bench {

struct CmaEsResult {
  Eigen::VectorXd best;
  double best_value = 0;
  int evaluations = 0;
  bool accepted = false;
};

/// Minimises f from mean x0 with step size sigma0 until f(best) <= accept or max_evaluations.
inline CmaEsResult cma_es(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                          double sigma0, double accept, int max_evaluations, unsigned seed) {
  const int n = static_cast<int>(x0.size());
  const int lambda = 4 + static_cast<int>(std::floor(3 * std::log(n)));
  const int mu = lambda / 2;
  Eigen::VectorXd w(mu);
  for (int i = 0; i < mu; ++i) w[i] = std::log(mu + 0.5) - std::log(i + 1.0);
  w /= w.sum();
  const double mu_eff = 1.0 / w.squaredNorm();
  const double c_sigma = (mu_eff + 2) / (n + mu_eff + 5);
  const double d_sigma = 1 + 2 * std::max(0.0, std::sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma;
  const double c_c = (4 + mu_eff / n) / (n + 4 + 2 * mu_eff / n);
  const double c_1 = 2 / ((n + 1.3) * (n + 1.3) + mu_eff);
  const double c_mu = std::min(1 - c_1, 2 * (mu_eff - 2 + 1 / mu_eff) / ((n + 2) * (n + 2) + mu_eff));
  const double chi_n = std::sqrt(n) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));

  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Eigen::VectorXd mean = x0, p_sigma = Eigen::VectorXd::Zero(n), p_c = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n), B = C, D = C;
  double sigma = sigma0;
  CmaEsResult res;
  res.best = x0;
  res.best_value = f(x0);
  res.evaluations = 1;
  std::vector<Eigen::VectorXd> xs(lambda), zs(lambda);
  std::vector<std::pair<double, int>> ranked(lambda);
  while (res.evaluations < max_evaluations && res.best_value > accept) {
    for (int k = 0; k < lambda; ++k) {
      zs[k].resize(n);
      for (int i = 0; i < n; ++i) zs[k][i] = normal(rng);
      xs[k] = mean + sigma * (B * D * zs[k]);
      ranked[k] = {f(xs[k]), k};
      ++res.evaluations;
      if (ranked[k].first < res.best_value) {
        res.best_value = ranked[k].first;
        res.best = xs[k];
      }
    }
    std::sort(ranked.begin(), ranked.end());
    const Eigen::VectorXd old_mean = mean;
    mean.setZero();
    for (int i = 0; i < mu; ++i) mean += w[i] * xs[ranked[i].second];
    const Eigen::VectorXd y = (mean - old_mean) / sigma;
    const Eigen::MatrixXd C_inv_sqrt = B * D.diagonal().cwiseInverse().asDiagonal() * B.transpose();
    p_sigma = (1 - c_sigma) * p_sigma + std::sqrt(c_sigma * (2 - c_sigma) * mu_eff) * (C_inv_sqrt * y);
    const bool h_sigma = p_sigma.norm() / std::sqrt(1 - std::pow(1 - c_sigma, 2.0 * res.evaluations / lambda)) <
                         (1.4 + 2.0 / (n + 1)) * chi_n;
    p_c = (1 - c_c) * p_c + (h_sigma ? std::sqrt(c_c * (2 - c_c) * mu_eff) : 0.0) * y;
    Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < mu; ++i) {
      const Eigen::VectorXd d = (xs[ranked[i].second] - old_mean) / sigma;
      rank_mu += w[i] * d * d.transpose();
    }
    C = (1 - c_1 - c_mu) * C + c_1 * (p_c * p_c.transpose() + (h_sigma ? 0.0 : c_c * (2 - c_c)) * C) + c_mu * rank_mu;
    sigma *= std::exp((c_sigma / d_sigma) * (p_sigma.norm() / chi_n - 1));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig((C + C.transpose()) / 2);
    B = eig.eigenvectors();
    D = eig.eigenvalues().cwiseMax(1e-20).cwiseSqrt().asDiagonal();
  }
  res.accepted = res.best_value <= accept;
  return res;
}

}  // namespace eyesim::bench
