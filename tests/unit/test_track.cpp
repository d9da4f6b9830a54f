// Track (MODEL.md §3): closed forms against limits and an independent finite-element rail.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "wheelset/vertical/track.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

// Round-off of a handful of complex operations on O(1e-9) numbers.
constexpr double kRoundOffRel = 1e-12;

// --- Independent route: finite rail of Hermite cubic beam elements on distributed layers ---
// DOFs per node: rail w, rail theta, sleeper-layer w, sleeper-layer theta (the sleeper layer is
// interpolated with the same Hermite functions; it has mass and springs but no bending).
// The half rail x in [0, L] is modelled, with symmetry (both rotations zero) at the load
// point x = 0 where F/2 acts; the far end is free. The pad couples rail and sleeper layer,
// the ballast ties the sleeper layer to ground. Nothing here uses s_f or the root choice.
Complex feReceptance(const TrackParameters& p, double omega, double length_m, double h_m) {
  const int n_el = static_cast<int>(std::lround(length_m / h_m));
  const int n_nodes = n_el + 1;
  const int n_dof = 4 * n_nodes;
  const double h = length_m / n_el;
  const double kb[4][4] = {{12, 6 * h, -12, 6 * h},
                           {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                           {-12, -6 * h, 12, -6 * h},
                           {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
  const double mc[4][4] = {{156, 22 * h, 54, -13 * h},
                           {22 * h, 4 * h * h, 13 * h, -3 * h * h},
                           {54, 13 * h, 156, -22 * h},
                           {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
  const double kb_scale = p.rail_bending_stiffness_nm2 / (h * h * h);
  const double mc_scale = h / 420.0;
  const Complex sp = p.padStiffness(omega), sb = p.ballastStiffness(omega);
  const Complex rr_m = sp - omega * omega * p.rail_mass_per_length_kg_m;
  const Complex ss_m = sp + sb - omega * omega * p.sleeper_mass_per_length_kg_m;
  std::vector<Eigen::Triplet<Complex>> trip;
  trip.reserve(static_cast<std::size_t>(n_el) * 48 + 4);
  auto fixed = [](int dof) { return dof == 1 || dof == 3; };  // symmetry at x = 0
  for (int e = 0; e < n_el; ++e) {
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        const int ra = 4 * e + (a / 2) * 4 + (a % 2);  // rail dof of local a
        const int rb = 4 * e + (b / 2) * 4 + (b % 2);
        const int sa = ra + 2, sb_ = rb + 2;           // sleeper-layer dofs
        const double m = mc_scale * mc[a][b];
        const Complex krr = kb_scale * kb[a][b] + rr_m * m;
        const Complex krs = -sp * m;
        const Complex kss = ss_m * m;
        auto add = [&](int i, int j, Complex v) {
          if (!fixed(i) && !fixed(j)) trip.emplace_back(i, j, v);
        };
        add(ra, rb, krr);
        add(ra, sb_, krs);
        add(sa, rb, krs);
        add(sa, sb_, kss);
      }
    }
  }
  trip.emplace_back(1, 1, Complex(1.0));
  trip.emplace_back(3, 3, Complex(1.0));
  Eigen::SparseMatrix<Complex> k(n_dof, n_dof);
  k.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu;
  lu.compute(k);
  EXPECT_EQ(lu.info(), Eigen::Success);
  Eigen::VectorXcd f = Eigen::VectorXcd::Zero(n_dof);
  f(0) = 0.5;  // half of a unit force on the half rail
  const Eigen::VectorXcd w = lu.solve(f);
  return w(0);
}

// FE rail: element 0.05 m. Hermite cubics converge as h^4 in the point receptance (see the
// convergence test: 1.4e-4 at h = 0.2 m, 8.5e-6 at h = 0.1 m, 600 Hz), so h = 0.05 m leaves
// ~5e-7; the tolerance 2e-5 adds the reflection bound kMaxReflection below.
constexpr double kFeElementM = 0.05;
// Half length 150 m: the round-trip decay exp(-2 |Im k| L) of the least damped propagating
// wave over 10-600 Hz (rigid pads, 600 Hz) is checked below to be < 1e-5.
constexpr double kFeHalfLengthM = 150.0;
constexpr double kFeRel = 2e-5;
constexpr double kMaxReflection = 1e-5;  // well below kFeRel, so reflections cannot matter

double fourthQuadrantImK(const TrackParameters& p, double omega) {
  // |Im k| from the dispersion relation for the reflection bound (the arg of k^4 / 4).
  const Complex k4 = (p.rail_mass_per_length_kg_m * omega * omega - foundationStiffness(p, omega)) /
                     p.rail_bending_stiffness_nm2;
  return std::pow(std::abs(k4), 0.25) * std::abs(std::sin(std::arg(k4) / 4.0));
}

TEST(Track, StaticLimitMatchesClosedForm) {
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    // Undamped: real beta.
    TrackParameters p = TrackParameters::reference(preset);
    p.pad_loss_factor = 0.0;
    p.ballast_loss_factor = 0.0;
    const double sf0 = p.pad_stiffness_n_m2 * p.ballast_stiffness_n_m2 /
                       (p.pad_stiffness_n_m2 + p.ballast_stiffness_n_m2);
    const double beta = std::pow(sf0 / (4.0 * p.rail_bending_stiffness_nm2), 0.25);
    const double expected = 1.0 / (8.0 * p.rail_bending_stiffness_nm2 * beta * beta * beta);
    const Complex a0 = railReceptance(p, 0.0);
    EXPECT_NEAR(a0.real(), expected, kRoundOffRel * expected);
    EXPECT_NEAR(a0.imag(), 0.0, kRoundOffRel * expected);
    // Hysteretic damping: complex s_f(0), principal beta, same formula.
    const TrackParameters ph = TrackParameters::reference(preset);
    const Complex sp(ph.pad_stiffness_n_m2, ph.pad_stiffness_n_m2 * ph.pad_loss_factor);
    const Complex sb(ph.ballast_stiffness_n_m2, ph.ballast_stiffness_n_m2 * ph.ballast_loss_factor);
    const Complex betac = std::pow(sp * sb / (sp + sb) / (4.0 * ph.rail_bending_stiffness_nm2), 0.25);
    const Complex expc = 1.0 / (8.0 * ph.rail_bending_stiffness_nm2 * betac * betac * betac);
    EXPECT_LT(std::abs(railReceptance(ph, 0.0) - expc), kRoundOffRel * std::abs(expc));
    // A static load pushes the rail down: positive real part, and hysteretic damping makes the
    // displacement lag the force (Im alpha < 0 with e^{+i omega t}).
    EXPECT_GT(railReceptance(ph, 0.0).real(), 0.0);
    EXPECT_LT(railReceptance(ph, 0.0).imag(), 0.0);
  }
}

TEST(Track, AgreesWithFiniteElementRail) {
  const FrequencyGrid grid = FrequencyGrid::logarithmic(10.0, 600.0, 13);
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    const TrackParameters p = TrackParameters::reference(preset);
    const std::vector<Complex> alpha = railReceptance(p, grid);
    double worst = 0.0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const double omega = 2.0 * pi * grid[i];
      ASSERT_LT(std::exp(-2.0 * fourthQuadrantImK(p, omega) * kFeHalfLengthM), kMaxReflection)
          << "FE rail too short at " << grid[i] << " Hz";
      const Complex fe = feReceptance(p, omega, kFeHalfLengthM, kFeElementM);
      const double rel = std::abs(alpha[i] - fe) / std::abs(fe);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, kFeRel) << toString(preset) << " at " << grid[i] << " Hz: closed " << alpha[i]
                             << " FE " << fe;
    }
    RecordProperty(std::string("fe_worst_rel_") + std::string(toString(preset)), std::to_string(worst));
    std::cout << toString(preset) << " pads: worst |closed - FE|/|FE| over 10-600 Hz = " << worst << "\n";
  }
}

