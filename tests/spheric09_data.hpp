// The SPHERIC test 9 record (cases/data/spheric09_tld/T_1-94_A100mm.txt): time and one roll
// column. One header line, then whitespace-separated rows at 1 kHz; column 6 is the empty tank,
// 7 water, 8 oil, 9 glycerin (deg).
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace slosh::test {

struct Spheric09Record {
  std::vector<double> time, roll_deg;
};

inline Spheric09Record read_spheric09(const std::string& file, int roll_column) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file);
  Spheric09Record m;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> c(static_cast<std::size_t>(roll_column));
    for (double& v : c) ss >> v;
    m.time.push_back(c.front());
    m.roll_deg.push_back(c.back());
  }
  return m;
}

}  // namespace slosh::test
