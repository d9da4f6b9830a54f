#include "wheelset/optimiser/hopf_report.hpp"

#include <sstream>

#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/hopf_study.hpp"

namespace wheelset::optimiser {

namespace {

// The thesis's coupling sweep around its Hopf point 0.01.
constexpr double kDefaultCreepageRatio = 2.0;

std::vector<double> parseList(const std::string& text, const std::string& field) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      throw ValidationError(field, "'" + item + "'", field + " is a comma-separated list of numbers");
    requireFinite(field, v);
    out.push_back(v);
  }
  require(!out.empty(), field, 0.0, field + " has at least one value");
  return out;
}

}  // namespace

const std::set<std::string>& hopfOptionNames() {
  static const std::set<std::string> names = {"parameter", "degrees", "duration", "perturbation"};
  return names;
}

namespace {

struct HopfInput {
  std::string which;  // coupling or guidance
  std::vector<double> degrees;
  FreeMotionOptions free_motion;
};

HopfInput parseHopf(const AnalysisCase& c, const AnalysisOptions& o) {
  o.requireKnown(hopfOptionNames());
  c.validate();
  HopfInput in;
  in.which = o.text("parameter", "coupling");
  if (in.which != "coupling" && in.which != "guidance")
    throw ValidationError(o.field("parameter"), "'" + in.which + "'", o.field("parameter") + " is coupling or guidance");
  in.degrees = parseList(o.text("degrees", kDefaultHopfDegrees), o.field("degrees"));
  requireHopfDegrees(in.degrees, o.field("degrees"));
  // The diagram finds its own speed for kappa: the case supplies the drive, not the point.
  if (c.operating_point != OperatingPointKind::kAdhesionLimit && c.operating_point != OperatingPointKind::kCreepageRatio)
    throw ValidationError("case.operating_point", std::string(toString(c.operating_point)),
                          "adhesion-limit or creepage-ratio (the Hopf diagram sets its own speed)");
  in.free_motion.duration_s = o.number("duration", in.free_motion.duration_s);
  in.free_motion.perturbation = o.number("perturbation", in.free_motion.perturbation);
  return in;
}

}  // namespace

void validateHopf(const AnalysisCase& c, const AnalysisOptions& o) { (void)parseHopf(c, o); }

AnalysisReport hopfReport(const AnalysisCase& c, const AnalysisOptions& o, int threads) {
  const HopfInput in = parseHopf(c, o);
  const std::string& which = in.which;
  const double kappa = c.creepage_ratio.value_or(kDefaultCreepageRatio);
  const ParameterTable t = parameterTable(c);
  DriveModel base = caseDriveBase(c, t, caseWheelset(c, t));
  if (!c.static_friction) base = base.withStaticFriction(staticFrictionForNominalAdhesionLimit(base));
  HopfDiagram h;
  try {
    h = hopfDiagramParallel(base, which == "coupling" ? HopfParameter::kCoupling : HopfParameter::kGuidance, in.degrees,
                            kappa, in.free_motion, threads);
  } catch (const ValidationError& e) {
    // The drive names kappa by its own name where it finds no regime: the case's field sets it.
    if (e.outsideDomain() && e.field() == "creepage_ratio") throw e.renamed("case.creepage_ratio");
    throw;
  }
  AnalysisReport r;
  r.analysis = kHopfAnalysis;
  ReportTable table{"hopf_" + which, "/csv", {},
                    {{"damping_degree", {}, {}}, {"max_real_part_per_s", {}, {}}, {"state", {}, {}}, {"mode", {}, {}},
                     {"frequency_hz", {}, {}}, {"twist_amplitude_rad", {}, {}}, {"rebound_amplitude_m", {}, {}},
                     {"traction_amplitude_n", {}, {}}}};
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : h.points) {
    table.columns[0].values.push_back(p.damping_degree);
    table.columns[1].values.push_back(p.max_real_part);
    table.columns[2].text.push_back(p.cycle.state);
    table.columns[3].text.push_back(p.cycle.mode);
    table.columns[4].values.push_back(p.cycle.frequency_hz);
    table.columns[5].values.push_back(p.cycle.twist_amplitude_rad);
    table.columns[6].values.push_back(p.cycle.rebound_amplitude_m);
    table.columns[7].values.push_back(p.cycle.traction_amplitude_n);
    points.push_back({{"damping_degree", p.damping_degree}, {"max_real_part_per_s", p.max_real_part},
                      {"limit_cycle", limitCycleJson(p.cycle)}});
  }
  r.tables.push_back(std::move(table));
  r.summary = {{"case", c.toJson()}, {"parameter", which}, {"creepage_ratio", kappa}, {"speed_m_s", h.speed_m_s},
               {"hopf_point", h.hopf_point}, {"crossing", h.crossing}, {"points", points}};
  return r;
}

}  // namespace wheelset::optimiser
