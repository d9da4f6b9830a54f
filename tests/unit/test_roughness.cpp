// Roughness spectra, line conversion, phases and time synthesis (MODEL.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <unsupported/Eigen/FFT>

#include "dft_error_bound.hpp"
#include "wheelset/vertical/roughness.hpp"
#include "wheelset/numerics/time_synthesis.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

constexpr double kReferenceSpeedMS = 71.4 / 3.6;  // thesis: speed limit of the traction characteristic

template <class F>
void expectFieldContains(F&& f, const std::string& field_part) {
  try {
    f();
    ADD_FAILURE() << "no ValidationError for " << field_part;
  } catch (const ValidationError& e) {
    EXPECT_NE(e.field().find(field_part), std::string::npos) << e.what();
  }
}

TEST(Roughness, ReferenceTableLoadsInMetresAndSkipsEmptyCells) {
  const RoughnessSpectrum m = RoughnessSpectrum::reference("CNOSSOS_M_dB");
  const RoughnessSpectrum iso = RoughnessSpectrum::reference("ISO3095_limit_dB");
  EXPECT_EQ(m.wavelength_m.size(), 35u);   // 2000 mm .. 0.8 mm, every cell filled
  EXPECT_EQ(iso.wavelength_m.size(), 22u); // 400 mm .. 3.15 mm
  EXPECT_DOUBLE_EQ(m.wavelength_m.front(), 2.0);
  EXPECT_DOUBLE_EQ(m.level_db.front(), 35.0);
  EXPECT_DOUBLE_EQ(iso.wavelength_m.front(), 0.4);
  EXPECT_NE(m.provenance.find("CNOSSOS_M_dB"), std::string::npos);
}

TEST(Roughness, IsolatedBandLinesCarryTheBandRms) {
  // One band alone has the exact edges lambda_c 2^(+-1/6). The number of lines in it is
  // Delta f/df within +-1, so sum a^2/2 = r^2 within r^2 df/Delta f (one line's share).
  const RoughnessSpectrum ref = RoughnessSpectrum::reference("CNOSSOS_M_dB");
  const LineGrid grid{0.05, 30000.0};
  for (std::size_t b = 0; b < ref.wavelength_m.size(); b += 5) {
    RoughnessSpectrum one;
    one.wavelength_m = {ref.wavelength_m[b]};
    one.level_db = {ref.level_db[b]};
    const RoughnessLines l = bandLines(one, kReferenceSpeedMS, grid);
    const double f_lo = kReferenceSpeedMS / (ref.wavelength_m[b] * std::pow(2.0, 1.0 / 6.0));
    const double f_hi = kReferenceSpeedMS / (ref.wavelength_m[b] * std::pow(2.0, -1.0 / 6.0));
    const double r = 1e-6 * std::pow(10.0, ref.level_db[b] / 20.0);
    const double tol = r * r * grid.df_hz / (f_hi - f_lo);  // one-line quantisation
    double var = 0.0;
    for (std::size_t n = 0; n < l.frequency_hz.size(); ++n) {
      if (l.amplitude_m[n] == 0.0) continue;
      EXPECT_GE(l.frequency_hz[n], f_lo - 1e-9);
      EXPECT_LT(l.frequency_hz[n], f_hi + 1e-9);
      var += 0.5 * l.amplitude_m[n] * l.amplitude_m[n];
    }
    EXPECT_NEAR(var, r * r, tol) << "band " << ref.wavelength_m[b] << " m";
  }
}

TEST(Roughness, WholeTableVarianceIsTheSumOfBandVariances) {
  // Adjacent bands share edges, so no line is counted twice and none is lost: the total is
  // sum r_b^2 within the quantisation bound sum r_b^2 df/Delta f_b.
  const RoughnessSpectrum ref = RoughnessSpectrum::reference("CNOSSOS_M_dB");
  const LineGrid grid{0.1, 30000.0};
  const RoughnessLines l = bandLines(ref, kReferenceSpeedMS, grid);
  double expected = 0.0, tol = 0.0;
  for (std::size_t b = 0; b < ref.wavelength_m.size(); ++b) {
    const double r = ref.bandRms(b);
    const double df_band = kReferenceSpeedMS / ref.wavelength_m[b] * (std::pow(2.0, 1.0 / 6.0) - std::pow(2.0, -1.0 / 6.0));
    expected += r * r;
    tol += 2.0 * r * r * grid.df_hz / df_band;  // factor 2: nominal edges move by < 1 %
  }
  EXPECT_NEAR(l.variance(), expected, tol);
}

