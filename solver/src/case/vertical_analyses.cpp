// The vertical analyses of a case: track receptance, coupled FRFs, response spectra and
// contact-force series. Each covers the case's pad preset; the CLI runs one case per preset.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/numerics/signal_analysis.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/vertical/vertical_characteristics.hpp"

namespace wheelset::analyses {

namespace {

// The running speed of the case: given (operating point speed), or that of its drive's
// operating point (the same speed the forced response excites the drive at).
double runningSpeed(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w) {
  if (c.operating_point == OperatingPointKind::kSpeed) return *c.speed_m_s;
  return resolveOperatingPoint(c, caseDriveBase(c, t, w)).speed_m_s;
}

nlohmann::json excitationJson(const AnalysisCase& c, const RoughnessLines& lines) {
  return {{"roughness", lines.provenance},
          {"speed_m_s", lines.speed_m_s},
          {"speed_kmh", lines.speed_m_s * 3.6},
          {"df_hz", lines.df_hz},
          {"lines", lines.frequency_hz.size()},
          {"roughness_rms_m", std::sqrt(lines.variance())},
          {"seed", c.seed},
          {"equal_phases", c.equal_phases}};
}

nlohmann::json rmsJson(const VerticalSpectra& s) {
  nlohmann::json j;
  for (VerticalOutput o : kVerticalOutputs)
    j[std::string(toString(o)) + "_" + std::string(unitOf(o))] = {s.rms(o, 0), s.rms(o, 1)};
  return j;
}

std::string padsName(const AnalysisCase& c) { return std::string(toString(c.pads)); }

// The models and excitation of a vertical analysis at the case's running speed.
struct VerticalSetup {
  ParameterTable table;
  WheelsetParameters wheelset;
  VerticalInteraction model;
  CaseExcitation excitation;
  VerticalSpectra spectra;
};
VerticalSetup verticalSetup(const AnalysisCase& c) {
  ParameterTable t = parameterTable(c);
  const WheelsetParameters w = caseWheelset(c, t);
  const VerticalInteraction m = caseVertical(c, t, w);
  CaseExcitation x = caseExcitation(c, runningSpeed(c, t, w));
  VerticalSpectra s = responseSpectra(m, x.lines, x.phases);
  return VerticalSetup{std::move(t), w, m, std::move(x), std::move(s)};
}

}  // namespace

AnalysisReport track(const AnalysisCase& c, const AnalysisOptions& o) {
  const ParameterTable t = parameterTable(c);
  const FrequencyGrid grid = gridFromOptions(o, kTrackGrid);
  const TrackParameters tp = TrackParameters::fromTable(t, c.pads, c.track_damping);
  const auto alpha = railReceptance(tp, grid);
  AnalysisReport r;
  ReportTable table{"rail_receptance_" + padsName(c), "/csv",
                    {"rail point receptance, " + padsName(c) + " pads, " + std::string(toString(c.track_damping)) + " damping"},
                    {{"frequency_hz", {}, {}}, {"amplitude_m_per_N", {}, {}}, {"phase_rad", {}, {}}}};
  for (std::size_t i = 0; i < grid.size(); ++i) {
    table.columns[0].values.push_back(grid[i]);
    table.columns[1].values.push_back(std::abs(alpha[i]));
    table.columns[2].values.push_back(std::arg(alpha[i]));
  }
  r.tables.push_back(std::move(table));
  const TrackFrequencies f = characteristicFrequencies(tp);
  r.summary = {{"case", c.toJson()},
               {"parameter_file", t.origin()},
               {"damping", std::string(toString(c.track_damping))},
               {"static_receptance_m_per_N", std::abs(railReceptance(tp, 0.0))},
               {"rail_on_pad_hz", f.rail_on_pad_hz},
               {"sleeper_on_ballast_hz", f.sleeper_on_ballast_hz},
               {"sleeper_antiresonance_hz", f.sleeper_antiresonance_hz},
               {"lower_cut_on_hz", f.lower_cut_on_hz},
               {"upper_cut_on_hz", f.upper_cut_on_hz}};
  return r;
}

AnalysisReport frf(const AnalysisCase& c, const AnalysisOptions& o) {
  const ParameterTable t = parameterTable(c);
  const WheelsetParameters w = caseWheelset(c, t);
  const FrequencyGrid grid = gridFromOptions(o, kFrfGrid);
  const VerticalInteraction m = caseVertical(c, t, w);
  // Excitations reported: equal roughness on both rails (sign +1) and opposite roughness (-1).
  ReportTable table{"vertical_frf_" + padsName(c), "/csv",
                    {m.description(), "per unit roughness amplitude (1 m) on both rails, equal or opposite"},
                    {{"frequency_hz", {}, {}}}};
  for (VerticalOutput out : kVerticalOutputs)
    for (const char* ex : {"equal", "opposite"})
      for (int wh = 1; wh <= 2; ++wh) {
        const std::string stem = std::string(toString(out)) + "_" + ex + "_wheel" + std::to_string(wh);
        table.columns.push_back({stem + "_amplitude_" + std::string(unitOf(out)) + "_per_m", {}, {}});
        table.columns.push_back({stem + "_phase_rad", {}, {}});
      }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const VerticalFrfPoint p = m.frf(2 * std::numbers::pi * grid[i]);
    table.columns[0].values.push_back(grid[i]);
    std::size_t col = 1;
    for (VerticalOutput out : kVerticalOutputs)
      for (double sign : {1.0, -1.0})
        for (int wh = 0; wh < 2; ++wh) {
          const Complex h = p[out](wh, 0) + sign * p[out](wh, 1);
          table.columns[col++].values.push_back(std::abs(h));
          table.columns[col++].values.push_back(std::arg(h));
        }
  }
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  const VerticalCharacteristics ch = characteristics(m);
  const bool rigid = c.pads == PadPreset::kRigid;
  r.summary = {{"case", c.toJson()},
               {"wheelset", wheelsetJson(w, t)},
               {"model", m.description()},
               {"contact_stiffness_n_m", m.contact().stiffness_n_m},
               {"bogie_bounce_hz", ch.bogie_bounce_hz},
               {"bogie_roll_hz", ch.bogie_roll_hz},
               {"wheelset_on_track_hz", ch.wheelset_on_track_hz},
               {"wheelset_on_track_published_hz",
                rigid ? published::kRigidOnTrackRigidPadsHz : published::kRigidOnTrackElasticPadsHz},
               {"rail_antiresonance_hz", ch.rail_antiresonance_hz},
               {"rail_antiresonance_closed_form_hz", ch.rail_antiresonance_closed_form_hz},
               {"rail_antiresonance_published_hz",
                rigid ? published::kRailAntiResonanceRigidPadsHz : published::kRailAntiResonanceElasticPadsHz}};
  return r;
}

