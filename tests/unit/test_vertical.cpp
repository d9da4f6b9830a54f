// Vertical wheelset–bogie–track interaction (MODEL.md §4): modal vs exact vehicle receptance,
// the quasi-static limit, compatibility at the contact, symmetry, the suspended-mass and
// track frequencies, time synthesis of the contact forces, and the published comparison.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <utility>

#include "wheelset/parameters/published.hpp"
#include "wheelset/vertical/vertical_characteristics.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

const ParameterTable& ref() { return ParameterTable::reference(); }

VerticalInteraction model(PadPreset pads, WheelsetParameters w = WheelsetParameters::reference(),
                          VerticalOptions o = {}) {
  return VerticalInteraction(w, SuspensionParameters::fromTable(ref()), ContactParameters::fromTable(ref()),
                             TrackParameters::reference(pads), o);
}

TEST(VerticalVehicle, ModalReceptanceConvergesToTheExactOne) {
  // Wheelset modal damping off (viscous modal vs hysteretic exact would differ by design);
  // the primary suspension damping is the same in both routes.
  WheelsetParameters w = WheelsetParameters::reference();
  w.modal_damping_ratio = 0.0;
  const SuspensionParameters s = SuspensionParameters::fromTable(ref());
  const VerticalVehicle exact(w, s, 2);
  std::vector<double> f;
  const auto modes = exact.wheelset().modes(2);
  for (double x = 1.0; x < 300.0; x *= 1.02) {
    bool near_mode = false;
    for (const auto& m : modes) near_mode |= !m.rigid && std::abs(x / m.frequencyHz() - 1) < 0.03;
    if (!near_mode) f.push_back(x);
  }
  // Normalised by the largest exact entry on the grid (the rigid-body line at 1 Hz):
  constexpr double kTwoModeRelTol = 1e-4;  // residual flexibility of modes >= 424 Hz
  constexpr double kTenModeRelTol = 1e-6;  // residual flexibility of modes above 5 kHz
  for (int n : {2, 10}) {
    const VerticalVehicle modal(w, s, n);
    double num = 0, den = 0;
    for (double x : f) {
      const auto a = modal.receptance(2 * pi * x).wheels, b = exact.exactReceptance(2 * pi * x).wheels;
      num = std::max(num, (a - b).cwiseAbs().maxCoeff());
      den = std::max(den, b.cwiseAbs().maxCoeff());
    }
    std::cout << n << " elastic modes: max rel. difference " << num / den << "\n";
    EXPECT_LT(num / den, n == 2 ? kTwoModeRelTol : kTenModeRelTol);
  }
}

TEST(VerticalVehicle, WoodburyRouteEqualsTheEliminationOfTheModalSystem) {
  // Two routes to the same modal receptance: the diagonal-plus-rank-2 inversion and Gaussian
  // elimination of the full dynamic stiffness, on every block, damped and undamped (where lines
  // near an undamped wheelset mode take the elimination fallback), 0.1 Hz to 3 kHz.
  constexpr double kRoundOffRelTol = 1e-11;  // measured <= 4e-13 (either route's round-off near resonances)
  const SuspensionParameters s = SuspensionParameters::fromTable(ref());
  for (bool damped : {true, false})
    for (int n : {0, 2, 4}) {
      const VerticalVehicle v(WheelsetParameters::reference(), s, n, damped);
      double worst = 0;
      for (double f = 0.1; f < 3000.0; f *= 1.003) {
        const double omega = 2 * pi * f;
        const VehicleReceptance a = v.receptance(omega), b = v.receptanceByElimination(omega);
        for (const auto& [x, y] : {std::pair{a.wheels, b.wheels}, std::pair{a.axle_boxes, b.axle_boxes},
                                   std::pair{a.bogie_above_wheels, b.bogie_above_wheels}})
          worst = std::max(worst, (x - y).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff());
        // The wheels block alone is the same arithmetic as in the full result.
        EXPECT_EQ(v.wheelReceptance(omega), a.wheels) << f << " Hz";
      }
      std::cout << (damped ? "damped" : "undamped") << ", " << n << " elastic modes: max rel. difference " << worst << "\n";
      EXPECT_LT(worst, kRoundOffRelTol) << (damped ? "damped" : "undamped") << ", " << n << " elastic modes";
    }
}