// Analytic integral of the ERRI B176 PSD over [w1, w2] (partial fractions).
double erriVariance(const ErriB176Psd& p, double w1, double w2) {
  const double wc = p.omega_c_rad_m, wr = p.omega_r_rad_m;
  auto prim = [&](double w) { return std::atan(w / wr) / wr - std::atan(w / wc) / wc; };
  return p.a_v_m_rad * wc * wc / (wc * wc - wr * wr) * (prim(w2) - prim(w1));
}

TEST(Roughness, PsdLinesIntegrateToTheAnalyticVariance) {
  const ErriB176Psd psd;
  const double v = kReferenceSpeedMS;
  const LineGrid grid{0.002, 20.0};
  const RoughnessLines l = psdLines(psd, v, grid, 2.0);  // 2 m < lambda <= 50 m
  const double w1 = 2 * pi / 50.0, w2 = 2 * pi / 2.0;
  const double expected = erriVariance(psd, w1, w2);
  // Lines are rectangles of width df: the ends of the range are quantised to one line, so
  // the error is at most df (S_f(f1) + S_f(f2)) (the midpoint error O(df^2) is far smaller).
  auto s_f = [&](double f) { return psd.psd(2 * pi * f / v) * 2 * pi / v; };
  const double tol = grid.df_hz * (s_f(v / 50.0) + s_f(v / 2.0));
  EXPECT_NEAR(l.variance(), expected, tol);
  EXPECT_LT(tol, 0.02 * expected);  // the check is meaningful
}

TEST(Roughness, ReferenceExcitationTakesEachLineFromOneSource) {
  const RoughnessExcitation e = RoughnessExcitation::reference();
  const LineGrid grid{0.2, 1000.0};
  const RoughnessLines all = roughnessLines(e, kReferenceSpeedMS, grid);
  const RoughnessLines b = bandLines(e.bands, kReferenceSpeedMS, grid, 2.0);
  const RoughnessLines p = psdLines(e.long_waves, kReferenceSpeedMS, grid, 2.0);
  ASSERT_EQ(all.amplitude_m.size(), 5000u);
  for (std::size_t n = 0; n < all.amplitude_m.size(); ++n) {
    EXPECT_FALSE(b.amplitude_m[n] > 0.0 && p.amplitude_m[n] > 0.0) << all.frequency_hz[n];
    EXPECT_DOUBLE_EQ(all.amplitude_m[n], b.amplitude_m[n] + p.amplitude_m[n]);
    const double lambda = kReferenceSpeedMS / all.frequency_hz[n];
    if (lambda <= 2.0) {
      EXPECT_EQ(p.amplitude_m[n], 0.0);
    } else if (lambda <= 50.0) {
      EXPECT_GT(p.amplitude_m[n], 0.0);
    }
  }
  EXPECT_NE(all.provenance.find("ERRI"), std::string::npos);
  EXPECT_NE(all.provenance.find("CNOSSOS_M_dB"), std::string::npos);
}

TEST(Roughness, PhasesMatchGoldenValues) {
  // Golden values, obtained once from this code (x86-64, g++ 12) for seed 42 and 20000 lines:
  // they pin the mt19937_64 stream (fully specified by the standard) and our mapping of its
  // 64-bit outputs to [-pi, pi) on every platform; rail 2 is drawn after all of rail 1's lines.
  // A changed draw order, mapping or generator fails here, not only a changed seed.
  // The mapping is exact up to -pi + 2 pi u, where a fused multiply-add may change the last
  // bit: EXPECT_DOUBLE_EQ (4 ulp).
  std::mt19937_64 standard;  // default seed 5489: the standard fixes its 10000th output
  standard.discard(9999);
  EXPECT_EQ(standard(), 9981545732273789042ULL);
  EXPECT_DOUBLE_EQ(phaseFromBits(std::uint64_t{1} << 63), 0.0);
  EXPECT_DOUBLE_EQ(phaseFromBits(0x0123456789abcdefULL), -3.1136673855578842);
  const RailPhases a = drawPhases(20000, {42, false});
  ASSERT_EQ(a.rail1_rad.size(), 20000u);
  ASSERT_EQ(a.rail2_rad.size(), 20000u);
  struct Golden {
    std::size_t line;
    double rail1, rail2;
  };
  for (const Golden& g : {Golden{0, 1.6031894957055357, -0.37474635222249031},
                          Golden{1, 0.87356001110453274, -2.3028888777317906},
                          Golden{2, 1.5842750206158476, -0.83365533895664656},
                          Golden{9999, 0.089807751063570418, -2.6105626790464989},
                          Golden{19999, -3.0738253552063739, 0.61793752094258192}}) {
    EXPECT_DOUBLE_EQ(a.rail1_rad[g.line], g.rail1) << "rail 1, line " << g.line;
    EXPECT_DOUBLE_EQ(a.rail2_rad[g.line], g.rail2) << "rail 2, line " << g.line;
  }
}

