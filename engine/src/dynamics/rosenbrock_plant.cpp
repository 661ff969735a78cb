#include "rosenbrock_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/LU>

#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"

namespace eyesim::detail {
namespace {

// q (3), ω (3), a (6), and with an elastic tendon the six fibre lengths l_M [m] (kN + 6). Sizes are
// dynamic with a fixed maximum: no allocation.
constexpr int kN = 12, kMaxN = 18;
using StateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxN, 1>;
using StateMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxN, kMaxN>;

const double kGamma = 1.0 + 1.0 / std::sqrt(2.0);  // ROS2's γ (L-stable)

// Error weights: a component's local error counts against accuracy·(scale + |x|). The scales
// (0.03 rad ≈ 1.7° of pose, 3 rad/s ≈ 170 °/s of angular speed, 1 of activation) were chosen by
// measurement against a tight Simbody reference (docs/model.md §Dynamics): looser pose and speed
// scales let the slow post-saccadic drift accumulate 0.02–0.03° with 5 ms steps.
// A fibre length's scale is a tenth of its tendon's stretch at F_max (strain_at_one_norm_force·l_ts,
// e.g. 0.049·5 mm): the tendon turns a fibre-length error into a force error, so its stiffness sets
// the tolerance (EyeState::scale).
constexpr double kScale[kN] = {0.03, 0.03, 0.03, 3, 3, 3, 1, 1, 1, 1, 1, 1};

// The q and ω columns of the Jacobian are finite differences, reused (ROS2 keeps its order with
// any W) until the state has moved this far from where they were taken, a step is rejected, or
// kMaxJacobianAge steps have used them. The activation columns are exact and renewed every step.
// Measured on the 10° pulse–step: refreshing every few steps or only after rejections gives the
// same accuracy (the stiff part, the viscous ω–ω block, changes little), so refreshes are rare.
constexpr double kJacobianPoseDrift = 0.1;        // [rad]
constexpr double kJacobianSpeedDrift = 10.0;      // [rad/s]
constexpr double kJacobianActivationDrift = 0.5;
constexpr int kMaxJacobianAge = 1000;
// With an elastic tendon the stiff fibre-length block changes with the state: a fresher Jacobian halves
// the steps (measured: 1826 -> 795 on a 10° saccade) at the same cost.
constexpr int kElasticJacobianAge = 10;

// Excitation jumps (pulse onsets, gaze steps) are located on u alone, which is cheap, so that no
// step straddles one: a change of more than kJumpSize across a step is bisected down to kJumpWidth;
// if it is still there, it is a jump and the step ends just before it.
constexpr double kJumpSize = 0.05;
constexpr double kJumpWidth = 1e-10;  // [s]

constexpr double kMinStep = 1e-9;      // [s]: below this the integration is declared failed
constexpr double kFirstStep = 1e-4;    // [s]

}  // namespace

struct RosenbrockPlant::EyeState {
  int index = 0;
  const EyeModel* eye = nullptr;
  int n = kN;            // state size: kN, or kMaxN with an elastic tendon
  bool elastic = false;
  std::array<double, kMaxN> scale{};  // error scales (kScale, then the fibre lengths')
  double inertia = 0;  // 2/5·m·r² [kg·m²]
  double t = 0, h = kFirstStep;
  StateVec x, f;           // state and ẋ at t
  PlantTorque torque;      // at (t, x)
  MuscleActivations u{};   // excitation at t
  double t_prev = 0;       // the last step: from (t_prev, x_prev, f_prev)
  StateVec x_prev, f_prev;
  StateMat J;
  StateVec x_J;
  bool jacobian_valid = false;
  int jacobian_age = 0;
  int steps = 0, jacobians = 0;
};

namespace {
double max_difference(const MuscleActivations& a, const MuscleActivations& b) {
  double d = 0;
  for (int k = 0; k < kNumMuscles; ++k) d = std::max(d, std::abs(a.values[k] - b.values[k]));
  return d;
}
}  // namespace

// The step to take from s.t given the controller's s.h: shortened to end just before the first
// excitation jump in (t, t + h], or, if the jump is within kJumpWidth of t, to just after it.
double RosenbrockPlant::step_size(const EyeState& s) const {
  if (setup_.frozen_activations) return s.h;
  MuscleActivations u_end;
  setup_.excitation(s.t + s.h, s.index, u_end);
  if (max_difference(u_end, s.u) <= kJumpSize) return s.h;
  double lo = s.t, hi = s.t + s.h;
  MuscleActivations u_lo = s.u, u_mid;
  while (hi - lo > kJumpWidth) {
    const double mid = 0.5 * (lo + hi);
    setup_.excitation(mid, s.index, u_mid);
    if (max_difference(u_mid, u_lo) > 0.5 * kJumpSize) {
      hi = mid;
    } else {
      lo = mid;
      u_lo = u_mid;
    }
  }
  MuscleActivations u_hi;
  setup_.excitation(hi, s.index, u_hi);
  if (max_difference(u_hi, u_lo) <= 0.5 * kJumpSize) return s.h;  // a fast but continuous change
  return lo - s.t > kJumpWidth ? lo - s.t : hi - s.t;
}

RosenbrockPlant::RosenbrockPlant(RosenbrockSetup setup) : setup_(std::move(setup)) {
  eyes_.resize(setup_.eyes.size());
  for (std::size_t e = 0; e < eyes_.size(); ++e) {
    EyeState& s = eyes_[e];
    s.index = static_cast<int>(e);
    s.eye = setup_.eyes[e];
    s.inertia = 0.4 * s.eye->globe_mass * s.eye->globe_radius * s.eye->globe_radius;
    s.elastic = has_elastic_tendon(*s.eye);
    s.n = s.elastic ? kMaxN : kN;
    s.x = s.f = s.x_prev = s.f_prev = s.x_J = StateVec::Zero(s.n);
    s.J = StateMat::Zero(s.n, s.n);
    for (int i = 0; i < kN; ++i) s.scale[i] = kScale[i];
    for (int k = 0; k < kNumMuscles; ++k) {
      const MuscleParameters& mp = s.eye->muscles.values[k];
      s.scale[kN + k] = 0.1 * mp.tendon_force_length.strain_at_one_norm_force * mp.tendon_slack_length;
    }
    const FickAngles& q = setup_.q_start[e];
    if (s.elastic) {  // fibres at rest at the start pose
      PerMuscle<MusclePath> paths;
      compute_muscle_paths(*s.eye, q, false, paths);
      for (int k = 0; k < kNumMuscles; ++k)
        s.x[kN + k] = compute_static_fiber_length(s.eye->muscles.values[k], paths.values[k].length,
                                                  setup_.a_start[e].values[k]);
    }
    s.x[0] = q.h;
    s.x[1] = q.v;
    s.x[2] = q.t;
    for (int k = 0; k < kNumMuscles; ++k) s.x[6 + k] = setup_.a_start[e].values[k];
    evaluate(s, 0.0, s.x.data(), s.f.data(), &s.torque, &s.u);
    s.x_prev = s.x;
    s.f_prev = s.f;
  }
}

RosenbrockPlant::~RosenbrockPlant() = default;

void RosenbrockPlant::evaluate(const EyeState& s, double t, const double* x, double* f, PlantTorque* pt,
                               MuscleActivations* u_out) const {
  const EyeModel& eye = *s.eye;
  const FickAngles q{x[0], x[1], x[2]};
  const Vec3 w(x[3], x[4], x[5]);
  MuscleActivations u;
  setup_.excitation(t, s.index, u);
  if (u_out) *u_out = u;
  MuscleActivations a;
  for (int k = 0; k < kNumMuscles; ++k) a.values[k] = setup_.prescribed_activations ? u.values[k] : x[6 + k];
  PlantTorque local;
  PlantTorque& torque = pt ? *pt : local;
  PerMuscle<double> fiber_length;
  if (s.elastic)
    for (int k = 0; k < kNumMuscles; ++k) fiber_length.values[k] = x[kN + k];
  torque = compute_plant_torque(eye, q, w, a, s.elastic ? &fiber_length : nullptr, setup_.damped);
  const Vec3 wdot = torque.torque_O / s.inertia;
  for (int i = 0; i < 3; ++i) {
    f[i] = torque.qdot[i];
    f[3 + i] = wdot[i];
  }
  for (int k = 0; k < kNumMuscles; ++k)
    f[6 + k] = setup_.frozen_activations || setup_.prescribed_activations
                   ? 0.0
                   : compute_activation_rate(eye, static_cast<Muscle>(k), u.values[k], a.values[k]);
  if (s.elastic)
    for (int k = 0; k < kNumMuscles; ++k)
      f[kN + k] = eye.muscles.values[k].rigid_tendon ? 0.0 : torque.fiber_velocity.values[k];
}

// Forward differences in q and ω (the activation rows do not depend on them: zero by construction),
// and with an elastic tendon also in the activations and fibre lengths (the fibre velocity's
// dependence on them has no closed form here).
void RosenbrockPlant::refresh_jacobian(EyeState& s) {
  for (int j = 0; j < s.n; ++j) {
    if (j >= 6 && j < kN && !s.elastic) continue;
    StateVec xp = s.x;
    const double dx = (j >= kN ? 1e-5 * s.scale[j] : 1e-7 * std::max(s.scale[j], std::abs(s.x[j])));
    xp[j] += dx;
    StateVec fp(s.n);
    evaluate(s, s.t, xp.data(), fp.data(), nullptr, nullptr);
    s.J.col(j) = (fp - s.f) / dx;
  }
  s.x_J = s.x;
  s.jacobian_valid = true;
  s.jacobian_age = 0;
  ++s.jacobians;
}

// ∂ω̇/∂a_m = (∂T_m/∂a)·m_m/I and ∂ȧ_m/∂a_m, from the evaluation at the current state.
void RosenbrockPlant::update_activation_columns(EyeState& s) {
  if (setup_.prescribed_activations) {  // the a entries of the state are not used
    s.J.middleCols(6, 6).setZero();
    return;
  }
  s.J.block(0, 6, kN, 6).setZero();  // rows of q, ω, a; a fibre-length row keeps its difference
  for (Muscle m : kAllMuscles) {
    const int k = static_cast<int>(m);
    s.J.block<3, 1>(3, 6 + k) = s.torque.dtension_dactivation[m] * s.torque.moment_arm_O[m] / s.inertia;
    s.J(6 + k, 6 + k) =
        setup_.frozen_activations ? 0.0 : compute_activation_rate_derivative(*s.eye, m, s.u[m], s.x[6 + k]);
  }
}

// One attempted step of eye s; returns true if accepted.
bool RosenbrockPlant::step(EyeState& s) {
  const bool stale = !s.jacobian_valid || s.jacobian_age >= (s.elastic ? kElasticJacobianAge : kMaxJacobianAge) ||
                     (s.x.head<3>() - s.x_J.head<3>()).cwiseAbs().maxCoeff() > kJacobianPoseDrift ||
                     (s.x.segment<3>(3) - s.x_J.segment<3>(3)).cwiseAbs().maxCoeff() > kJacobianSpeedDrift ||
                     (s.x.segment<6>(6) - s.x_J.segment<6>(6)).cwiseAbs().maxCoeff() > kJacobianActivationDrift;
  if (stale) refresh_jacobian(s);
  update_activation_columns(s);
  const double h = step_size(s);
  const bool crosses_jump = h < s.h && h <= 2 * kJumpWidth;
  const Eigen::PartialPivLU<StateMat> W(StateMat::Identity(s.n, s.n) - kGamma * h * s.J);
  const StateVec k1 = W.solve(s.f);
  const StateVec x1 = s.x + h * k1;
  StateVec f1(s.n);
  evaluate(s, s.t + h, x1.data(), f1.data(), nullptr, nullptr);
  const StateVec k2 = W.solve(f1 - 2.0 * k1);
  const StateVec x_new = s.x + 1.5 * h * k1 + 0.5 * h * k2;
  const StateVec est = 0.5 * h * (k1 + k2);  // x_new − (x + h·k₁), the first-order solution
  double err = 0;
  for (int i = 0; i < s.n; ++i)
    err = std::max(err, std::abs(est[i]) / (setup_.accuracy * (s.scale[i] + (i < kN ? std::abs(s.x[i]) : 0.0))));
  if (!std::isfinite(err)) err = 1e10;
  // Step-size rule for an O(h²) estimate of the local error.
  const double factor = std::clamp(0.9 / std::sqrt(std::max(err, 1e-10)), 0.2, 4.0);
  // The step across a located jump (≤ 2·kJumpWidth = 2e-10 s) is taken whatever its estimate says:
  // its error is bounded by h·|Δẋ| (~1e-8 in activation) and no smaller step would remove it; at
  // tight accuracies refusing it would shrink the step below kMinStep and stop the run.
  if (err > 1.0 && !crosses_jump) {
    s.h = h * factor;
    if (s.jacobian_age > 0) s.jacobian_valid = false;  // retry with a fresh Jacobian
    return false;
  }
  s.t_prev = s.t;
  s.x_prev = s.x;
  s.f_prev = s.f;
  s.t += h;
  s.x = x_new;
  if (setup_.prescribed_activations) s.x.segment<6>(6).setZero();
  evaluate(s, s.t, s.x.data(), s.f.data(), &s.torque, &s.u);
  ++s.steps;
  ++s.jacobian_age;
  // After a jump the old step size means nothing; after a step shortened to end before one, the
  // controller's own size stays the proposal.
  if (crosses_jump) s.h = kFirstStep;
  else if (h == s.h || factor < 1.0) s.h = std::min(h * factor, setup_.max_step);
  return true;
}

void RosenbrockPlant::state_at(const EyeState& s, double t, double* x_out) const {
  Eigen::Map<Eigen::VectorXd> x(x_out, s.n);
  const double h = s.t - s.t_prev;
  if (t >= s.t || h <= 0) {
    x = s.x;
    return;
  }
  const double th = (t - s.t_prev) / h, th2 = th * th, th3 = th2 * th;
  x = (2 * th3 - 3 * th2 + 1) * s.x_prev + (th3 - 2 * th2 + th) * h * s.f_prev + (-2 * th3 + 3 * th2) * s.x +
      (th3 - th2) * h * s.f;
}

bool RosenbrockPlant::advance_to(double t) {
  if (!ok_) return false;
  for (EyeState& s : eyes_) {
    while (s.t < t - 1e-14) {
      step(s);
      if (s.h < kMinStep || !s.x.allFinite()) {
        ok_ = false;
        // The last good time every eye has reached.
        double good = t;
        for (const EyeState& o : eyes_) good = std::min(good, o.t_prev);
        time_ = std::max(time_, good);
        return false;
      }
    }
  }
  time_ = t;
  return true;
}

void RosenbrockPlant::input_changed() {
  for (EyeState& s : eyes_) {
    if (s.t > time_) {
      StateVec x(s.n);
      state_at(s, time_, x.data());
      s.t = time_;
      s.x = x;
    }
    evaluate(s, s.t, s.x.data(), s.f.data(), &s.torque, &s.u);
    s.t_prev = s.t;
    s.x_prev = s.x;
    s.f_prev = s.f;
  }
}

double RosenbrockPlant::time() const { return time_; }

int RosenbrockPlant::steps_taken() const {
  int n = 0;
  for (const EyeState& s : eyes_) n += s.steps;
  return n;
}

int RosenbrockPlant::jacobians_computed() const {
  int n = 0;
  for (const EyeState& s : eyes_) n += s.jacobians;
  return n;
}

void RosenbrockPlant::read(int e, FickAngles& q, Vec3& w, MuscleActivations& a) const {
  StateVec x(eyes_[e].n);
  state_at(eyes_[e], time_, x.data());
  q = FickAngles{x[0], x[1], x[2]};
  w = x.segment<3>(3);
  if (setup_.prescribed_activations) {
    setup_.excitation(time_, e, a);
    return;
  }
  for (int k = 0; k < kNumMuscles; ++k) a.values[k] = x[6 + k];
}

PlantTorque RosenbrockPlant::torque(int e) const {
  const EyeState& s = eyes_[e];
  if (setup_.damped && std::abs(s.t - time_) < 1e-14) return s.torque;
  FickAngles q;
  Vec3 w;
  MuscleActivations a;
  read(e, q, w, a);
  if (!s.elastic) return compute_plant_torque(*s.eye, q, w, a);
  StateVec x(s.n);
  state_at(s, time_, x.data());
  PerMuscle<double> fiber_length;
  for (int k = 0; k < kNumMuscles; ++k) fiber_length.values[k] = x[kN + k];
  return compute_plant_torque(*s.eye, q, w, a, &fiber_length, true);
}

}  // namespace eyesim::detail
