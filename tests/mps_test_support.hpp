#pragma once
// Helpers of the MPS unit tests: square lattices and jittered clouds built in the test, their
// neighbour lists, and the test of "interior" (a full neighbourhood within a radius). Nothing
// here knows a result of the code under test.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "slosh/mps/neighbours.hpp"
#include "slosh/mps/particles.hpp"

namespace slosh::test {

/// A square lattice of nx x ny particles of one kind, spacing l0, centred on (0, 0): particle
/// (i, j) sits at ((i - (nx - 1) / 2) l0, (j - (ny - 1) / 2) l0). Odd nx, ny put one particle
/// exactly at the origin.
inline mps::ParticleSet square_lattice(int nx, int ny, double l0,
                                       mps::Kind kind = mps::Kind::fluid) {
  mps::ParticleSet ps;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) ps.add((i - 0.5 * (nx - 1)) * l0, (j - 0.5 * (ny - 1)) * l0, kind);
  ps.group_by_kind(true);
  return ps;
}

/// The same lattice with every particle moved by a uniform random offset in
/// [-jitter, jitter]^2 (fixed seed: the test is deterministic).
inline mps::ParticleSet jittered_lattice(int nx, int ny, double l0, double jitter, unsigned seed) {
  auto ps = square_lattice(nx, ny, l0);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.x[i] += d(gen);
    ps.y[i] += d(gen);
  }
  return ps;
}

/// Neighbour lists of every particle row [0, rows) within `cutoff` (the O(N^2) reference, so the
/// operator tests do not depend on the cell search).
inline mps::NeighbourList neighbours(const mps::ParticleSet& ps, double cutoff, std::size_t rows) {
  return mps::brute_force_neighbours(ps, rows, cutoff);
}
inline mps::NeighbourList neighbours(const mps::ParticleSet& ps, double cutoff) {
  return neighbours(ps, cutoff, ps.size());
}

/// The particles at least `reach` from the edge of the particle set's bounding box: on a lattice,
/// those whose every lattice neighbour within `reach` exists (a full neighbourhood).
inline std::vector<std::size_t> interior(const mps::ParticleSet& ps, double reach) {
  double xmin = ps.x[0], xmax = ps.x[0], ymin = ps.y[0], ymax = ps.y[0];
  for (std::size_t k = 0; k < ps.size(); ++k) {
    xmin = std::min(xmin, ps.x[k]);
    xmax = std::max(xmax, ps.x[k]);
    ymin = std::min(ymin, ps.y[k]);
    ymax = std::max(ymax, ps.y[k]);
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.x[i] - xmin >= reach && xmax - ps.x[i] >= reach && ps.y[i] - ymin >= reach &&
        ymax - ps.y[i] >= reach)
      out.push_back(i);
  return out;
}

}  // namespace slosh::test