TEST(Track, FiniteElementErrorConvergesAsFourthPowerOfElementSize) {
  // Shows the FE discretisation error is understood: halving h divides it by ~16.
  const TrackParameters p = TrackParameters::reference(PadPreset::kRigid);
  const double omega = 2.0 * pi * 600.0;
  const Complex exact = railReceptance(p, omega);
  const double e1 = std::abs(feReceptance(p, omega, kFeHalfLengthM, 0.2) - exact);
  const double e2 = std::abs(feReceptance(p, omega, kFeHalfLengthM, 0.1) - exact);
  std::cout << "FE error at 600 Hz, h = 0.2 m: " << e1 / std::abs(exact) << ", h = 0.1 m: "
            << e2 / std::abs(exact) << "\n";
  // O(h^4) gives a ratio of 16; 10 admits the pre-asymptotic range.
  constexpr double kMinRatio = 10.0;
  EXPECT_GT(e1 / e2, kMinRatio);
}

TEST(Track, CharacteristicFrequenciesOfTheReferencePresets) {
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    const TrackFrequencies f = characteristicFrequencies(TrackParameters::reference(preset));
    std::ostringstream s;
    s << "rail_on_pad " << f.rail_on_pad_hz << " Hz, sleeper_on_ballast " << f.sleeper_on_ballast_hz
      << " Hz, antiresonance " << f.sleeper_antiresonance_hz << " Hz, cut-on " << f.lower_cut_on_hz
      << " / " << f.upper_cut_on_hz << " Hz";
    std::cout << toString(preset) << " pads: " << s.str() << "\n";
    RecordProperty(std::string("frequencies_") + std::string(toString(preset)), s.str());
    // Ordering of a two-mass system: the in-phase cut-on lies below both uncoupled
    // frequencies' combination, the out-of-phase one above the sleeper-blocked rail.
    EXPECT_LT(f.lower_cut_on_hz, f.sleeper_antiresonance_hz);
    EXPECT_LT(f.sleeper_antiresonance_hz, f.upper_cut_on_hz);
    EXPECT_GT(f.upper_cut_on_hz, f.rail_on_pad_hz);
  }
  // lema.md calibrates the pads so the anti-resonance is ~150 Hz (elastic), ~200 Hz (rigid).
  constexpr double kPublishedTolHz = 5.0;  // "≈" in the thesis figures
  EXPECT_NEAR(characteristicFrequencies(TrackParameters::reference(PadPreset::kElastic)).sleeper_antiresonance_hz,
              150.0, kPublishedTolHz);
  EXPECT_NEAR(characteristicFrequencies(TrackParameters::reference(PadPreset::kRigid)).sleeper_antiresonance_hz,
              200.0, kPublishedTolHz);
}