TEST(VerticalInteraction, ContactForceOnlySpectraEqualTheFullOnes) {
  const VerticalInteraction m = model(PadPreset::kElastic);
  const RoughnessExcitation e = RoughnessExcitation::reference();
  const RoughnessLines lines = roughnessLines(e, 30.0, LineGrid{0.5, 1000.0});
  const RoughnessPhasors p = roughnessPhasors(lines, drawPhases(lines.frequency_hz.size(), PhaseOptions{3, false}));
  const VerticalSpectra full = responseSpectra(m, p), contact = responseSpectra(m, p, /*contact_only=*/true);
  for (int wheel : {0, 1}) {
    EXPECT_EQ(contact.at(VerticalOutput::kContactForce, wheel), full.at(VerticalOutput::kContactForce, wheel));
    EXPECT_TRUE(contact.at(VerticalOutput::kAxleBoxAcceleration, wheel).empty());
  }
  // And the line-by-line FRF (its own rail receptance call per line) gives the same lines.
  for (std::size_t i = 0; i < p.frequency_hz.size(); i += 97) {
    const Eigen::Vector2cd x = m.frf(2 * pi * p.frequency_hz[i])[VerticalOutput::kContactForce] *
                               Eigen::Vector2cd(p.rail1[i], p.rail2[i]);
    EXPECT_EQ(x[0], full.at(VerticalOutput::kContactForce, 0)[i]);
    EXPECT_EQ(x[1], full.at(VerticalOutput::kContactForce, 1)[i]);
  }
}

TEST(VerticalInteraction, AWorkspaceKeptBetweenCallsGivesTheValuesOfAFreshOne) {
  // The workspace is scratch only: after a larger call on another model (longer buffers, other
  // values in them) the spectra are bit for bit those computed with a fresh workspace.
  const VerticalInteraction elastic = model(PadPreset::kElastic), rigid = model(PadPreset::kRigid);
  const RoughnessExcitation e = RoughnessExcitation::reference();
  const RoughnessLines fine = roughnessLines(e, 30.0, LineGrid{0.25, 1000.0});
  const RoughnessLines coarse = roughnessLines(e, 20.0, LineGrid{0.5, 800.0});
  const RoughnessPhasors pf = roughnessPhasors(fine, drawPhases(fine.frequency_hz.size(), PhaseOptions{5, false}));
  const RoughnessPhasors pc = roughnessPhasors(coarse, drawPhases(coarse.frequency_hz.size(), PhaseOptions{6, false}));
  VerticalWorkspace ws;
  (void)responseSpectra(rigid, pf, /*contact_only=*/false, ws);
  for (bool contact_only : {true, false}) {
    const VerticalSpectra kept = responseSpectra(elastic, pc, contact_only, ws);
    const VerticalSpectra fresh = responseSpectra(elastic, pc, contact_only);
    for (VerticalOutput o : kVerticalOutputs)
      for (int wheel : {0, 1}) EXPECT_EQ(kept.at(o, wheel), fresh.at(o, wheel)) << toString(o) << " " << contact_only;
  }
}

TEST(VerticalVehicle, BogieOnTheSuspensionLiesInThePublishedBand) {
  const VerticalVehicle v(WheelsetParameters::reference(), SuspensionParameters::fromTable(ref()));
  EXPECT_GT(v.bogieBounceHz(), 3.5);
  EXPECT_LT(v.bogieBounceHz(), 5.5);
  EXPECT_GT(v.bogieRollHz(), 3.5);
  EXPECT_LT(v.bogieRollHz(), 5.5);
}

