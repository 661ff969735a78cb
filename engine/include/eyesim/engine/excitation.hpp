#pragma once
/// Excitation inputs for the dynamics (docs/model.md §Dynamics inputs): gaze-command sequences
/// (steps and ramps, each target's excitations from the clinic's innervation law with Listing
/// torsion) and pulse–step saccades. Both eyes get yoked commands (version): each eye's own
/// innervation for the same head-frame gaze direction.
#include <vector>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/innervation.hpp"

namespace eyesim {

/// One gaze command: from `time` [s] on, look at `gaze` [rad, head frame]. With `ramp` the
/// command moves linearly from the previous keyframe's gaze to this one over the interval between
/// them (smooth pursuit); otherwise it steps at `time`.
struct GazeKeyframe {
  double time = 0;
  GazeDirection gaze;
  bool ramp = false;
};

/// Precomputed excitation schedule of both eyes for a keyframe sequence (sorted by time; the first
/// keyframe holds before its time). Ramps are sampled every `ramp_step` [s] and interpolated.
/// Throws InputError if the times are not increasing or a target is unreachable for an eye.
ExcitationFunction make_gaze_sequence(const EyeModel& right, const EyeModel& left, const std::vector<GazeKeyframe>& keys,
                                      const InnervationOptions& law = {}, double ramp_step = 0.005);

/// A pulse–step saccade from gaze `from` to `to` starting at `onset` [s]: during the pulse every
/// muscle gets the excitation of the step pushed `pulse_gain` times as far beyond the target as
/// the step is from the start (clamped to [0, 1]); after `pulse_width` [s] the step (the target's
/// innervation). docs/model.md says how width and gain are chosen.
struct PulseStep {
  GazeDirection from, to;
  double onset = 0.01;
  double pulse_width = 0.02;
  double pulse_gain = 40.0;
};
ExcitationFunction make_pulse_step(const EyeModel& right, const EyeModel& left, const PulseStep& saccade,
                                   const InnervationOptions& law = {});

/// Ocular microtremor: `base` plus band-limited Gaussian activation noise on every muscle of both
/// eyes — white noise of standard deviation `sigma` (activation units) through a first-order
/// low-pass at `cutoff_hz`, sampled every 1 ms over [0, duration], linearly interpolated. The same
/// seed gives the same noise.
ExcitationFunction add_activation_noise(ExcitationFunction base, double sigma, double cutoff_hz, unsigned seed,
                                        double duration);

/// The pulse width [s] that lands the saccade on its target: bisection on the width so that the
/// eye's horizontal/vertical position when it first stops (speed below 5 °/s after the peak)
/// equals the target, simulating the right eye. Cost: ~15 short simulations.
double solve_pulse_width(const EyeModel& eye, const PulseStep& saccade, const InnervationOptions& law = {});

}  // namespace eyesim
