// The dashboard's study table (server/src/http_study_table.hpp, http_table_cache.hpp): the
// columns of study.csv, filters with inclusive and open bounds, missing values (NaN) as null
// and outside every filter, stable sorting with missing values last, an unknown column refused
// naming it, pages and evenly spaced samples, and the LRU cache bounded by bytes.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <memory>
#include <string>
#include <vector>

#include "http_status.hpp"
#include "http_study_table.hpp"
#include "http_table_cache.hpp"
#include "design_message.hpp"
#include "translate.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Columns a (input), b (output), error; rows given as (a, b, error).
struct Row {
  double a, b;
  std::string error;
};

ws::StudyTable tableOf(const std::vector<Row>& rows, const std::string& id = "job-t") {
  ws::StudyTable t;
  t.job_id = id;
  t.columns = {{"a", "", "input"}, {"b", "N", "output"}, {"error", "", "error"}};
  t.numbers.assign(2, {});
  for (const Row& r : rows) {
    t.numbers[0].push_back(r.a);
    t.numbers[1].push_back(r.b);
    t.errors.push_back(r.error);
    t.failed_rows.push_back(r.error.empty() ? 0 : 1);
  }
  return t;
}

std::vector<std::size_t> run(const ws::StudyTable& t, std::optional<std::string> sort, std::optional<std::string> order,
                             std::vector<std::string> filters = {}, std::optional<std::string> failed = std::nullopt) {
  return ws::matchedRows(t, ws::parseTableQuery(t, sort, order, filters, failed));
}

int httpStatusOfQuery(const ws::StudyTable& t, std::optional<std::string> sort, std::optional<std::string> order,
                      std::vector<std::string> filters, std::optional<std::string> failed, std::string* field,
                      std::string* message) {
  try {
    (void)ws::parseTableQuery(t, sort, order, filters, failed);
  } catch (const ws::HttpError& e) {
    *field = e.field;
    *message = e.what();
    return e.http_status;
  }
  return 200;
}

}  // namespace

// The warnings read off the table's margin column are the ones study.csv writes from the result
// (optimiser::studyWarnings on the converted result): two routes to the same text.
TEST(HttpStudyTable, ItsWarningsAreStudyCsvsForRowsAboutAnUnstableRegime) {
  v1::StartStudyRequest request;
  auto* v = request.add_variables();
  v->set_name("coupling_damping_degree");
  v->set_lower(0.01);
  v->set_upper(0.5);
  v->set_levels(3);
  request.add_outputs("traction_force_rms_n");
  request.add_outputs("stability_margin_per_s");
  v1::StudyResult result;
  const auto row = [&](double input, double margin) {
    auto* r = result.add_rows();
    r->add_inputs(input);
    r->mutable_result()->set_ok(true);
    (*r->mutable_result()->mutable_values())["traction_force_rms_n"] = 1000;
    (*r->mutable_result()->mutable_values())["stability_margin_per_s"] = margin;
  };
  row(0.01, 1.43);  // unstable
  row(0.255, -3);
  auto* bad = result.add_rows();
  bad->add_inputs(0.5);
  bad->mutable_result()->set_ok(false);
  bad->mutable_result()->set_error("no stationary regime, here");
  result.set_failed(1);
  const ws::StudyTable t = ws::studyTable("job-w", request, result);
  const auto expected = wheelset::optimiser::studyWarnings(ws::toStudySpec(request), wheelset::proto::fromMessage(result));
  ASSERT_EQ(expected.size(), 1u);
  EXPECT_NE(expected[0].find("1 of 2 evaluated rows"), std::string::npos) << expected[0];
  EXPECT_EQ(t.warnings, expected);
  EXPECT_EQ(ws::tableJson(t, {0}, {0}, 0)["warnings"], nlohmann::json(expected));
  // Every row stable: no warning on either route.
  (*result.mutable_rows(0)->mutable_result()->mutable_values())["stability_margin_per_s"] = -1;
  EXPECT_TRUE(ws::studyTable("job-w", request, result).warnings.empty());
  EXPECT_TRUE(wheelset::optimiser::studyWarnings(ws::toStudySpec(request), wheelset::proto::fromMessage(result)).empty());
}