TEST(VerticalInteraction, QuasiStaticContactForceAcceleratesTheWholeMass) {
  // Far below the suspension (3.9 Hz), the wheelset and the bogie follow equal roughness on
  // both rails together: dQ1 + dQ2 = -omega^2 (m_wheelset + M_b) r. At 0.2 Hz the suspension
  // and track flexibility add (0.2 / 3.9)^2 ~ 0.3 %.
  constexpr double kQuasiStaticRelTol = 0.01;
  for (PadPreset pads : {PadPreset::kRigid, PadPreset::kElastic}) {
    const auto m = model(pads);
    const double w = 2 * pi * 0.2;
    const auto h = m.frf(w)[VerticalOutput::kContactForce];
    const Complex total = h(0, 0) + h(0, 1) + h(1, 0) + h(1, 1);
    const double mass = m.vehicle().wheelsetMass() + m.vehicle().suspension().bogie_mass_kg;
    EXPECT_NEAR(total.real() / (-w * w * mass), 1.0, kQuasiStaticRelTol) << toString(pads);
  }
}

TEST(VerticalInteraction, OutputsAreCompatibleAtTheContact) {
  // Two routes to the contact compression: dQ / k_H and z_w - z_r + r.
  constexpr double kCompatibilityRelTol = 1e-9;  // 2x2 solve, round-off only
  const auto m = model(PadPreset::kElastic);
  for (double f : {2.0, 40.0, 150.0, 600.0}) {
    const auto p = m.frf(2 * pi * f);
    const Eigen::Matrix2cd lhs = p[VerticalOutput::kContactForce] / m.contact().stiffness_n_m;
    const Eigen::Matrix2cd rhs =
        p[VerticalOutput::kWheelDisplacement] - p[VerticalOutput::kRailDisplacement] + Eigen::Matrix2cd::Identity();
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), kCompatibilityRelTol * lhs.cwiseAbs().maxCoeff()) << f << " Hz";
  }
}

TEST(VerticalInteraction, SymmetricWheelsetAndEqualRoughnessGiveEqualContactForces) {
  constexpr double kSymmetryRelTol = 1e-9;  // exact mirror symmetry, round-off only
  WheelsetParameters w = WheelsetParameters::reference();
  w.crown_position_m = 0.5 * w.axle_length_m;
  const auto m = model(PadPreset::kRigid, w);
  for (double f = 1.0; f < 700.0; f *= 1.1) {
    const auto h = m.frf(2 * pi * f)[VerticalOutput::kContactForce];
    const Complex q1 = h(0, 0) + h(0, 1), q2 = h(1, 0) + h(1, 1);
    EXPECT_LT(std::abs(q1 - q2), kSymmetryRelTol * std::abs(q1)) << f << " Hz";
  }
  // The reference (off-centre) crown breaks the symmetry.
  const auto h = model(PadPreset::kRigid).frf(2 * pi * 150.0)[VerticalOutput::kContactForce];
  EXPECT_GT(std::abs((h(0, 0) + h(0, 1)) - (h(1, 0) + h(1, 1))), 1e-3 * std::abs(h(0, 0) + h(0, 1)));
}

TEST(VerticalInteraction, DampingLowersTheWheelsetOnTrackResonance) {
  const auto damped = model(PadPreset::kRigid);
  const auto undamped = model(PadPreset::kRigid, WheelsetParameters::reference(), {2, false});
  const double f = characteristics(damped).wheelset_on_track_hz;
  const auto hd = damped.frf(2 * pi * f)[VerticalOutput::kContactForce];
  const auto hu = undamped.frf(2 * pi * characteristics(undamped).wheelset_on_track_hz)[VerticalOutput::kContactForce];
  EXPECT_GT(std::abs(hu(0, 0) + hu(0, 1)), 2.0 * std::abs(hd(0, 0) + hd(0, 1)));
}

