// The model side of the identification: the predicted counterpart of every row of a measurement
// at one analysis case (identification.hpp, "Models per kind").
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/extremum.hpp"
#include "wheelset/optimiser/identification.hpp"
#include "wheelset/wheelset/torsion_model.hpp"
#include "wheelset/vertical/track.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset::optimiser {

namespace {

using std::numbers::pi;

// H -> the file's quantity: receptance H, mobility i w H, accelerance -w^2 H.
Complex inQuantity(FrfQuantity q, double f_hz, Complex h) {
  const double w = 2 * pi * f_hz;
  switch (q) {
    case FrfQuantity::kReceptance: return h;
    case FrfQuantity::kMobility: return Complex(0, w) * h;
    case FrfQuantity::kAccelerance: return -w * w * h;
  }
  return h;
}

std::vector<double> frequencies(const Measurement& m) {
  std::vector<double> f;
  for (const FrfPoint& p : m.frf) f.push_back(p.frequency_hz);
  return f;
}

std::vector<Complex> railPrediction(const AnalysisCase& c, const ParameterTable& t, const Measurement& m) {
  const TrackParameters track = TrackParameters::fromTable(t, m.spec.pads.value_or(c.pads), c.track_damping);
  std::vector<Complex> out;
  for (const FrfPoint& p : m.frf) out.push_back(inQuantity(m.quantity, p.frequency_hz, railReceptance(track, 2 * pi * p.frequency_hz)));
  return out;
}

std::vector<Complex> column(const ReceptanceTable& r, const Measurement& m) {
  std::vector<Complex> out;
  for (std::size_t i = 0; i < m.frf.size(); ++i)
    out.push_back(inQuantity(m.quantity, m.frf[i].frequency_hz, r.columns.at(0).at(i)));
  return out;
}

std::vector<Complex> torsionPrediction(const AnalysisCase& c, const WheelsetParameters& w, const Measurement& m) {
  const TorsionModel model(w);
  std::vector<Probe> probes;
  for (const Probe& p : model.standardProbes())
    if (p.name == m.spec.probe) probes.push_back(p);
  return column(model.modalReceptance(FrequencyGrid(frequencies(m), m.origin + " frequency_hz"), c.elastic_modes, probes), m);
}

std::vector<Complex> bendingPrediction(const AnalysisCase& c, const WheelsetParameters& w, const Measurement& m) {
  const BendingModel model(w, /*with_axle_boxes=*/false);
  std::vector<Probe> probes;
  for (const Probe& p : model.wheelProbes())
    if (p.name == m.spec.probe) probes.push_back(p);
  const auto loads = m.spec.antisymmetric ? model.antisymmetricLoad() : model.symmetricLoad();
  return column(model.modalReceptance(FrequencyGrid(frequencies(m), m.origin + " frequency_hz"), c.elastic_modes, loads, probes), m);
}

// Elastic natural frequencies (Hz) of a chain, lowest first.
template <class Model>
std::vector<double> elasticFrequencies(const Model& model, int count) {
  std::vector<double> f;
  for (const ChainMode& mode : model.modes(count))
    if (!mode.rigid) f.push_back(mode.frequencyHz());
  return f;
}

// Vertical characteristic frequencies of one pad preset, located as in vertical_characteristics.cpp
// with the tighter tolerance kLocatedFrequencyToleranceHz; computed on first use.
class VerticalFrequencies {
 public:
  VerticalFrequencies(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w, PadPreset pads)
      : case_(c), table_(t), wheelset_(w) {
    case_.pads = pads;
  }
  double get(const std::string& q) {
    const TrackParameters track = TrackParameters::fromTable(table_, case_.pads, case_.track_damping);
    const TrackFrequencies tf = characteristicFrequencies(track);
    if (q == "sleeper_antiresonance") return tf.sleeper_antiresonance_hz;
    if (q == "rail_cut_on_lower") return tf.lower_cut_on_hz;
    if (q == "rail_cut_on_upper") return tf.upper_cut_on_hz;
    if (q == "rail_antiresonance")
      return findReceptanceExtremum(track, tf.lower_cut_on_hz, tf.upper_cut_on_hz, false, 400, kLocatedFrequencyToleranceHz);
    if (!model_) model_.emplace(caseVertical(case_, table_, wheelset_));
    const VerticalInteraction& m = *model_;
    auto response = [&m](VerticalOutput o, double sign) {
      return [&m, o, sign](double f) {
        const Eigen::Matrix2cd h = m.frf(2 * pi * f)[o];
        return std::abs(h(0, 0) + sign * h(0, 1));
      };
    };
    constexpr int kScan = 400;  // as vertical_characteristics.cpp
    if (q == "bogie_bounce")
      return locateExtremum(response(VerticalOutput::kBogieAboveWheels, 1.0), 1.0, 10.0, true, kScan, kLocatedFrequencyToleranceHz);
    if (q == "bogie_roll")
      return locateExtremum(response(VerticalOutput::kBogieAboveWheels, -1.0), 1.0, 10.0, true, kScan, kLocatedFrequencyToleranceHz);
    // wheelset_on_track
    return locateExtremum(response(VerticalOutput::kContactForce, 1.0), 15.0, 100.0, true, kScan, kLocatedFrequencyToleranceHz);
  }

