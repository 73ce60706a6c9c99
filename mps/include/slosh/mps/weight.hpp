#pragma once
// The MPS kernel and the constants it implies on the initial lattice (formulation.md, sections
// 1, 4, 5). w(r) = re/r - 1 for 0 < r < re (Koshizuka & Oka 1996, Nucl. Sci. Eng. 123; formulation.md, section 1).
#include <cmath>

namespace slosh::mps {

/// w(r) = re / r - 1 for 0 < r < re, else 0.
inline double weight(double r, double re) { return r > 0.0 && r < re ? re / r - 1.0 : 0.0; }

/// Constants of one effective radius, measured on a square lattice of spacing l0 around an
/// interior particle (computed, not assumed: formulation.md, section 1).
struct LatticeConstants {
  double re = 0.0;        ///< effective radius [m]
  double n0 = 0.0;        ///< number density of an interior particle [-]
  double lambda = 0.0;    ///< sum r^2 w / sum w [m^2] (standard Laplacian)
  double neighbours = 0;  ///< neighbour count of an interior particle
  /// HL Laplacian (Khayyer & Gotoh 2010) of |x|^2 on the lattice divided by its exact value 2d.
  double hl_laplacian_factor = 0.0;
  /// (D_i / n0) / (-div u) for a linear velocity field (Khayyer & Gotoh 2009, HS source).
  double source_factor = 0.0;
  /// |sum_j r_ij w / r^2| * (d / n0) * l0 for a particle on a flat free surface (the top row of
  /// a half lattice): the scale of the asymmetry test of free-surface detection.
  double surface_asymmetry = 0.0;
};

/// Measures the constants of radius `re` (given in metres) on a lattice of spacing `l0` in 2-D.
LatticeConstants lattice_constants(double re, double l0);

}  // namespace slosh::mps
