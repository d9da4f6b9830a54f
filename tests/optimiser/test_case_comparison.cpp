// The case comparison (optimiser/case_comparison.hpp): differences to the first case, n/a
// outputs isolated from the others, identical cases giving zero differences, the field diff,
// and the report built from the typed comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/case_comparison.hpp"
#include "wheelset/optimiser/case_comparison_report.hpp"

namespace wheelset::optimiser {
namespace {

std::vector<CaseOutput> allOutputs() {
  std::vector<CaseOutput> out;
  for (const auto& i : caseOutputs()) out.push_back(i.output);
  return out;
}

std::size_t indexOf(const CaseComparison& c, CaseOutput o) {
  for (std::size_t i = 0; i < c.outputs.size(); ++i)
    if (c.outputs[i] == o) return i;
  ADD_FAILURE() << "output not compared: " << info(o).name;
  return 0;
}

// A batch evaluator without physics: output o of case k is 100 k + o + 1; a case with seed 99
// fails whenever the rebound frequency is asked of it (as an overdamped mode does), one with
// seed 98 fails for every output (no operating point). It records the outputs of every call.
struct FakeEvaluator {
  std::vector<std::vector<CaseOutput>> calls;
  std::vector<std::size_t> call_cases;
  std::vector<CaseOutcome> operator()(const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs) {
    calls.push_back(outputs);
    call_cases.push_back(cases.size());
    std::vector<CaseOutcome> out(cases.size());
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const bool wants_rebound =
          std::find(outputs.begin(), outputs.end(), CaseOutput::kReboundFrequency) != outputs.end();
      if (cases[k].seed == 98) {
        out[k].error = "Outside the model's domain: no regime";
      } else if (cases[k].seed == 99 && wants_rebound) {
        out[k].error = "rebound_frequency_hz does not exist";
      } else {
        out[k].ok = true;
        for (CaseOutput o : outputs)
          out[k].values[info(o).name] = 100.0 * static_cast<double>(cases[k].seed) + static_cast<int>(o) + 1;
      }
    }
    return out;
  }
};

AnalysisCase seeded(std::uint64_t seed) {
  AnalysisCase c;
  c.seed = seed;
  return c;
}

TEST(CaseComparison, OneBatchWhenEveryCaseSucceedsAndDifferencesToTheFirst) {
  FakeEvaluator fake;
  const auto outputs = allOutputs();
  const CaseComparison c = compareCases({seeded(1), seeded(2), seeded(3)}, {"a", "b", "c"}, outputs,
                                        [&](const auto& cs, const auto& os) { return fake(cs, os); });
  EXPECT_EQ(fake.calls.size(), 1u);
  ASSERT_EQ(c.cells.size(), 3u);
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    const double ref = 100.0 + static_cast<int>(outputs[o]) + 1;
    EXPECT_EQ(c.cell(0, o).value, ref);
    EXPECT_EQ(c.difference(0, o).absolute, 0.0);
    EXPECT_EQ(c.difference(0, o).percent, 0.0);
    EXPECT_EQ(c.difference(1, o).absolute, 100.0);
    EXPECT_DOUBLE_EQ(*c.difference(1, o).percent, 100.0 * 100.0 / ref);
    EXPECT_EQ(c.difference(2, o).absolute, 200.0);
  }
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(c.evaluated(k));
  // The seeds differ, nothing else.
  ASSERT_EQ(c.field_differences.size(), 1u);
  EXPECT_EQ(c.field_differences[0].field, "seed");
  EXPECT_EQ(c.field_differences[0].values, (std::vector<nlohmann::json>{1, 2, 3}));
}