 private:
  AnalysisCase case_;
  const ParameterTable& table_;
  const WheelsetParameters& wheelset_;
  std::optional<VerticalInteraction> model_;
};

std::vector<Complex> frequencyPrediction(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w,
                                         const Measurement& m) {
  std::optional<std::vector<double>> torsion, bending, bending_boxes;
  std::map<PadPreset, VerticalFrequencies> vertical;
  std::vector<Complex> out;
  for (const FrequencyTarget& target : m.frequencies) {
    const std::string& q = target.quantity;
    auto nth = [&](std::optional<std::vector<double>>& cache, auto make, std::size_t n) {
      if (!cache) cache = make();
      require(cache->size() > n, m.origin + ":" + std::to_string(target.line) + " " + q, static_cast<double>(n + 1),
              "the model has this many elastic modes");
      return (*cache)[n];
    };
    double v = 0;
    if (q.rfind("torsion_", 0) == 0) {
      v = nth(torsion, [&] { return elasticFrequencies(TorsionModel(w), 2); }, q.back() == '1' ? 0 : 1);
    } else if (q.rfind("bending_axle_boxes_", 0) == 0) {
      v = nth(bending_boxes, [&] { return elasticFrequencies(BendingModel(w, true), 2); }, q.back() == '1' ? 0 : 1);
    } else if (q.rfind("bending_", 0) == 0) {
      v = nth(bending, [&] { return elasticFrequencies(BendingModel(w, false), 2); }, q.back() == '1' ? 0 : 1);
    } else {
      PadPreset pads = c.pads;
      std::string base = q;
      for (PadPreset p : {PadPreset::kElastic, PadPreset::kRigid}) {
        std::string suffix = "_";  // built by append: g++ 12 warns falsely (-Wrestrict) on "_" + string
        suffix += toString(p);
        if (q.size() > suffix.size() && q.compare(q.size() - suffix.size(), suffix.size(), suffix) == 0) {
          pads = p;
          base = q.substr(0, q.size() - suffix.size());
        }
      }
      auto it = vertical.find(pads);
      if (it == vertical.end()) it = vertical.emplace(pads, VerticalFrequencies(c, t, w, pads)).first;
      v = it->second.get(base);
    }
    out.emplace_back(v, 0.0);
  }
  return out;
}

std::vector<Complex> accelerationPrediction(const AnalysisCase& c, const Measurement& m) {
  std::map<double, CaseEvaluation> by_speed;
  CaseEvaluator evaluator;
  const std::vector<CaseOutput> outputs = {CaseOutput::kAxleBoxAccelerationWheel1Rms,
                                           CaseOutput::kAxleBoxAccelerationWheel2Rms};
  std::vector<Complex> out;
  for (const AccelerationTarget& a : m.accelerations) {
    auto it = by_speed.find(a.speed_m_s);
    if (it == by_speed.end()) {
      AnalysisCase at = c;
      at.operating_point = OperatingPointKind::kSpeed;
      at.creepage_ratio.reset();
      at.speed_m_s = a.speed_m_s;
      it = by_speed.emplace(a.speed_m_s, evaluator.evaluate(at, outputs)).first;
    }
    out.emplace_back(it->second.values.at(info(outputs[a.wheel - 1]).name), 0.0);
  }
  return out;
}

// One evaluation per pads preset of the rows, on the case itself. The evaluator is per thread
// (it is not thread-safe) and kept between points: it reuses the vertical loads when only drive
// fields change (the damping degrees), which never changes a result (case_evaluation.hpp).
std::vector<Complex> outputPrediction(const AnalysisCase& c, const Measurement& m) {
  thread_local CaseEvaluator evaluator;
  std::map<PadPreset, std::vector<CaseOutput>> wanted;
  for (const OutputTarget& o : m.outputs) wanted[o.pads].push_back(parseCaseOutput(o.output));
  std::map<PadPreset, CaseEvaluation> by_pads;
  for (const auto& [pads, outputs] : wanted) {
    AnalysisCase at = c;
    at.pads = pads;
    by_pads.emplace(pads, evaluator.evaluate(at, outputs));
  }
  std::vector<Complex> out;
  for (const OutputTarget& o : m.outputs) out.emplace_back(by_pads.at(o.pads).values.at(o.output), 0.0);
  return out;
}

}  // namespace

std::vector<Complex> predict(const AnalysisCase& c, const Measurement& m) {
  c.validate();
  switch (m.spec.kind) {
    case MeasurementKind::kRailReceptance: return railPrediction(c, parameterTable(c), m);
    case MeasurementKind::kTorsionReceptance: {
      const ParameterTable t = parameterTable(c);
      return torsionPrediction(c, caseWheelset(c, t), m);
    }
    case MeasurementKind::kBendingReceptance: {
      const ParameterTable t = parameterTable(c);
      return bendingPrediction(c, caseWheelset(c, t), m);
    }
    case MeasurementKind::kNaturalFrequencies: {
      const ParameterTable t = parameterTable(c);
      return frequencyPrediction(c, t, caseWheelset(c, t), m);
    }
    case MeasurementKind::kAxleBoxAcceleration: return accelerationPrediction(c, m);
    case MeasurementKind::kCaseOutputs: return outputPrediction(c, m);
  }
  return {};
}

}  // namespace wheelset::optimiser
