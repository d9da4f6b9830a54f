#pragma once
// A finished design study's rows as a table for the dashboard (GET /api/jobs/{id}/table and
// /table/sample, http_study_routes.cpp): its columns are the study's variables (role "input"),
// its outputs ("output", with their units) and the error ("error": "" for a row that
// succeeded), its rows in the job's order, as study.csv has them.
//
// A query filters (inclusive bounds on a numeric column, either bound open), keeps or drops the
// failed rows, and sorts stably by one column (a missing value, NaN, last in either order);
// then a page of the matched rows, or a sample evenly spaced over them (first and last kept).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

struct TableColumn {
  std::string name;
  std::string unit;  // an output's unit; "" for a variable (its unit is in its name) and the error
  std::string role;  // "input", "output" or "error"
};

struct StudyTable {
  std::string job_id;
  std::vector<TableColumn> columns;          // the inputs, the outputs, then "error"
  std::vector<std::vector<double>> numbers;  // per input and output column, one per row; NaN = missing
  std::vector<std::string> errors;           // per row: why it failed ("" when it succeeded)
  std::vector<char> failed_rows;             // per row: 1 when it failed
  std::vector<std::string> warnings;         // optimiser::studyWarnings: what study.csv's "# warning:" lines say
  std::size_t rows() const { return errors.size(); }
  bool failed(std::size_t row) const { return failed_rows[row] != 0; }
  /// Memory it holds, about (the cache's measure).
  std::size_t bytes() const;
};

/// The table of a study job's result; the columns' names and units are those study.csv has.
StudyTable studyTable(const std::string& job_id, const v1::StartStudyRequest& request, const v1::StudyResult& result);

enum class FailedRows { kInclude, kExclude, kOnly };

struct TableFilter {
  std::size_t column = 0;  // a numeric column
  double lower = 0, upper = 0;  // inclusive; -inf / +inf when open
};

struct TableQuery {
  std::optional<std::size_t> sort_column;
  bool descending = false;
  std::vector<TableFilter> filters;
  FailedRows failed = FailedRows::kInclude;
};

/// The query of the request's values (absent: std::nullopt / empty): sort=COL, order=asc|desc,
/// filter=COL:LO:HI (any number), failed=include|exclude|only. HttpError 400 naming the
/// parameter for an unknown column (named in the message), a bad bound or order.
TableQuery parseTableQuery(const StudyTable& table, const std::optional<std::string>& sort,
                           const std::optional<std::string>& order, const std::vector<std::string>& filters,
                           const std::optional<std::string>& failed);

/// The rows (indices into the table) matching the query, in the query's order.
std::vector<std::size_t> matchedRows(const StudyTable& table, const TableQuery& query);

/// Table pages: rows per page, at most and by default (a screenful and then some; a page of
/// 1000 rows of 20 columns is about 200 KB of JSON).
inline constexpr int kMaxTablePageRows = 1000;
inline constexpr int kDefaultTablePageRows = 100;
/// Samples for the scatter and parallel-coordinates plots: at most and by default (more points
/// than a plot shows apart; 5000 rows stay below a megabyte of JSON).
inline constexpr int kMaxSampleRows = 5000;
inline constexpr int kDefaultSampleRows = 2000;

/// `count` (<= matched) positions evenly spaced over [0, matched), the first and the last
/// included; all of them when matched <= count. `stride`: the spacing (1 when all).
std::vector<std::size_t> samplePositions(std::size_t matched, std::size_t count, double* stride);

/// The answer: {"job_id","columns","total_rows","matched_rows","offset","rows","warnings"} with rows[k] the
/// table's row matched[positions[k]]; numbers as JSON numbers, a missing one null, the error a string.
/// "warnings": the study's warnings (study.csv's "# warning:" lines), on every page and sample.
nlohmann::json tableJson(const StudyTable& table, const std::vector<std::size_t>& matched,
                         const std::vector<std::size_t>& positions, std::size_t offset);

}  // namespace wheelset::server