TEST(HttpStudyTable, TheColumnsAreTheStudysVariablesOutputsWithUnitsAndTheErrorInStudyCsvOrder) {
  v1::StartStudyRequest request;
  auto* v = request.add_variables();
  v->set_name("line_spacing_hz");
  v->set_lower(0.5);
  v->set_upper(1.0);
  v->set_levels(2);
  request.add_outputs("traction_force_rms_n");
  request.add_outputs("stability_margin_per_s");
  v1::StudyResult result;
  auto* ok = result.add_rows();
  ok->add_inputs(0.5);
  ok->mutable_result()->set_ok(true);
  (*ok->mutable_result()->mutable_values())["traction_force_rms_n"] = 900.5;
  (*ok->mutable_result()->mutable_values())["stability_margin_per_s"] = -3;
  auto* bad = result.add_rows();
  bad->add_inputs(1.0);
  bad->mutable_result()->set_ok(false);
  bad->mutable_result()->set_error("no stationary regime, here");
  result.set_failed(1);

  const ws::StudyTable t = ws::studyTable("job-1", request, result);
  ASSERT_EQ(t.columns.size(), 4u);
  EXPECT_EQ(t.columns[0].name, "line_spacing_hz");
  EXPECT_EQ(t.columns[0].role, "input");
  EXPECT_EQ(t.columns[1].name, "traction_force_rms_n");
  EXPECT_EQ(t.columns[1].unit, "N");
  EXPECT_EQ(t.columns[1].role, "output");
  EXPECT_EQ(t.columns[2].unit, "1/s");
  EXPECT_EQ(t.columns[3].name, "error");
  EXPECT_EQ(t.columns[3].role, "error");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_FALSE(t.failed(0));
  EXPECT_TRUE(t.failed(1));
  EXPECT_TRUE(std::isnan(t.numbers[1][1]));  // a failed row's outputs are missing
  EXPECT_EQ(t.numbers[0][1], 1.0);           // its inputs are not

  const nlohmann::json j = ws::tableJson(t, {0, 1}, {0, 1}, 0);
  EXPECT_EQ(j["total_rows"], 2);
  EXPECT_EQ(j["matched_rows"], 2);
  EXPECT_EQ(j["rows"][0][1], 900.5);
  EXPECT_EQ(j["rows"][0][3], "");
  EXPECT_TRUE(j["rows"][1][1].is_null());  // NaN as null
  EXPECT_EQ(j["rows"][1][3], "no stationary regime, here");
}

TEST(HttpStudyTable, FilterBoundsAreInclusiveAndEitherMayBeOpen) {
  const auto t = tableOf({{1, 10, ""}, {2, 20, ""}, {3, 30, ""}, {4, 40, ""}});
  EXPECT_EQ(run(t, {}, {}, {"a:2:3"}), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(run(t, {}, {}, {"a::2"}), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(run(t, {}, {}, {"b:30:"}), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(run(t, {}, {}, {"a:1:4", "b:15:35"}), (std::vector<std::size_t>{1, 2}));  // every filter applies
  EXPECT_EQ(run(t, {}, {}, {"a:2.5:2.5"}), (std::vector<std::size_t>{}));
}

TEST(HttpStudyTable, AMissingValueMatchesNoFilterAndSortsLastInEitherOrder) {
  const auto t = tableOf({{1, kNaN, "failed"}, {2, 5, ""}, {3, kNaN, "failed"}, {4, 1, ""}});
  EXPECT_EQ(run(t, {}, {}, {"b::"}), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(run(t, "b", "asc"), (std::vector<std::size_t>{3, 1, 0, 2}));
  EXPECT_EQ(run(t, "b", "desc"), (std::vector<std::size_t>{1, 3, 0, 2}));
}

TEST(HttpStudyTable, SortingIsStableSoEqualValuesKeepTheJobsRowOrder) {
  const auto t = tableOf({{1, 7, ""}, {2, 3, ""}, {3, 7, ""}, {4, 3, ""}, {5, 7, ""}});
  EXPECT_EQ(run(t, "b", {}), (std::vector<std::size_t>{1, 3, 0, 2, 4}));
  EXPECT_EQ(run(t, "b", "desc"), (std::vector<std::size_t>{0, 2, 4, 1, 3}));
  EXPECT_EQ(run(t, {}, {}), (std::vector<std::size_t>{0, 1, 2, 3, 4}));  // unsorted: the job's order
}

TEST(HttpStudyTable, FailedRowsAreIncludedExcludedOrAloneAndTheErrorColumnSorts) {
  const auto t = tableOf({{1, 1, ""}, {2, kNaN, "b broke"}, {3, 3, ""}, {4, kNaN, "a broke"}});
  EXPECT_EQ(run(t, {}, {}, {}, "include"), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(run(t, {}, {}, {}, "exclude"), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(run(t, {}, {}, {}, "only"), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(run(t, "error", "desc", {}, "only"), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(run(t, "error", "asc", {}, "only"), (std::vector<std::size_t>{3, 1}));
}

TEST(HttpStudyTable, AnUnknownColumnOrABadBoundOrOrderIsRefusedNamingIt) {
  const auto t = tableOf({{1, 1, ""}});
  std::string field, message;
  EXPECT_EQ(httpStatusOfQuery(t, "speed", {}, {}, {}, &field, &message), 400);
  EXPECT_EQ(field, "sort");
  EXPECT_NE(message.find("'speed'"), std::string::npos) << message;
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {"nope:1:2"}, {}, &field, &message), 400);
  EXPECT_EQ(field, "filter");
  EXPECT_NE(message.find("'nope'"), std::string::npos) << message;
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {"a:x:2"}, {}, &field, &message), 400);
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {"a:3:2"}, {}, &field, &message), 400);  // LO > HI
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {"a"}, {}, &field, &message), 400);
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {"error:1:2"}, {}, &field, &message), 400);
  EXPECT_EQ(httpStatusOfQuery(t, "a", "up", {}, {}, &field, &message), 400);
  EXPECT_EQ(field, "order");
  EXPECT_EQ(httpStatusOfQuery(t, {}, {}, {}, "some", &field, &message), 400);
  EXPECT_EQ(field, "failed");
}

