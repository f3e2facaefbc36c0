// Compares a CSV against its golden answer file, the way SUNDIALS' examples keep .out files: the same header,
// the same number of rows, text cells equal and every numeric cell within |actual - expected| <= atol +
// rtol·|expected|. Prints the first mismatches (row, column, both values) and exits 1 on any.
//   csv_diff EXPECTED ACTUAL RTOL ATOL
#include <algorithm>
#include <map>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::vector<std::string>> read(const char* path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "csv_diff: cannot read %s\n", path);
    std::exit(2);
  }
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: csv_diff EXPECTED ACTUAL RTOL ATOL [COLUMN=ATOL ...]\n");
    return 2;
  }
  const auto expected = read(argv[1]), actual = read(argv[2]);
  const double rtol = std::atof(argv[3]), atol_all = std::atof(argv[4]);
  std::map<std::string, double> column_atol;  // columns in other units than the rest (degrees among radians)
  for (int i = 5; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "csv_diff: expected COLUMN=ATOL, got '%s'\n", argv[i]);
      return 2;
    }
    column_atol[a.substr(0, eq)] = std::atof(a.c_str() + eq + 1);
  }
  if (expected.empty() || actual.empty() || expected[0] != actual[0]) {
    std::fprintf(stderr, "csv_diff: the headers differ (or a file is empty)\n");
    return 1;
  }
  if (expected.size() != actual.size()) {
    std::fprintf(stderr, "csv_diff: %zu rows expected, %zu found\n", expected.size() - 1, actual.size() - 1);
    return 1;
  }
  const auto& header = expected[0];
  for (const auto& [name, tol] : column_atol)
    if (std::find(header.begin(), header.end(), name) == header.end()) {
      std::fprintf(stderr, "csv_diff: no column '%s' for its tolerance %g\n", name.c_str(), tol);
      return 2;
    }
  long mismatches = 0;
  double worst = 0;
  for (std::size_t r = 1; r < expected.size(); ++r) {
    if (expected[r].size() != actual[r].size()) {
      std::fprintf(stderr, "csv_diff: row %zu has %zu cells, expected %zu\n", r, actual[r].size(), expected[r].size());
      return 1;
    }
    for (std::size_t c = 0; c < expected[r].size(); ++c) {
      double e = 0, a = 0;
      const bool numeric = number(expected[r][c], e) && number(actual[r][c], a);
      const auto own = c < header.size() ? column_atol.find(header[c]) : column_atol.end();
      const double atol = own != column_atol.end() ? own->second : atol_all;
      const double excess = numeric ? std::abs(a - e) / (atol + rtol * std::abs(e)) : 0;
      const bool ok = numeric ? (excess <= 1 || (std::isnan(e) && std::isnan(a))) : expected[r][c] == actual[r][c];
      if (numeric && std::isfinite(excess)) worst = std::max(worst, excess);
      if (!ok && ++mismatches <= 10)
        std::fprintf(stderr, "csv_diff: row %zu, column %s: expected %s, got %s\n", r,
                     c < header.size() ? header[c].c_str() : "?", expected[r][c].c_str(), actual[r][c].c_str());
    }
  }
  std::printf("csv_diff: %zu rows, largest difference %.3g of the tolerance\n", expected.size() - 1, worst);
  if (mismatches > 0)
    std::fprintf(stderr, "csv_diff: %ld cells outside rtol %g, atol %g (or the column's own)\n", mismatches, rtol,
                 atol_all);
  return mismatches > 0 ? 1 : 0;
}