TEST(CaseComparison, AnOutputACaseCannotComputeIsNotAvailableAndTheOthersKeepTheirValues) {
  FakeEvaluator fake;
  const auto outputs = allOutputs();
  const CaseComparison c = compareCases({seeded(1), seeded(99), seeded(98)}, {"ref", "overdamped", "nothing"}, outputs,
                                        [&](const auto& cs, const auto& os) { return fake(cs, os); });
  const std::size_t rebound = indexOf(c, CaseOutput::kReboundFrequency);
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    EXPECT_TRUE(c.cell(0, o).ok());
    if (o == rebound) {
      EXPECT_FALSE(c.cell(1, o).ok());
      EXPECT_EQ(c.cell(1, o).error, "rebound_frequency_hz does not exist");
      EXPECT_FALSE(c.difference(1, o).absolute);
      EXPECT_FALSE(c.difference(1, o).percent);
    } else {
      EXPECT_EQ(c.cell(1, o).value, 9900.0 + static_cast<int>(outputs[o]) + 1) << info(outputs[o]).name;
      EXPECT_TRUE(c.difference(1, o).absolute);
    }
    EXPECT_FALSE(c.cell(2, o).ok());
    EXPECT_EQ(c.cell(2, o).error, "Outside the model's domain: no regime");
  }
  EXPECT_TRUE(c.evaluated(1));
  EXPECT_FALSE(c.evaluated(2));
  // The first batch, then each output that is not time domain alone and the five time-domain
  // outputs together (one integration), each time with the two failed cases only.
  std::size_t time_outputs = 0;
  for (CaseOutput o : outputs) time_outputs += isTimeDomain(o) ? 1 : 0;
  EXPECT_EQ(time_outputs, 5u);
  ASSERT_EQ(fake.calls.size(), 1 + (outputs.size() - time_outputs) + 1);
  for (std::size_t i = 1; i < fake.calls.size(); ++i) {
    EXPECT_EQ(fake.call_cases[i], 2u);
    const bool time = isTimeDomain(fake.calls[i].front());
    EXPECT_EQ(fake.calls[i].size(), time ? time_outputs : 1u);
    for (CaseOutput o : fake.calls[i]) EXPECT_EQ(isTimeDomain(o), time);
  }
}

TEST(CaseComparison, PercentIsOfTheReferencesMagnitudeAndUndefinedAgainstZero) {
  const std::vector<CaseOutput> outputs = {CaseOutput::kStabilityMargin, CaseOutput::kSpeed};
  std::vector<CaseOutcome> outcomes(3);
  outcomes[0] = {true, "", {{"stability_margin_per_s", -10.0}, {"speed_m_s", 0.0}}};
  outcomes[1] = {true, "", {{"stability_margin_per_s", -4.0}, {"speed_m_s", 0.0}}};
  outcomes[2] = {true, "", {{"stability_margin_per_s", -12.5}, {"speed_m_s", 2.0}}};
  const CaseComparison c = compareOutcomes({seeded(1), seeded(2), seeded(3)}, {"a", "b", "c"}, outputs, outcomes);
  // A margin of -4 against -10: 6 higher, +60 % of |-10| (the sign is the difference's).
  EXPECT_EQ(c.difference(1, 0).absolute, 6.0);
  EXPECT_EQ(c.difference(1, 0).percent, 60.0);
  EXPECT_EQ(c.difference(2, 0).absolute, -2.5);
  EXPECT_EQ(c.difference(2, 0).percent, -25.0);
  // Against a reference of 0: equal is 0 %, any other value has no percentage.
  EXPECT_EQ(c.difference(1, 1).absolute, 0.0);
  EXPECT_EQ(c.difference(1, 1).percent, 0.0);
  EXPECT_EQ(c.difference(2, 1).absolute, 2.0);
  EXPECT_FALSE(c.difference(2, 1).percent);
}

TEST(CaseComparison, FromOutcomesAFailedCaseAndAMissingOutputAreNotAvailable) {
  const std::vector<CaseOutput> outputs = {CaseOutput::kStabilityMargin, CaseOutput::kSpeed};
  std::vector<CaseOutcome> outcomes(2);
  outcomes[0] = {true, "", {{"stability_margin_per_s", -10.0}}};
  outcomes[1] = {false, "no regime", {}};
  const CaseComparison c = compareOutcomes({seeded(1), seeded(2)}, {"a", "b"}, outputs, outcomes);
  EXPECT_TRUE(c.cell(0, 0).ok());
  EXPECT_EQ(c.cell(0, 1).error, "not evaluated");
  EXPECT_EQ(c.cell(1, 0).error, "no regime");
  EXPECT_EQ(c.cell(1, 1).error, "no regime");
  EXPECT_THROW(compareOutcomes({seeded(1), seeded(2)}, {"a", "b"}, outputs, {outcomes[0]}), ValidationError);
}