TEST(Track, CutOnFrequenciesAreTheTwoMassEigenfrequenciesQuotedInTheReadme) {
  // Independent route: the cut-on frequencies are where the rail, as a rigid mass m_r per metre
  // on the pad s_p over the sleeper layer m_s on the ballast s_b, resonates: the eigenvalues
  // of K = [[s_p, -s_p], [-s_p, s_p + s_b]] against M = diag(m_r, m_s) (Eigen's generalised
  // solver). The README quotes them (elastic pads 81.3 / 273.7 Hz, rigid 81.9 / 404.4 Hz) and
  // the anti-resonance (150.3 / 199.5 Hz): pinned to half a unit of the last quoted digit.
  constexpr double kEigenRelTol = 1e-12;  // 2x2 eigenproblem, round-off only
  constexpr double kQuotedTolHz = 0.05;   // one decimal quoted
  struct Quoted {
    PadPreset pads;
    double lower, upper, anti;
  };
  for (const Quoted& q : {Quoted{PadPreset::kElastic, 81.3, 273.7, 150.3}, Quoted{PadPreset::kRigid, 81.9, 404.4, 199.5}}) {
    const TrackParameters p = TrackParameters::reference(q.pads);
    const TrackFrequencies f = characteristicFrequencies(p);
    Eigen::Matrix2d k, m;
    k << p.pad_stiffness_n_m2, -p.pad_stiffness_n_m2, -p.pad_stiffness_n_m2,
        p.pad_stiffness_n_m2 + p.ballast_stiffness_n_m2;
    m << p.rail_mass_per_length_kg_m, 0, 0, p.sleeper_mass_per_length_kg_m;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(k, m);
    ASSERT_EQ(es.info(), Eigen::Success);
    const double lower = std::sqrt(es.eigenvalues()[0]) / (2 * pi), upper = std::sqrt(es.eigenvalues()[1]) / (2 * pi);
    EXPECT_NEAR(f.lower_cut_on_hz / lower, 1.0, kEigenRelTol) << toString(q.pads);
    EXPECT_NEAR(f.upper_cut_on_hz / upper, 1.0, kEigenRelTol) << toString(q.pads);
    // The anti-resonance: the sleeper layer alone between pad and ballast (rail held).
    const double anti = std::sqrt((p.pad_stiffness_n_m2 + p.ballast_stiffness_n_m2) / p.sleeper_mass_per_length_kg_m) / (2 * pi);
    EXPECT_NEAR(f.sleeper_antiresonance_hz / anti, 1.0, kEigenRelTol) << toString(q.pads);
    EXPECT_NEAR(lower, q.lower, kQuotedTolHz) << toString(q.pads);
    EXPECT_NEAR(upper, q.upper, kQuotedTolHz) << toString(q.pads);
    EXPECT_NEAR(anti, q.anti, kQuotedTolHz) << toString(q.pads);
  }
}

