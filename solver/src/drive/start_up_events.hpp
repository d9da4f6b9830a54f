#pragma once
// The events and named outputs of a start-up, read from its recorded history (start_up.cpp):
//  - descending-branch / ascending-branch: the wheels' mean creepage, averaged over a window of
//    kWindow_s, passes the adhesion-limit creepage at the train's speed (and back);
//  - stick-slip: consecutive windows on the descending branch whose traction force oscillates with
//    an amplitude (half the range about the window's linear trend) above the burst threshold; its
//    frequency from the zero crossings about the trend, its amplitude the largest window's;
//  - anti-slip / anti-slip-end: the control's torque factor leaves 1 and comes back to it.

#include <map>
#include <string>
#include <vector>

#include "wheelset/drive/start_up.hpp"

namespace wheelset {

class StartUpEvents {
 public:
  explicit StartUpEvents(double burst_amplitude_n) : burst_amplitude_n_(burst_amplitude_n) {}

  /// Adhesion-limit creepage of the model's creep law at speed V and the static load,
  /// interpolated linearly between speeds kSpeedBin apart (each computed once).
  double adhesionCreepage(const DriveModel& m, double speed_m_s);

  /// The events of a history, ending with the run's stop (`stop`: target-reached, wheel-spin or
  /// duration-limit), appended to `events` in time order.
  void finish(const StartUpHistory& h, bool anti_slip, const std::string& stop, std::vector<StartUpEvent>& events);
  /// Peak, RMS and count outputs of the history (after finish).
  StartUpOutputs outputs(const StartUpHistory& h) const;

  /// Averaging window of the branch test and of a burst's amplitude: two periods of the
  /// slowest drive mode the bursts come from (rebound and rotor-shaft, about 20 Hz).
  static constexpr double kWindow_s = 0.1;
  /// Moving-mean window about which the variation RMS is taken: long against the drive's
  /// modes (> 4 Hz bounce), short against the acceleration's trend.
  static constexpr double kMovingMean_s = 0.5;

 private:
  double burst_amplitude_n_;
  std::map<long, double> adhesion_;  // speed bin -> creepage
  int bursts_ = 0;
  double burst_peak_n_ = 0;
  double descending_s_ = 0;
  int interventions_ = 0;
  double anti_slip_s_ = 0;
};

}  // namespace wheelset