TEST(CaseComparison, RefusesBadShapesNamingTheField) {
  FakeEvaluator fake;
  const auto evaluate = [&](const auto& cs, const auto& os) { return fake(cs, os); };
  const std::vector<CaseOutput> one = {CaseOutput::kSpeed};
  const auto field = [&](auto&& f) {
    try {
      f();
    } catch (const ValidationError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field([&] { compareCases({}, {}, one, evaluate); }), "cases");
  EXPECT_EQ(field([&] { compareCases({seeded(1), seeded(2)}, {"a"}, one, evaluate); }), "labels");
  EXPECT_EQ(field([&] { compareCases({seeded(1), seeded(2)}, {"a", "a"}, one, evaluate); }), "labels");
  EXPECT_EQ(field([&] { compareCases({seeded(1)}, {""}, one, evaluate); }), "labels");
  EXPECT_EQ(field([&] { compareCases({seeded(1)}, {"a"}, {}, evaluate); }), "outputs");
  EXPECT_EQ(field([&] { compareCases({seeded(1)}, {"a"}, {CaseOutput::kSpeed, CaseOutput::kSpeed}, evaluate); }),
            "outputs");
  EXPECT_TRUE(fake.calls.empty());  // refused before any evaluation
}

TEST(CaseComparison, FieldDiffNamesEveryDifferingFieldAndOverrideKey) {
  AnalysisCase a, b, c;
  b.guidance_damping_degree = 0.9;
  b.pads = PadPreset::kElastic;
  c.set("drive.guidance_stiffness", 3e7);
  const auto d = differingFields({a, b, c});
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].field, "guidance_damping_degree");
  EXPECT_EQ(d[0].values, (std::vector<nlohmann::json>{nullptr, 0.9, nullptr}));
  EXPECT_EQ(d[1].field, "overrides.drive.guidance_stiffness");
  EXPECT_EQ(d[1].values, (std::vector<nlohmann::json>{nullptr, nullptr, 3e7}));
  EXPECT_EQ(d[2].field, "pads");
  EXPECT_EQ(d[2].values, (std::vector<nlohmann::json>{"rigid", "elastic", "rigid"}));
  EXPECT_TRUE(differingFields({a, a, AnalysisCase{}}).empty());
}

// The model itself, through evaluateBatch: the same case twice differs in nothing.
TEST(CaseComparison, IdenticalCasesGiveZeroDifferencesInEveryOutput) {
  const auto outputs = allOutputs();
  // A wet rail at mu_s 0.30: there every output exists (on a dry one the steep creep curve
  // overdamps the first torsion mode along the traction characteristic: no 6 f1 crossing).
  AnalysisCase wet;
  wet.rail_condition = RailCondition::kWet;
  wet.static_friction = 0.30;
  const CaseComparison c = compareCases({wet, wet}, {"a", "b"}, outputs, localBatchEvaluator(2));
  EXPECT_TRUE(c.field_differences.empty());
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    ASSERT_TRUE(c.cell(0, o).ok()) << info(outputs[o]).name << ": " << c.cell(0, o).error;
    EXPECT_TRUE(std::isfinite(*c.cell(0, o).value));
    EXPECT_EQ(c.difference(1, o).absolute, 0.0) << info(outputs[o]).name;
    EXPECT_EQ(c.difference(1, o).percent, 0.0) << info(outputs[o]).name;
  }
}