TEST(HttpStudyTable, AColumnNameHoldingAColonStillFilters) {
  ws::StudyTable t = tableOf({{1, 1, ""}, {2, 2, ""}});
  t.columns[0].name = "drive:gain";
  EXPECT_EQ(run(t, {}, {}, {"drive:gain:2:"}), (std::vector<std::size_t>{1}));
}

TEST(HttpStudyTable, ASampleIsEvenlySpacedWithTheFirstAndLastRowsAndAllRowsWhenFew) {
  double stride = 0;
  EXPECT_EQ(ws::samplePositions(5, 10, &stride), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(stride, 1);
  const auto s = ws::samplePositions(101, 5, &stride);
  EXPECT_EQ(s, (std::vector<std::size_t>{0, 25, 50, 75, 100}));
  EXPECT_EQ(stride, 25);
  const auto big = ws::samplePositions(100000, 2000, &stride);
  ASSERT_EQ(big.size(), 2000u);
  EXPECT_EQ(big.front(), 0u);
  EXPECT_EQ(big.back(), 99999u);
  for (std::size_t k = 1; k < big.size(); ++k) EXPECT_GT(big[k], big[k - 1]);
  EXPECT_EQ(ws::samplePositions(0, 10, &stride), (std::vector<std::size_t>{}));
  EXPECT_EQ(ws::samplePositions(7, 1, &stride), (std::vector<std::size_t>{0}));
}

TEST(HttpStudyTable, APageIsTheMatchedRowsFromItsOffset) {
  const auto t = tableOf({{1, 1, ""}, {2, 2, ""}, {3, 3, ""}});
  const auto matched = run(t, "a", "desc");
  const nlohmann::json j = ws::tableJson(t, matched, {1, 2}, 1);
  EXPECT_EQ(j["offset"], 1);
  EXPECT_EQ(j["matched_rows"], 3);
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][0][0], 2.0);
  EXPECT_EQ(j["rows"][1][0], 1.0);
}

TEST(HttpTableCache, TheLeastRecentlyUsedTableGoesFirstAndTheBytesStayBounded) {
  const auto make = [](const std::string& id) {
    return std::make_shared<const ws::StudyTable>(tableOf(std::vector<Row>(1000, Row{1, 2, ""}), id));
  };
  const std::size_t one = make("x")->bytes();
  ws::StudyTableCache cache(2 * one + one / 2);  // room for two
  cache.put(make("job-1"));
  cache.put(make("job-2"));
  ASSERT_NE(cache.find("job-1"), nullptr);  // job-1 is now the most recently used
  cache.put(make("job-3"));
  EXPECT_EQ(cache.find("job-2"), nullptr);
  EXPECT_NE(cache.find("job-1"), nullptr);
  EXPECT_NE(cache.find("job-3"), nullptr);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_LE(cache.bytes(), 2 * one + one / 2);
  cache.put(make("job-3"));  // again: replaced, not counted twice
  EXPECT_EQ(cache.size(), 2u);
  ws::StudyTableCache tiny(one / 2);
  tiny.put(make("job-4"));  // larger than the whole cache: not kept
  EXPECT_EQ(tiny.size(), 0u);
}

TEST(HttpTableCache, ConcurrentMissesOfOneJobLoadItOnceAndAFailedLoadIsRetried) {
  ws::StudyTableCache cache;
  std::atomic<int> loads{0};
  // Long enough that the second caller (50 ms later) arrives while the first still loads.
  constexpr auto kLoadTime = std::chrono::milliseconds(300);
  const auto slowLoad = [&] {
    ++loads;
    std::this_thread::sleep_for(kLoadTime);
    return std::make_shared<const ws::StudyTable>(tableOf({Row{1, 2, ""}}, "job-s"));
  };
  std::shared_ptr<const ws::StudyTable> a, b;
  std::thread first([&] { a = cache.findOrLoad("job-s", slowLoad); });
  std::this_thread::sleep_for(kLoadTime / 6);
  std::thread second([&] { b = cache.findOrLoad("job-s", slowLoad); });
  first.join();
  second.join();
  EXPECT_EQ(loads.load(), 1);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a, b);  // the same parsed table
  EXPECT_EQ(cache.findOrLoad("job-s", slowLoad), a);  // kept: no further load
  EXPECT_EQ(loads.load(), 1);

  int failing = 0;
  const auto failLoad = [&]() -> std::shared_ptr<const ws::StudyTable> {
    ++failing;
    throw std::runtime_error("the result stream broke");
  };
  EXPECT_THROW(cache.findOrLoad("job-f", failLoad), std::runtime_error);
  EXPECT_THROW(cache.findOrLoad("job-f", failLoad), std::runtime_error);
  EXPECT_EQ(failing, 2);  // a failure is not cached
}
