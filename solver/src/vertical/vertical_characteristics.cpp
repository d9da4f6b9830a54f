#include "wheelset/vertical/vertical_characteristics.hpp"

#include <numbers>

#include "wheelset/numerics/extremum.hpp"

namespace wheelset {

using std::numbers::pi;

VerticalCharacteristics characteristics(const VerticalInteraction& m) {
  // Response of wheel 1 to roughness r = (1, sign) on the two rails.
  auto response = [&](VerticalOutput o, double sign) {
    return [&m, o, sign](double f) {
      const Eigen::Matrix2cd h = m.frf(2 * pi * f)[o];
      return std::abs(h(0, 0) + sign * h(0, 1));
    };
  };
  VerticalCharacteristics c;
  c.bogie_bounce_hz = locateExtremum(response(VerticalOutput::kBogieAboveWheels, 1.0), 1.0, 10.0, true);
  c.bogie_roll_hz = locateExtremum(response(VerticalOutput::kBogieAboveWheels, -1.0), 1.0, 10.0, true);
  c.wheelset_on_track_hz = locateExtremum(response(VerticalOutput::kContactForce, 1.0), 15.0, 100.0, true);
  // With heavy ballast damping |alpha_r| keeps falling above the anti-resonance, so the
  // minimum is searched between the two cut-on peaks that frame it.
  const TrackFrequencies tf = characteristicFrequencies(m.track());
  c.rail_antiresonance_hz = findReceptanceExtremum(m.track(), tf.lower_cut_on_hz, tf.upper_cut_on_hz, false);
  c.rail_antiresonance_closed_form_hz = tf.sleeper_antiresonance_hz;
  return c;
}

}  // namespace wheelset