TEST(Roughness, PhasesAreSeededPortableAndUniform) {
  const RailPhases a = drawPhases(20000, {42, false});
  const RailPhases b = drawPhases(20000, {42, false});
  const RailPhases c = drawPhases(20000, {43, false});
  const RailPhases eq = drawPhases(20000, {42, true});
  EXPECT_EQ(a.rail1_rad, b.rail1_rad);
  EXPECT_EQ(a.rail2_rad, b.rail2_rad);
  EXPECT_NE(a.rail1_rad, c.rail1_rad);
  EXPECT_NE(a.rail1_rad, a.rail2_rad);
  EXPECT_EQ(eq.rail1_rad, eq.rail2_rad);
  EXPECT_EQ(eq.rail1_rad, a.rail1_rad);  // rail 1 does not depend on the option
  EXPECT_DOUBLE_EQ(phaseFromBits(0), -pi);
  EXPECT_LT(phaseFromBits(~std::uint64_t{0}), pi);
  // Uniform on [-pi, pi): mean 0, variance pi^2/3. 5 standard errors of the estimates.
  double mean = 0.0, m2 = 0.0;
  for (double v : a.rail1_rad) {
    EXPECT_GE(v, -pi);
    EXPECT_LT(v, pi);
    mean += v;
    m2 += v * v;
  }
  const double n = static_cast<double>(a.rail1_rad.size());
  mean /= n;
  m2 /= n;
  const double sigma = pi / std::sqrt(3.0);
  EXPECT_NEAR(mean, 0.0, 5.0 * sigma / std::sqrt(n));
  // Var of phi^2 for uniform: E phi^4 - (E phi^2)^2 = pi^4/5 - pi^4/9.
  EXPECT_NEAR(m2, pi * pi / 3.0, 5.0 * std::sqrt(pi * pi * pi * pi * (1.0 / 5 - 1.0 / 9) / n));
}

TEST(Roughness, FftOfSynthesisReproducesTheLineSpectrum) {
  // Reference excitation at 71.4 km/h, df = 0.2 Hz, 5 s at 10 kHz (one period: T df = 1).
  const RoughnessLines l = roughnessLines(RoughnessExcitation::reference(), kReferenceSpeedMS, {0.2, 1000.0});
  const RailPhases ph = drawPhases(l.frequency_hz.size(), {7, false});
  const std::vector<Complex> z(l.amplitude_m.begin(), l.amplitude_m.end());
  const TimeGrid tg{10000.0, 5.0};
  const std::vector<double> x = synthesise(l.frequency_hz, z, ph.rail1_rad, 0.0, tg);
  const std::size_t n = tg.samples();
  ASSERT_EQ(x.size(), n);
  // Route 1: Eigen FFT of the series; 2|X_m|/N is the one-sided amplitude at bin m.
  Eigen::FFT<double> fft;
  std::vector<Complex> spec;
  fft.fwd(spec, x);
  const double a_max = *std::max_element(l.amplitude_m.begin(), l.amplitude_m.end());
  // Round-off of an N = 5e4 point transform relative to the largest line.
  constexpr double kFftRel = 1e-9;
  double off_line = 0.0;
  for (std::size_t m = 1; m < n / 2; ++m) {
    const double amp = 2.0 * std::abs(spec[m]) / static_cast<double>(n);
    if (m <= l.frequency_hz.size()) {
      const std::size_t i = m - 1;  // f_i = m / T
      EXPECT_NEAR(amp, l.amplitude_m[i], kFftRel * a_max) << l.frequency_hz[i];
      if (l.amplitude_m[i] > 1e-3 * a_max) {
        EXPECT_NEAR(std::remainder(std::arg(spec[m]) - ph.rail1_rad[i], 2 * pi), 0.0, 1e-6);
      }
    } else {
      off_line = std::max(off_line, amp);
    }
  }
  EXPECT_LT(off_line, kFftRel * a_max);
  // Route 2: direct DFT sums at a few lines (no FFT library), including the seam and the PSD.
  for (std::size_t i : {0ul, 9ul, 48ul, 49ul, 50ul, 400ul, 4999ul}) {
    Complex acc(0.0, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      acc += x[k] * std::polar(1.0, -2.0 * pi * l.frequency_hz[i] * static_cast<double>(k) / tg.sample_rate_hz);
    }
    EXPECT_NEAR(2.0 * std::abs(acc) / static_cast<double>(n), l.amplitude_m[i], kFftRel * a_max) << i;
  }
}