TEST(VerticalInteraction, RecordsTheCharacteristicFrequenciesAgainstThePublishedOnes) {
  // The suspended-mass frequencies must lie in 3.5–5.5 Hz (published 4–5 Hz). The wheelset on
  // the track and the rail anti-resonance are recorded against the published ~40/36 Hz and
  // ~200/150 Hz; the pads' order is physics (softer pads, lower frequencies). The band for
  // the rigid mode on the track is a sanity band: the track parameters are estimates.
  constexpr double kRigidModeSanityBand = 0.25;
  constexpr double kAntiResonanceTol_hz = 5.0;  // lema.md set s_p so that the closed form gives it
  // Pad and ballast damping (eta_b = 1) move the located minimum up to ~10 % off the closed form.
  constexpr double kDampingShiftRelTol = 0.15;
  const auto rigid = characteristics(model(PadPreset::kRigid));
  const auto elastic = characteristics(model(PadPreset::kElastic));
  for (const auto& [name, c, rigid_hz, anti_hz] :
       {std::tuple{"rigid pads", rigid, published::kRigidOnTrackRigidPadsHz, published::kRailAntiResonanceRigidPadsHz},
        std::tuple{"elastic pads", elastic, published::kRigidOnTrackElasticPadsHz,
                   published::kRailAntiResonanceElasticPadsHz}}) {
    std::cout << name << ": bogie bounce " << c.bogie_bounce_hz << " Hz, roll " << c.bogie_roll_hz
              << " Hz; wheelset on track " << c.wheelset_on_track_hz << " Hz (published " << rigid_hz << ", "
              << 100 * (c.wheelset_on_track_hz / rigid_hz - 1) << " %); rail anti-resonance "
              << c.rail_antiresonance_hz << " Hz (published " << anti_hz << ", "
              << 100 * (c.rail_antiresonance_hz / anti_hz - 1) << " %)\n";
    RecordProperty(std::string(name) + " wheelset_on_track_hz", std::to_string(c.wheelset_on_track_hz));
    RecordProperty(std::string(name) + " rail_antiresonance_hz", std::to_string(c.rail_antiresonance_hz));
    EXPECT_GT(c.bogie_bounce_hz, 3.5);
    EXPECT_LT(c.bogie_bounce_hz, 5.5);
    EXPECT_GT(c.bogie_roll_hz, 3.5);
    EXPECT_LT(c.bogie_roll_hz, 5.5);
    EXPECT_NEAR(c.wheelset_on_track_hz / rigid_hz, 1.0, kRigidModeSanityBand);
    EXPECT_NEAR(c.rail_antiresonance_closed_form_hz, anti_hz, kAntiResonanceTol_hz);
    EXPECT_NEAR(c.rail_antiresonance_hz / c.rail_antiresonance_closed_form_hz, 1.0, kDampingShiftRelTol);
  }
  EXPECT_GT(rigid.wheelset_on_track_hz, elastic.wheelset_on_track_hz);
  EXPECT_GT(rigid.rail_antiresonance_hz, elastic.rail_antiresonance_hz);
}

struct Excitation {
  RoughnessLines lines;
  RailPhases phases;
};

Excitation referenceExcitation(std::uint64_t seed, bool equal) {
  const double v = published::kNominalSpeedKmh / 3.6;
  Excitation e{roughnessLines(RoughnessExcitation::reference(), v, LineGrid{0.5, 1000.0}), {}};
  e.phases = drawPhases(e.lines.frequency_hz.size(), PhaseOptions{seed, equal});
  return e;
}

