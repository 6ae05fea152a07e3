#pragma once
// Test-only: a text file's cells, split at commas, one vector per line.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace evorof::testing {

/// The rows of the CSV file at `path` (empty when it cannot be read).
inline std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(file, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    std::string c;
    while (std::getline(cs, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace evorof::testing