TEST(Roughness, FftPhasorAndDirectSynthesisAgree) {
  // Complex amplitudes (the arg Z term), a mean, on-bin and off-bin line sets.
  std::vector<double> f_on, f_off;
  std::vector<Complex> z;
  for (int i = 1; i <= 120; ++i) {
    f_on.push_back(2.0 * i);
    f_off.push_back(2.0 * i + 0.37);
    z.push_back(std::polar(1.0 / i, 0.1 * i));
  }
  const std::vector<double> phi = drawPhases(f_on.size(), {3, false}).rail1_rad;
  const TimeGrid tg{1000.0, 2.0};
  double zsum = 0.0;
  for (const Complex& v : z) zsum += std::abs(v);
  constexpr double kMean = 1e5;  // a static wheel load, N
  // FFT vs direct: both exact, differences are round-off of a 2000-point sum.
  constexpr double kAgreeRel = 1e-11;
  const auto xf = synthesise(f_on, z, phi, kMean, tg, SynthesisMethod::kFft);
  const auto xd = synthesise(f_on, z, phi, kMean, tg, SynthesisMethod::kDirect);
  const auto xp_on = synthesise(f_on, z, phi, kMean, tg, SynthesisMethod::kPhasorRecursion);
  EXPECT_EQ(synthesise(f_on, z, phi, kMean, tg), xf);  // auto picks the FFT on bins
  const auto xp = synthesise(f_off, z, phi, kMean, tg);  // auto: phasor recursion off bins
  const auto xd_off = synthesise(f_off, z, phi, kMean, tg, SynthesisMethod::kDirect);
  for (std::size_t k = 0; k < xf.size(); ++k) {
    EXPECT_NEAR(xf[k], xd[k], kAgreeRel * (zsum + kMean));
    EXPECT_NEAR(xp_on[k], xd[k], kAgreeRel * (zsum + kMean));
    EXPECT_NEAR(xp[k], xd_off[k], kAgreeRel * (zsum + kMean));
  }
  EXPECT_THROW(synthesise(f_off, z, phi, kMean, tg, SynthesisMethod::kFft), ValidationError);
}

TEST(Roughness, AutoSynthesisUsesTheFftOnBinsAtAPrimeRecordLength) {
  // 2017 samples (a prime) over 2 s, lines on the bins: kAuto takes the inverse FFT (Bluestein
  // here) rather than the phasor recursion, and it agrees with the sum of cosines.
  std::vector<double> f;
  std::vector<Complex> z;
  for (int i = 1; i <= 120; ++i) {
    f.push_back(2.0 * i);
    z.push_back(std::polar(1.0 / i, 0.1 * i));
  }
  const std::vector<double> phi = drawPhases(f.size(), {5, false}).rail1_rad;
  const TimeGrid tg{1008.5, 2.0};
  ASSERT_EQ(tg.samples(), 2017u);
  ASSERT_TRUE(usesBluestein(tg.samples()));
  constexpr double kMean = 1e5;  // a static wheel load, N
  const auto xf = synthesise(f, z, phi, kMean, tg, SynthesisMethod::kFft);
  EXPECT_EQ(synthesise(f, z, phi, kMean, tg), xf);
  const auto xd = synthesise(f, z, phi, kMean, tg, SynthesisMethod::kDirect);
  // FFT: per sample at most its normwise error, bound * sqrt(N) * ||X||. The sum of cosines: each
  // line's phase f t rounded relative to its f T cycles and its cosine rounded,
  // |Z| (2 pi f T + 2) u, and each of its additions onto the mean rounded, u (mean + sum |Z|).
  constexpr double kU = std::numeric_limits<double>::epsilon() / 2;
  double zsum = 0.0, z2 = 0.0, phase_error = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    zsum += std::abs(z[i]);
    z2 += std::norm(z[i]);
    phase_error += std::abs(z[i]) * (2.0 * pi * f[i] * tg.duration_s + 2.0) * kU;
  }
  const double n = static_cast<double>(tg.samples());
  const double kTolerance = dftErrorBound(tg.samples()) * std::sqrt(n * z2) + phase_error +
                            static_cast<double>(f.size() + 1) * kU * (kMean + zsum);
  for (std::size_t k = 0; k < xf.size(); ++k) EXPECT_NEAR(xf[k], xd[k], kTolerance) << k;
}

