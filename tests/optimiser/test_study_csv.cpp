// study.csv (writeStudyCsv): every input and output in its shortest round-trip form (0.1325, not
// 0.13250000000000001), read back bit for bit; a failed row's outputs empty and its error kept.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::optimiser {
namespace {

TEST(StudyCsv, NumbersAreShortestAndReadBackBitForBit) {
  StudySpec s;
  s.base.operating_point = OperatingPointKind::kAdhesionLimit;
  // Levels 0.1325 + k (0.55 - 0.1325) / 3: inexact sums whose 17-digit print is noise.
  s.variables = {{"coupling_damping_degree", 0.1325, 0.55, 4}};
  s.outputs = {CaseOutput::kStationaryCreepage, CaseOutput::kStabilityMargin};
  s.threads = 1;
  const StudyResult r = runStudy(s);
  ASSERT_EQ(r.rows.size(), 4u);
  const std::string path = (std::filesystem::temp_directory_path() / "wheelset_test_study.csv").string();
  writeStudyCsv(path, s, r);
  std::ifstream f(path);
  std::string line, text;
  std::vector<std::string> data;
  while (std::getline(f, line)) {
    text += line + '\n';
    if (line.rfind('#', 0) != 0) data.push_back(line);
  }
  std::filesystem::remove(path);
  ASSERT_EQ(data.size(), 5u);  // header + 4 rows
  EXPECT_EQ(data[0], "coupling_damping_degree,stationary_creepage,stability_margin_per_s,error");
  EXPECT_EQ(data[1].rfind("0.1325,", 0), 0u) << data[1];
  EXPECT_EQ(data[4].rfind("0.55,", 0), 0u) << data[4];
  EXPECT_EQ(text.find("000000000"), std::string::npos) << text;  // no 17-digit noise anywhere
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    std::istringstream l(data[k + 1]);
    std::string cell;
    std::vector<double> back;
    for (int c = 0; c < 3 && std::getline(l, cell, ','); ++c) back.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(back.size(), 3u);
    const double expected[] = {r.rows[k].inputs[0], r.rows[k].outcome.values.at("stationary_creepage"),
                               r.rows[k].outcome.values.at("stability_margin_per_s")};
    for (int c = 0; c < 3; ++c) EXPECT_EQ(std::memcmp(&back[c], &expected[c], sizeof(double)), 0) << data[k + 1];
  }
}

}  // namespace
}  // namespace wheelset::optimiser