AnalysisReport spectra(const AnalysisCase& c, const AnalysisOptions&) {
  const VerticalSetup v = verticalSetup(c);
  const VerticalSpectra& s = v.spectra;
  ReportTable table{"vertical_spectra_" + padsName(c), "/csv",
                    {s.description, "one-sided line amplitudes: x(t) = sum |X| cos(2 pi f t + phase)"},
                    {{"frequency_hz", s.frequency_hz, {}}, {"roughness_amplitude_m", v.excitation.lines.amplitude_m, {}}}};
  for (VerticalOutput out : kVerticalOutputs)
    for (int wh = 0; wh < 2; ++wh) {
      const std::string stem = std::string(toString(out)) + "_wheel" + std::to_string(wh + 1);
      ReportColumn amp{stem + "_amplitude_" + std::string(unitOf(out)), {}, {}}, ph{stem + "_phase_rad", {}, {}};
      for (const Complex& x : s.at(out, wh)) {
        amp.values.push_back(std::abs(x));
        ph.values.push_back(std::arg(x));
      }
      table.columns.push_back(std::move(amp));
      table.columns.push_back(std::move(ph));
    }
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  // The linear model assumes permanent contact: say how often a Gaussian load would lose it.
  const double q0 = v.model.staticWheelLoad();
  const double loss1 = gaussianContactLossFraction(q0, s.rms(VerticalOutput::kContactForce, 0));
  const double loss2 = gaussianContactLossFraction(q0, s.rms(VerticalOutput::kContactForce, 1));
  r.summary = {{"case", c.toJson()},
               {"wheelset", wheelsetJson(v.wheelset, v.table)},
               {"excitation", excitationJson(c, v.excitation.lines)},
               {"model", v.model.description()},
               {"rms", rmsJson(s)},
               {"contact_loss_fraction_gaussian", {loss1, loss2}}};
  warnContactLoss(r, padsName(c) + " pads (Gaussian estimate)", loss1, loss2);
  return r;
}

AnalysisReport forces(const AnalysisCase& c, const AnalysisOptions& o) {
  const TimeGrid grid{o.number("sample-rate", kForcesSampleRate_hz), o.number("duration", kForcesDuration_s)};
  namingAsTyped([&] { grid.validate(); },
                {{"time.sample_rate", o.field("sample-rate")}, {"time.duration", o.field("duration")}});
  // The synthesis needs every line below the Nyquist frequency: said here in the user's names.
  require(c.max_frequency_hz < grid.sample_rate_hz / 2, o.field("sample-rate"), grid.sample_rate_hz,
          o.field("sample-rate") + " > 2 case.max_frequency_hz (= " + formatValue(2 * c.max_frequency_hz) +
              " Hz: every roughness line below the Nyquist frequency)");
  const VerticalSetup v = verticalSetup(c);
  const ContactForceSeries q = contactForceSeries(v.spectra, v.model.staticWheelLoad(), grid);
  ReportTable table{"contact_forces_" + padsName(c), "/csv", {v.spectra.description},
                    {{"time_s", {}, {}}, {"q1_n", q.wheel1_n, {}}, {"q2_n", q.wheel2_n, {}}}};
  for (std::size_t i = 0; i < q.wheel1_n.size(); ++i)
    table.columns[0].values.push_back(static_cast<double>(i) / grid.sample_rate_hz);
  nlohmann::json wheels = nlohmann::json::array();
  for (int wh = 0; wh < 2; ++wh) {
    const std::vector<double>& x = wh == 0 ? q.wheel1_n : q.wheel2_n;
    wheels.push_back({{"mean_n", mean(x)},
                      {"rms_variation_n", rmsVariation(x)},
                      {"min_n", q.loss[wh].min_load_n},
                      {"max_n", *std::max_element(x.begin(), x.end())},
                      {"loss_of_contact_fraction", q.loss[wh].fraction}});
  }
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  r.summary = {{"case", c.toJson()},
               {"wheelset", wheelsetJson(v.wheelset, v.table)},
               {"excitation", excitationJson(c, v.excitation.lines)},
               {"sample_rate_hz", grid.sample_rate_hz},
               {"duration_s", grid.duration_s},
               {"model", v.model.description()},
               {"wheels", wheels}};
  warnContactLoss(r, padsName(c) + " pads", q.loss[0].fraction, q.loss[1].fraction);
  return r;
}

}  // namespace wheelset::analyses
