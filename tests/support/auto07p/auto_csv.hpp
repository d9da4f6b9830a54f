#pragma once
// The CSV run_auto_drive.py writes (a header line of column names, then comma-separated cells),
// read as rows of column name -> cell (missing trailing cells empty), for the programs that
// compare our branches with AUTO-07p's.

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

inline std::vector<std::map<std::string, std::string>> readAutoCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) names.push_back(f);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    for (const std::string& n : names) row[n];
    std::stringstream ss(line);
    std::size_t k = 0;
    for (std::string x; std::getline(ss, x, ',') && k < names.size(); ++k) row[names[k]] = x;
    rows.push_back(std::move(row));
  }
  return rows;
}
