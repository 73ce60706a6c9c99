#pragma once
// The pressure Poisson equation (formulation.md, sections 2 and 6): sparse symmetric assembly of
// A = -L over the fluid and wall particles that are not on the free surface (Dirichlet p = 0
// eliminated), solved by preconditioned conjugate gradients warm-started from the last pressure.
#include <cstdint>
#include <vector>

#include <Eigen/Sparse>

#include "slosh/mps/amg.hpp"
#include "slosh/mps/neighbours.hpp"
#include "slosh/mps/operators.hpp"
#include "slosh/mps/options.hpp"
#include "slosh/mps/particles.hpp"

namespace slosh::mps {

struct PpeResult {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = true;
  std::size_t unknowns = 0;
  std::size_t floating_clusters = 0;  ///< clusters with no Dirichlet neighbour (regularised)
  bool amg_fallback = false;          ///< the AMG hierarchy failed; this solve used Jacobi
  double assembly_seconds = 0.0, solve_seconds = 0.0;
};

class PressureSolver {
 public:
  /// Solves L p = source for the solved particles (source per particle, `lap(p)_i`), writing p
  /// into ps.p (surface particles get 0). The previous ps.p is the initial guess.
  PpeResult solve(ParticleSet& ps, const NeighbourList& nl, const std::vector<std::uint8_t>& surface,
                  const std::vector<double>& source, const LaplacianCoefficient& lap, const Options& opt);

 private:
  using Matrix = Eigen::SparseMatrix<MatrixValue, Eigen::RowMajor, int>;  // entries: mps/amg.hpp
  std::size_t regularise_floating(std::size_t unknowns, double shift);
  void floating_level(std::size_t unknowns);
  Matrix a_;
  std::vector<MatrixValue> rest_;  ///< per row: A_ii - its stored entry (the diagonal in double)
  Eigen::VectorXd b_, x_;
  std::vector<int> unknown_;  ///< particle -> unknown index, -1 for Dirichlet / not solved
  std::vector<int> row_count_;
  std::vector<std::size_t> region_;  ///< per thread: room for its rows of A, from the last assembly
  std::vector<std::uint8_t> grounded_;
  std::vector<int> parent_;
  std::vector<std::uint8_t> reached_;  ///< per unknown: connected to a Dirichlet particle
  std::vector<int> stack_;
  std::vector<double> work_;  ///< CG vectors r, z, p, q; before them, the AMG setup's positions
  AmgPreconditioner amg_;
  std::vector<double> ux_, uy_;  ///< positions of the unknowns (AMG aggregation)
  std::vector<int> floating_root_;  ///< unknown -> root of its floating cluster, -1 if grounded
};

}  // namespace slosh::mps