// --- Independent estimate: a rigid wheelset under the bogie ---
// The wheelset as one rigid body (axle, wheels, crown, axle boxes: mass, centre of mass x_g,
// roll inertia about x_g), the bogie (M_b, J_b about mid-axle) on the two primary suspensions
// (k_1 + i w c_1 at l/2 -+ s): a 4 x 4 dynamic stiffness assembled here from the parameters,
// its receptance at the wheels A_w, then (I / k_H + A_w + alpha_r I) dQ = r with the Hertz
// k_H and the rail receptance alpha_r (each checked on its own: test_contact, test_track).
// Nothing of the modal vehicle model is used.
Eigen::Matrix2cd rigidWheelsetReceptance(const WheelsetParameters& p, const SuspensionParameters& s, double w) {
  const double mu = p.axleMassPerLength(), l = p.axle_length_m, mid = 0.5 * l;
  struct B { double x, m, j; };
  const B bodies[] = {{p.wheel1Position(), p.wheelMass(), p.wheelDiametralInertia()},
                      {p.wheel2Position(), p.wheelMass(), p.wheelDiametralInertia()},
                      {p.crown_position_m, p.crown_mass_kg, p.crownDiametralInertia()},
                      {mid - p.axle_box_half_spacing_m, p.axle_box_mass_kg, 0.0},
                      {mid + p.axle_box_half_spacing_m, p.axle_box_mass_kg, 0.0}};
  double mass = mu * l, moment = mu * l * l / 2;
  for (const B& b : bodies) {
    mass += b.m;
    moment += b.m * b.x;
  }
  const double xg = moment / mass;
  double inertia = mu * (std::pow(l - xg, 3) + std::pow(xg, 3)) / 3;
  for (const B& b : bodies) inertia += b.m * (b.x - xg) * (b.x - xg) + b.j;
  // q = [z_w, theta_w (about x_g), z_b, theta_b (about mid-axle)], displacements down.
  Eigen::Matrix4cd d = Eigen::Matrix4cd::Zero();
  d(0, 0) = -w * w * mass;
  d(1, 1) = -w * w * inertia;
  d(2, 2) = -w * w * s.bogie_mass_kg;
  d(3, 3) = -w * w * s.bogie_roll_inertia_kgm2;
  const Complex k1(s.primary_stiffness_n_m, w * s.primary_damping_ns_m);
  for (double sign : {-1.0, 1.0}) {
    const double xb = mid + sign * p.axle_box_half_spacing_m;
    // Suspension stretch = bogie point - wheelset point above the box.
    const Eigen::Vector4d g(-1.0, -(xb - xg), 1.0, xb - mid);
    d += k1 * (g * g.transpose()).cast<Complex>();
  }
  Eigen::Matrix<Complex, 4, 2> f = Eigen::Matrix<Complex, 4, 2>::Zero();
  const double xw[2] = {p.wheel1Position(), p.wheel2Position()};
  for (int j = 0; j < 2; ++j) {
    f(0, j) = 1.0;
    f(1, j) = xw[j] - xg;
  }
  const Eigen::Matrix<Complex, 4, 2> u = d.partialPivLu().solve(f);
  return f.transpose() * u;
}

// Contact-force RMS at both wheels for the lines and phases, from the rigid-wheelset estimate.
std::array<double, 2> rigidWheelsetContactForceRms(PadPreset pads, const RoughnessLines& lines, const RailPhases& ph) {
  const WheelsetParameters w = WheelsetParameters::reference();
  const SuspensionParameters s = SuspensionParameters::fromTable(ref());
  const ContactParameters cp = ContactParameters::fromTable(ref());
  const double k_h = wheelRailContact(cp, w.wheelRadius(), w.material, cp.static_wheel_load_n).stiffness_n_m;
  const TrackParameters t = TrackParameters::reference(pads);
  std::array<double, 2> sum{0.0, 0.0};
  for (std::size_t n = 0; n < lines.frequency_hz.size(); ++n) {
    const double om = 2 * pi * lines.frequency_hz[n];
    const Eigen::Matrix2cd lhs = Eigen::Matrix2cd::Identity() * (1.0 / k_h + railReceptance(t, om)) +
                                 rigidWheelsetReceptance(w, s, om);
    const Eigen::Vector2cd r(lines.amplitude_m[n] * std::polar(1.0, ph.rail1_rad[n]),
                             lines.amplitude_m[n] * std::polar(1.0, ph.rail2_rad[n]));
    const Eigen::Vector2cd dq = lhs.partialPivLu().solve(r);
    for (int j = 0; j < 2; ++j) sum[j] += std::norm(dq[j]);
  }
  return {std::sqrt(0.5 * sum[0]), std::sqrt(0.5 * sum[1])};
}

