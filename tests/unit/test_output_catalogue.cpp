// The catalogue a user reads (`wheelset outputs`, `--version`) against what the library does:
// each output's cost class is exactly the work the evaluator does for it alone; the version text
// names the project, model and library versions; every CSV the report writer produces reads
// back as the same doubles, bit for bit.

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <regex>
#include <sstream>

#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/numerics/csv_text.hpp"

namespace wheelset {
namespace {

bool sameBits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);  // "nan" has no payload
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every cell of a CSV's data lines (after the '#' comments and the header) parsed as written.
std::vector<std::vector<std::string>> cells(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) == 0) continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> row;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) row.push_back(cell);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

TEST(OutputCost, EveryOutputHasTheClassOfTheWorkTheEvaluatorDoesForIt) {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kAdhesionLimit;
  c.pads = PadPreset::kElastic;
  c.line_spacing_hz = 0.5;  // fewer load lines and a short record: which work is done does not depend on them
  c.duration_s = 3;
  c.transient_s = 1;
  ASSERT_EQ(caseOutputs().size(), static_cast<std::size_t>(kCaseOutputCount));
  // The Campbell diagram's crossing outputs exist where the first torsion mode oscillates along
  // the traction characteristic: near the adhesion limit, e.g. on a wet rail (on a dry one the
  // steep creep curve overdamps it).
  AnalysisCase wet = c;
  wet.rail_condition = RailCondition::kWet;
  wet.static_friction = 0.30;
  for (const CaseOutputInfo& o : caseOutputs()) {
    CaseEvaluator ev;
    const CaseEvaluation e = ev.evaluate(o.cost == OutputCost::kCampbellDiagram ? wet : c, {o.output});
    SCOPED_TRACE(o.name);
    EXPECT_EQ(e.linear.has_value(), o.cost == OutputCost::kLinearForcedResponse);
    EXPECT_EQ(e.time.has_value(), o.cost == OutputCost::kTimeIntegration);
    EXPECT_EQ(e.stability.has_value(), o.cost == OutputCost::kEigenvalues);
    const bool loads = o.cost == OutputCost::kVerticalLoads || o.cost == OutputCost::kLinearForcedResponse ||
                       o.cost == OutputCost::kTimeIntegration;
    EXPECT_EQ(ev.verticalComputations(), loads ? 1 : 0);
    EXPECT_TRUE(std::isfinite(e.values.at(o.name)));
  }
}

TEST(OutputCost, ClassesAreListedCheapestFirstWithWhatTheyComputeAndATime) {
  ASSERT_EQ(outputCosts().size(), 7u);
  for (std::size_t k = 0; k < outputCosts().size(); ++k) {
    const OutputCostInfo& c = outputCosts()[k];
    EXPECT_EQ(static_cast<std::size_t>(c.cost), k);
    EXPECT_GT(std::strlen(c.name), 0u);
    EXPECT_GT(std::strlen(c.work), 0u);
    EXPECT_GT(c.typical_seconds, 0);
    if (k > 0) {
      EXPECT_GE(c.typical_seconds, outputCosts()[k - 1].typical_seconds) << c.name;
    }
  }
  EXPECT_STREQ(info(info(CaseOutput::kStaticGuidanceDeflection).cost).name, "stationary regime");
  EXPECT_STREQ(info(info(CaseOutput::kTractionForceRmsTime).cost).name, "time-domain integration");
  EXPECT_STREQ(info(info(CaseOutput::kCoexistenceMargin).cost).name, "bifurcation (continuation)");
}

TEST(Version, TextNamesProgramProjectGitModelAndLibraries) {
  const std::string t = versionText("wheelset-test", {{"Foo", "1.2.3"}});
  EXPECT_EQ(t.rfind("wheelset-test " + projectVersion() + "\n", 0), 0u) << t;
  EXPECT_FALSE(gitRevision().empty());
  EXPECT_NE(t.find("git revision: " + gitRevision() + "\n"), std::string::npos) << t;
  // The model hash (solver/model_hash.cmake): 12 lower-case hex digits after the project version.
  EXPECT_TRUE(std::regex_match(modelVersion(), std::regex("wheelset-solver " + std::regex_replace(
                                                   projectVersion(), std::regex("\\."), "\\.") + "\\+[0-9a-f]{12}")))
      << modelVersion();
  EXPECT_NE(t.find("model: " + modelVersion() + "\n"), std::string::npos) << t;
  // Eigen 3.4 and nlohmann-json 3 (ENGINEERING.md's stack), then the program's own, in order.
  EXPECT_NE(t.find("libraries: Eigen 3.4."), std::string::npos) << t;
  EXPECT_NE(t.find(", nlohmann-json 3."), std::string::npos) << t;
  EXPECT_NE(t.find(", Foo 1.2.3\n"), std::string::npos) << t;
}

TEST(CsvNumber, ShortestFormReadsBackBitForBit) {
  const double values[] = {0.1325, 0.55, 0.13250000000000001, 1.0 / 3.0, 5e-324, DBL_MIN, DBL_MAX, -0.0, 0.0, 1e23,
                           123456789012345678.0, -2.2250738585072014e-308, 5e6, 2.5e-4,
                           std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN()};
  for (double v : values) {
    std::ostringstream s;
    writeCsvNumber(s, v);
    EXPECT_TRUE(sameBits(std::strtod(s.str().c_str(), nullptr), v)) << s.str();
  }
  std::ostringstream s;
  writeCsvNumber(s, 0.55);
  EXPECT_EQ(s.str(), "0.55");  // not 0.55000000000000004
  std::ostringstream n;
  writeCsvNumber(n, -std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(n.str(), "nan");
}

TEST(CsvNumber, EveryAnalysisTableReadsBackAsItsValues) {
  AnalysisCase c;
  c.line_spacing_hz = 0.5;
  const AnalysisOptions none;
  int numbers = 0;
  for (AnalysisKind k : {AnalysisKind::kReceptance, AnalysisKind::kTrack, AnalysisKind::kFrf, AnalysisKind::kSpectra,
                         AnalysisKind::kCreep, AnalysisKind::kStationary}) {
    const AnalysisReport r = runAnalysis(k, c, none);
    ASSERT_FALSE(r.tables.empty()) << toString(k);
    for (const ReportTable& t : r.tables) {
      std::ostringstream csv;
      writeCsv(csv, t);
      const auto rows = cells(csv.str());
      ASSERT_EQ(rows.size(), t.rows()) << t.name;
      for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t j = 0; j < t.columns.size(); ++j) {
          if (!t.columns[j].text.empty()) continue;
          ASSERT_TRUE(sameBits(std::strtod(rows[i][j].c_str(), nullptr), t.columns[j].values[i]))
              << t.name << " row " << i << " column " << t.columns[j].name << ": " << rows[i][j];
          ++numbers;
        }
    }
  }
  EXPECT_GT(numbers, 1000);
}

}  // namespace
}  // namespace wheelset