TEST(Track, LightlyDampedPeaksAndMinimumAtClosedFormFrequencies) {
  // Loss factor 0.01: the extrema shift from the undamped singular points by O(eta^2) ~ 1e-4
  // relative; 2e-3 covers that and the finder's tolerance.
  constexpr double kLightEta = 0.01;
  constexpr double kPeakRel = 2e-3;
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    TrackParameters p = TrackParameters::reference(preset);
    p.pad_loss_factor = kLightEta;
    p.ballast_loss_factor = kLightEta;
    const TrackFrequencies f = characteristicFrequencies(p);
    const double lo = findReceptanceExtremum(p, 0.8 * f.lower_cut_on_hz, 1.2 * f.lower_cut_on_hz, true);
    const double hi = findReceptanceExtremum(p, 0.9 * f.upper_cut_on_hz, 1.1 * f.upper_cut_on_hz, true);
    const double mn =
        findReceptanceExtremum(p, 0.9 * f.sleeper_antiresonance_hz, 1.1 * f.sleeper_antiresonance_hz, false);
    EXPECT_NEAR(lo, f.lower_cut_on_hz, kPeakRel * f.lower_cut_on_hz);
    EXPECT_NEAR(hi, f.upper_cut_on_hz, kPeakRel * f.upper_cut_on_hz);
    EXPECT_NEAR(mn, f.sleeper_antiresonance_hz, kPeakRel * f.sleeper_antiresonance_hz);
  }
}

TEST(Track, PeakAtRailOnPadResonanceWhenSleeperIsBlocked) {
  // A very heavy sleeper layer (1e4 x the rail) blocks the sleeper: the upper peak tends to the
  // rail on the pad, sqrt(s_p/m_r)/2pi; the relative shift is ~ m_r/(2 m_s) ~ 5e-5 plus
  // O(eta^2) for eta = 0.01, so 1e-3 is safe.
  constexpr double kBlockedRel = 1e-3;
  TrackParameters p = TrackParameters::reference(PadPreset::kElastic);
  p.pad_loss_factor = 0.01;
  p.ballast_loss_factor = 0.01;
  p.sleeper_mass_per_length_kg_m = 1e4 * p.rail_mass_per_length_kg_m;
  const double f_pad = characteristicFrequencies(p).rail_on_pad_hz;
  const double peak = findReceptanceExtremum(p, 0.8 * f_pad, 1.2 * f_pad, true);
  EXPECT_NEAR(peak, f_pad, kBlockedRel * f_pad);
}

TEST(Track, UndampedLimitIsTheLimitOfSmallDamping) {
  // Root choice: at zero damping, below and above the cut-on frequencies, the receptance
  // equals the limit of vanishing hysteretic damping (continuity of the fourth-quadrant root).
  constexpr double kTinyEta = 1e-9;
  constexpr double kLimitRel = 1e-6;  // the change is O(eta) away from the singular points
  for (double f_hz : {20.0, 60.0, 120.0, 300.0, 550.0}) {
    TrackParameters p0 = TrackParameters::reference(PadPreset::kElastic);
    p0.pad_loss_factor = 0.0;
    p0.ballast_loss_factor = 0.0;
    TrackParameters pe = p0;
    pe.pad_loss_factor = kTinyEta;
    pe.ballast_loss_factor = kTinyEta;
    const Complex a0 = railReceptance(p0, 2 * pi * f_hz), ae = railReceptance(pe, 2 * pi * f_hz);
    EXPECT_LT(std::abs(a0 - ae), kLimitRel * std::abs(ae)) << f_hz << " Hz";
    // A passive structure dissipates (or radiates): Im alpha <= 0 with e^{+i omega t}.
    EXPECT_LE(a0.imag(), 0.0);
  }
}