TEST(VerticalInteraction, ReferenceRmsAgreesWithTheRigidWheelsetEstimate) {
  // Without elastic modes the model is the rigid wheelset under the bogie: the independent
  // 4-DOF estimate must then give the same RMS to round-off.
  constexpr double kRigidRouteRelTol = 1e-9;
  // With the two elastic modes (69.6 / 153.4 Hz, above the 41-45 Hz wheelset-on-track
  // resonance where most of the variance lies) the RMS moves off the rigid estimate by the
  // wheelset's flexibility: measured 0.04-0.40 % on the four wheels; 1 % leaves a factor 2.5.
  constexpr double kFlexibilityRelTol = 0.01;
  const auto e = referenceExcitation(1, false);
  for (PadPreset pads : {PadPreset::kRigid, PadPreset::kElastic}) {
    const auto estimate = rigidWheelsetContactForceRms(pads, e.lines, e.phases);
    const auto rigid = responseSpectra(model(pads, WheelsetParameters::reference(), {0, true}), e.lines, e.phases);
    const auto full = responseSpectra(model(pads), e.lines, e.phases);
    for (int j = 0; j < 2; ++j) {
      const double rms = full.rms(VerticalOutput::kContactForce, j);
      std::cout << toString(pads) << " pads, wheel " << j + 1 << ": contact force RMS " << rms
                << " N (rigid wheelset " << rigid.rms(VerticalOutput::kContactForce, j) << " N, estimate " << estimate[j]
                << " N), axle-box acceleration RMS " << full.rms(VerticalOutput::kAxleBoxAcceleration, j) << " m/s^2\n";
      EXPECT_NEAR(rigid.rms(VerticalOutput::kContactForce, j) / estimate[j], 1.0, kRigidRouteRelTol) << j;
      EXPECT_NEAR(rms / estimate[j], 1.0, kFlexibilityRelTol) << j;
    }
  }
}

TEST(ContactForceSeries, SeriesCarryTheMeanAndTheSpectralRms) {
  // Lines on the FFT bins of a 2 s record: Parseval holds to round-off.
  constexpr double kParsevalRelTol = 1e-9;
  const auto m = model(PadPreset::kElastic);
  const auto e = referenceExcitation(7, false);
  const auto s = responseSpectra(m, e.lines, e.phases);
  const auto q = contactForceSeries(s, m.staticWheelLoad(), TimeGrid{4096.0, 2.0});
  for (int j = 0; j < 2; ++j) {
    const auto& x = j == 0 ? q.wheel1_n : q.wheel2_n;
    double mean = 0, var = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    for (double v : x) var += (v - mean) * (v - mean);
    var /= static_cast<double>(x.size());
    EXPECT_NEAR(mean / m.staticWheelLoad(), 1.0, kParsevalRelTol);
    EXPECT_NEAR(std::sqrt(var) / s.rms(VerticalOutput::kContactForce, j), 1.0, kParsevalRelTol);
  }
}

TEST(ContactForceSeries, SeedsAndEqualRailsBehave) {
  WheelsetParameters w = WheelsetParameters::reference();
  w.crown_position_m = 0.5 * w.axle_length_m;
  const auto m = model(PadPreset::kRigid, w);
  const TimeGrid grid{4096.0, 2.0};
  auto series = [&](std::uint64_t seed, bool equal) {
    const auto e = referenceExcitation(seed, equal);
    return contactForceSeries(responseSpectra(m, e.lines, e.phases), m.staticWheelLoad(), grid);
  };
  const auto a = series(3, false), b = series(3, false), c = series(4, false), d = series(3, true);
  EXPECT_EQ(a.wheel1_n, b.wheel1_n);
  EXPECT_NE(a.wheel1_n, c.wheel1_n);
  double max_diff = 0;
  for (std::size_t i = 0; i < d.wheel1_n.size(); ++i) max_diff = std::max(max_diff, std::abs(d.wheel1_n[i] - d.wheel2_n[i]));
  EXPECT_LT(max_diff, 1e-6);  // N: symmetric wheelset, equal rails, round-off of a 1e5 N mean
}

TEST(VerticalInteraction, RejectsBadInputNamingTheField) {
  SuspensionParameters s = SuspensionParameters::fromTable(ref());
  s.primary_stiffness_n_m = -1;
  try {
    VerticalInteraction(WheelsetParameters::reference(), s, ContactParameters::fromTable(ref()),
                        TrackParameters::reference(PadPreset::kRigid));
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "primary.stiffness");
  }
  EXPECT_THROW(model(PadPreset::kRigid).frf(0.0), ValidationError);
  EXPECT_THROW(model(PadPreset::kRigid).frf(std::nan("")), ValidationError);
}

}  // namespace
}  // namespace wheelset