// At the nominal torque with zeta_y = 0.9 the rebound mode is overdamped (two real eigenvalues):
// its frequency is n/a, while the margin and the torsion frequency of that same case have the
// values a batch of those outputs alone gives.
TEST(CaseComparison, TheRealOverdampedReboundModeIsNotAvailableWithItsReason) {
  AnalysisCase ref;
  ref.operating_point = OperatingPointKind::kNominalTorque;
  AnalysisCase overdamped = ref;
  overdamped.guidance_damping_degree = 0.9;
  const std::vector<CaseOutput> outputs = {CaseOutput::kStabilityMargin, CaseOutput::kReboundFrequency,
                                           CaseOutput::kTorsionFrequency, CaseOutput::kStationaryCreepage};
  const CaseComparison c = compareCases({ref, overdamped}, {"ref", "overdamped"}, outputs, localBatchEvaluator(1));
  ASSERT_TRUE(c.cell(0, 1).ok()) << c.cell(0, 1).error;
  EXPECT_FALSE(c.cell(1, 1).ok());
  EXPECT_NE(c.cell(1, 1).error.find("overdamped"), std::string::npos) << c.cell(1, 1).error;
  const auto alone = evaluateBatch({overdamped}, {CaseOutput::kStabilityMargin, CaseOutput::kTorsionFrequency,
                                                  CaseOutput::kStationaryCreepage}, 1);
  ASSERT_TRUE(alone[0].ok) << alone[0].error;
  EXPECT_EQ(c.cell(1, 0).value, alone[0].values.at("stability_margin_per_s"));
  EXPECT_EQ(c.cell(1, 2).value, alone[0].values.at("torsion_frequency_hz"));
  EXPECT_EQ(c.cell(1, 3).value, alone[0].values.at("stationary_creepage"));
  ASSERT_EQ(c.field_differences.size(), 1u);
  EXPECT_EQ(c.field_differences[0].field, "guidance_damping_degree");
}

TEST(CaseComparisonReport, JsonCsvAndTextShowValuesDifferencesAndReasons) {
  FakeEvaluator fake;
  const std::vector<CaseOutput> outputs = {CaseOutput::kReboundFrequency, CaseOutput::kSpeed};
  const CaseComparison c = compareCases({seeded(1), seeded(99)}, {"A", "B"}, outputs,
                                        [&](const auto& cs, const auto& os) { return fake(cs, os); });
  const nlohmann::json j = comparisonJson(c);
  EXPECT_EQ(j["reference"], "A");
  ASSERT_EQ(j["outputs"].size(), 2u);
  const auto& rebound = j["outputs"][0];
  EXPECT_EQ(rebound["name"], "rebound_frequency_hz");
  EXPECT_EQ(rebound["unit"], "Hz");
  EXPECT_FALSE(rebound["cases"][0].contains("difference"));  // the reference has none
  EXPECT_FALSE(rebound["cases"][0].contains("error"));
  EXPECT_TRUE(rebound["cases"][1]["value"].is_null());
  EXPECT_EQ(rebound["cases"][1]["error"], "rebound_frequency_hz does not exist");
  EXPECT_TRUE(rebound["cases"][1]["difference"].is_null());
  const auto& speed = j["outputs"][1]["cases"][1];
  EXPECT_EQ(speed["value"], 9900.0 + static_cast<int>(CaseOutput::kSpeed) + 1);
  EXPECT_EQ(speed["difference"], 9800.0);
  EXPECT_EQ(j["field_differences"][0]["field"], "seed");
  EXPECT_TRUE(j["not_evaluated"].empty());
  EXPECT_EQ(j["cases"][1]["case"], seeded(99).toJson());

  const ReportTable t = comparisonTable(c);
  std::vector<std::string> names;
  for (const auto& col : t.columns) names.push_back(col.name);
  EXPECT_EQ(names, (std::vector<std::string>{"output", "unit", "A", "B", "B - A", "B - A (%)", "n/a"}));
  std::ostringstream csv;
  writeCsv(csv, t);
  EXPECT_NE(csv.str().find("rebound_frequency_hz,Hz,114,n/a,n/a,n/a,B: rebound_frequency_hz does not exist\n"),
            std::string::npos)
      << csv.str();
  EXPECT_NE(csv.str().find("speed_m_s,m/s,119,9919,9800,"), std::string::npos) << csv.str();

  std::ostringstream text;
  writeComparisonText(text, c);
  EXPECT_NE(text.str().find("rebound_frequency_hz [Hz]"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("n/a (1)"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("(1) B: rebound_frequency_hz does not exist"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("seed"), std::string::npos) << text.str();

  const AnalysisReport r = comparisonReport(c);
  EXPECT_EQ(r.analysis, "compare");
  EXPECT_EQ(r.summary, j);
  ASSERT_EQ(r.tables.size(), 1u);
  EXPECT_EQ(r.tables[0].json_pointer, "/csv");
}

}  // namespace
}  // namespace wheelset::optimiser