TEST(Track, ViscousEqualsHystereticAtTheMatchFrequency) {
  constexpr double kMatchHz = 120.0;
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    const TrackParameters h = TrackParameters::reference(preset, TrackDamping::kHysteretic);
    const TrackParameters v = h.withViscousMatchedAt(kMatchHz);
    EXPECT_EQ(v.damping, TrackDamping::kViscous);
    const Complex ah = railReceptance(h, 2 * pi * kMatchHz), av = railReceptance(v, 2 * pi * kMatchHz);
    EXPECT_LT(std::abs(ah - av), kRoundOffRel * std::abs(ah));
    // Away from it they differ: viscous damping grows with frequency, so at 4x the match
    // frequency the viscous track dissipates more (|Im s| larger) than the hysteretic one.
    const double w4 = 2 * pi * 4 * kMatchHz;
    EXPECT_GT(v.padStiffness(w4).imag(), h.padStiffness(w4).imag());
    EXPECT_GT(std::abs(railReceptance(h, w4) - railReceptance(v, w4)), 1e-3 * std::abs(railReceptance(h, w4)));
    // fromTable's default viscous match is the sleeper anti-resonance.
    const TrackParameters vt = TrackParameters::reference(preset, TrackDamping::kViscous);
    const double fa = characteristicFrequencies(h).sleeper_antiresonance_hz;
    EXPECT_LT(std::abs(railReceptance(vt, 2 * pi * fa) - railReceptance(h, 2 * pi * fa)),
              kRoundOffRel * std::abs(railReceptance(h, 2 * pi * fa)));
  }
}

template <class F>
void expectFieldError(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no ValidationError for " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Track, BadInputIsRejectedNamingTheField) {
  const TrackParameters ok = TrackParameters::reference(PadPreset::kElastic);
  {
    TrackParameters p = ok;
    p.pad_stiffness_n_m2 = -1.0;
    expectFieldError([&] { railReceptance(p, 1.0); }, "track.pad_stiffness");
  }
  {
    TrackParameters p = ok;
    p.ballast_loss_factor = 2.5;
    expectFieldError([&] { p.validate(); }, "track.ballast_loss_factor");
  }
  {
    TrackParameters p = ok;
    p.pad_loss_factor = -0.1;
    expectFieldError([&] { p.validate(); }, "track.pad_loss_factor");
  }
  {
    TrackParameters p = ok;
    p.rail_mass_per_length_kg_m = std::numeric_limits<double>::quiet_NaN();
    expectFieldError([&] { characteristicFrequencies(p); }, "track.rail_mass_per_length");
  }
  {
    TrackParameters p = ok;
    p.rail_bending_stiffness_nm2 = std::numeric_limits<double>::infinity();
    expectFieldError([&] { p.validate(); }, "track.rail_bending_stiffness");
  }
  {
    TrackParameters p = ok;
    p.ballast_damping_ns_m2 = -5.0;
    expectFieldError([&] { p.validate(); }, "track.ballast_damping");
  }
  expectFieldError([&] { railReceptance(ok, std::numeric_limits<double>::quiet_NaN()); }, "omega");
  expectFieldError([&] { ok.withViscousMatchedAt(0.0); }, "track.viscous_match_frequency");
  expectFieldError([&] { parseTrackDamping("coulomb"); }, "track.damping");
  expectFieldError([&] { parsePadPreset("soft", "request.pad"); }, "request.pad");
  EXPECT_EQ(parsePadPreset(toString(PadPreset::kRigid)), PadPreset::kRigid);
  EXPECT_EQ(parseTrackDamping(toString(TrackDamping::kViscous)), TrackDamping::kViscous);
  // A table value breaking a rule is rejected when the struct is built from it.
  const ParameterTable bad = ParameterTable::reference().with("track.pad_stiffness_rigid", -3.0);
  expectFieldError([&] { TrackParameters::fromTable(bad, PadPreset::kRigid, TrackDamping::kHysteretic); },
                   "track.pad_stiffness");
}

}  // namespace
}  // namespace wheelset