TEST(Roughness, SeedsAndEqualPhaseOptionInTheSeries) {
  const RoughnessLines l = roughnessLines(RoughnessExcitation::reference(), kReferenceSpeedMS, {1.0, 400.0});
  const std::vector<Complex> z(l.amplitude_m.begin(), l.amplitude_m.end());
  const TimeGrid tg{1000.0, 1.0};
  auto series = [&](PhaseOptions o, int rail) {
    const RailPhases p = drawPhases(l.frequency_hz.size(), o);
    return synthesise(l.frequency_hz, z, rail == 1 ? p.rail1_rad : p.rail2_rad, 0.0, tg);
  };
  EXPECT_EQ(series({11, false}, 1), series({11, false}, 1));
  EXPECT_NE(series({11, false}, 1), series({12, false}, 1));
  EXPECT_NE(series({11, false}, 1), series({11, false}, 2));
  EXPECT_EQ(series({11, true}, 1), series({11, true}, 2));
}

TEST(Roughness, BadInputIsRejectedNamingTheField) {
  const std::string not_monotone = "wavelength_mm,L_dB\n100,1\n200,2\n150,3\n";
  expectFieldContains([&] { RoughnessSpectrum::parseCsv(not_monotone, "L_dB", "t.csv"); },
                      "roughness.wavelength[2]");
  const std::string nan_level = "# c\nwavelength_mm,L_dB\n100,1\n80,nan\n";
  expectFieldContains([&] { RoughnessSpectrum::parseCsv(nan_level, "L_dB", "t.csv"); }, "t.csv:4 L_dB");
  const std::string garbage = "wavelength_mm,L_dB\n100,abc\n";
  expectFieldContains([&] { RoughnessSpectrum::parseCsv(garbage, "L_dB", "t.csv"); }, "t.csv:2 L_dB");
  expectFieldContains([&] { RoughnessSpectrum::parseCsv(garbage, "M_dB", "t.csv"); }, "t.csv:1 M_dB");
  expectFieldContains([&] { RoughnessSpectrum::parseCsv("wavelength_mm,L_dB\n100,1,2\n", "L_dB", "t.csv"); },
                      "t.csv:2 L_dB");
  RoughnessSpectrum empty;
  expectFieldContains([&] { empty.validate(); }, "roughness.wavelength");
  RoughnessSpectrum nan_direct{{0.1, 0.08}, {1.0, std::numeric_limits<double>::quiet_NaN()}, ""};
  expectFieldContains([&] { nan_direct.validate(); }, "roughness.level[1]");
  const RoughnessSpectrum ok = RoughnessSpectrum::reference("CNOSSOS_E_dB");
  expectFieldContains([&] { bandLines(ok, 0.0, {1.0, 100.0}); }, "speed");
  expectFieldContains([&] { psdLines(ErriB176Psd{}, -3.0, {1.0, 100.0}); }, "speed");
  expectFieldContains([&] { bandLines(ok, 10.0, {0.0, 100.0}); }, "lines.df");
  expectFieldContains([&] { bandLines(ok, 10.0, {-1.0, 100.0}); }, "lines.df");
  expectFieldContains([&] { bandLines(ok, 10.0, {std::numeric_limits<double>::quiet_NaN(), 100.0}); }, "lines.df");
  const TimeGrid tg{1000.0, 1.0};
  expectFieldContains([&] { synthesise({}, {}, {}, 0.0, tg); }, "lines.frequency");
  expectFieldContains([&] { synthesise({2.0, 1.0}, {1.0, 1.0}, {0.0, 0.0}, 0.0, tg); }, "lines.frequency[0]");
  expectFieldContains([&] { synthesise({1.0, 1.0}, {1.0, 1.0}, {0.0, 0.0}, 0.0, tg); }, "lines.frequency[0]");
  expectFieldContains([&] { synthesise({1.0, 600.0}, {1.0, 1.0}, {0.0, 0.0}, 0.0, tg); }, "lines.frequency[1]");
  expectFieldContains([&] { synthesise({1.0}, {1.0, 1.0}, {0.0}, 0.0, tg); }, "lines.amplitude");
  expectFieldContains([&] { synthesise({1.0}, {1.0}, {0.0}, 0.0, TimeGrid{1000.0, 0.0}); }, "time.duration");
  expectFieldContains([&] { synthesise({1.0}, {1.0}, {0.0}, 0.0, TimeGrid{-1.0, 1.0}); }, "time.sample_rate");
  ErriB176Psd bad_psd;
  bad_psd.max_wavelength_m = 0.5;
  expectFieldContains([&] { bad_psd.validate(); }, "erri.max_wavelength");
}

}  // namespace
}  // namespace wheelset
