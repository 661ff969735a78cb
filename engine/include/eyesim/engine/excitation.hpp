#pragma once
/// Excitation inputs for the dynamics (docs/model.md §Dynamics inputs): gaze-command sequences
/// (steps and ramps, each target's excitations from the clinic's innervation law with Listing
/// torsion) and pulse–step saccades. Both eyes get yoked commands (version): each eye's own
/// innervation for the same head-frame gaze direction.
#include <string>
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
  /// Distance of the fixation target [m] along `gaze` from the head origin (midway between the
  /// eyes); 0 = at infinity (version). A near target makes the eyes converge: each eye looks at the
  /// target point from its own centre.
  double distance = 0;
};

/// Precomputed excitation schedule of both eyes for a keyframe sequence (sorted by time; the first
/// keyframe holds before its time). Ramps are sampled every `ramp_step` [s] and interpolated.
/// Throws InputError if the times are not increasing or a target is unreachable for an eye.
ExcitationFunction make_gaze_sequence(const EyeModel& right, const EyeModel& left, const std::vector<GazeKeyframe>& keys,
                                      const InnervationOptions& law = {}, double ramp_step = 0.005,
                                      double interpupillary_distance = 0.062);

/// Smooth pursuit from `from` to `to` [rad, head frame] at `speed` [rad/s], starting at `start`
/// [s], as keyframes for make_gaze_sequence: Robinson's position + velocity command for a plant
/// of dominant time constant `plant_time_constant` [s] — the command leads the moving target by
/// T·speed (a step at onset, the ramp, a step back when it stops), so the eye follows without lag.
/// Throws InputError("--pursuit") if from ≈ to (< 0.1°) or the led command leaves ±40°.
std::vector<GazeKeyframe> make_pursuit_keyframes(const GazeDirection& from, const GazeDirection& to, double speed,
                                                 double start = 0.05, double plant_time_constant = 0.2);

/// Gaze direction of eye `side` (centre at ±IPD/2 on the head's x axis) towards the point at
/// `distance` [m] along head-frame direction `gaze` (0 = infinity: the direction itself).
GazeDirection eye_gaze_towards(Side side, const GazeDirection& gaze, double distance, double interpupillary_distance);

/// Motoneuron firing rate [Hz] over time, converted to activation with the seed's eq. 7:
/// a = (rate − 200 Hz)/400 Hz, clamped to [0, 1].
struct FiringRateProfile {
  std::vector<double> time, rate_hz;
};
/// Reads a CSV with header "time_s,rate_hz". Throws InputError naming the file and line.
FiringRateProfile load_firing_rate_csv(const std::string& path);
/// The seed's protocol: the right LR (and, yoked, the left MR) follows the profile by eq. 7; every
/// other muscle is held at `other` (the seed: 0.05).
ExcitationFunction make_firing_rate_input(const FiringRateProfile& profile, double other = 0.05);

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
