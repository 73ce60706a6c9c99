#pragma once
// Smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina 1996) as a preconditioner
// of the PPE's conjugate gradients. Aggregates are geometric: the unknowns (particles, then the
// centroids of the aggregates) that fall in one square cell of a grid whose cell grows by
// `coarsening` per level. The tentative piecewise-constant prolongator is smoothed by one damped
// Jacobi step, P = (I - omega D^-1 A) P0, coarse operators are Galerkin, A_c = P^T A P, and the
// coarsest level is solved by a dense LDLT factorisation. One symmetric V-cycle with damped
// Jacobi smoothing is an SPD preconditioner. Every loop is a gather over rows, so the result does
// not depend on the thread count.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace slosh::mps {

/// An allocator whose resize leaves new elements uninitialised: growing a matrix's arrays then
/// touches no page that is not written, so a margin kept for the next step's larger count costs
/// address space, not resident memory.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// The type the PPE matrix and the AMG hierarchy store their entries in. Single precision: the
/// matrices were 12 bytes an entry and the largest part of a step's memory (docs/mps-method.md,
/// section 6), and the solve is bound by reading them. Every product, sum and vector stays in
/// double; only the stored entries are rounded, once each, to a relative 6e-8, sixteen times
/// below the default PPE tolerance of 1e-6. Conjugate gradients then solve the rounded matrix
/// exactly as they solved the double one (its residual is computed with the same stored
/// entries), and the V-cycle stays symmetric (R is P's transpose, entry for entry).
using MatrixValue = float;

/// sum_k val[k] x[idx[k]] over k in [begin, end): one row of a sparse product, in four partial
/// sums added as (s0 + s1) + (s2 + s3), so that a row is not one chain of dependent additions:
/// 3 % off the PPE solve against one running sum (hydrostatic tank, 85,264 particles, one
/// thread, alternating runs; docs/mps-method.md, section 6). A fixed order: the same result for
/// any thread count.
inline double row_times(const int* idx, const MatrixValue* val, int begin, int end, const double* x) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int k = begin;
  for (; k + 4 <= end; k += 4) {
    s0 += static_cast<double>(val[k]) * x[idx[k]];
    s1 += static_cast<double>(val[k + 1]) * x[idx[k + 1]];
    s2 += static_cast<double>(val[k + 2]) * x[idx[k + 2]];
    s3 += static_cast<double>(val[k + 3]) * x[idx[k + 3]];
  }
  for (; k < end; ++k) s0 += static_cast<double>(val[k]) * x[idx[k]];
  return (s0 + s1) + (s2 + s3);
}

struct CsrMatrix {
  int rows = 0, cols = 0;
  std::vector<int> ptr;
  std::vector<int, UninitialisedAllocator<int>> idx;  ///< every entry is written before it is read
  std::vector<MatrixValue, UninitialisedAllocator<MatrixValue>> val;
};

class AmgPreconditioner {
 public:
  /// Builds the hierarchy for the n x n matrix in compressed rows (both triangles), whose unknown
  /// i sits at (x[i], y[i]); `cell` is the level-0 aggregation cell [m].
  void setup(const int* ptr, const int* idx, const MatrixValue* val, int n, const double* x, const double* y,
             double cell);
  /// z = M^-1 r: one V-cycle from z = 0.
  void apply(const double* r, double* z);
  [[nodiscard]] int levels() const noexcept { return static_cast<int>(nlevels_); }
  [[nodiscard]] int coarsest_size() const noexcept { return coarse_n_; }

  // Tuned on the hydrostatic tank at 21,000 and 85,000 particles (docs/mps-method.md, section 6):
  // cells of 3.5 l0 beat 2, 2.5, 3, 4 and 5 l0; a Jacobi weight of 0.8 beat 0.5 and 2/3.
  double coarsening = 3.5;       ///< cell growth per level (aggregates of about coarsening^2)
  int coarsest_target = 300;     ///< stop coarsening below this many unknowns
  double smoother_weight = 0.8;
  double prolongator_weight = 2.0 / 3.0;
  /// Connections weaker than this fraction of the row's largest are left out of the prolongator's
  /// smoothing (0.25: 15% fewer instructions per step than 0 at 6,000 particles, 10.1 against
  /// 9.2 iterations; 0.1 and 0.4 gave 12% and 16%, 9.7 and 10.7 iterations).
  double strength_threshold = 0.25;

 private:
  static constexpr int kGalerkinChunks = 4;  ///< the coarse rows' chunks of A_c = P^T (A P)
  struct Level {
    // this level's matrix: level 0 points at the caller's arrays, the others own theirs
    const int* ptr = nullptr;
    const int* idx = nullptr;
    const MatrixValue* val = nullptr;
    int n = 0;
    CsrMatrix own;
    std::vector<double> inv_diag;
    CsrMatrix p, r;  ///< prolongator to the next level (n x nc) and its transpose
    std::vector<std::size_t> p_region;  ///< per thread: room for its rows of p, from the last setup
    /// the same for each chunk's A P and P^T (A P)
    std::array<std::pair<std::vector<std::size_t>, std::vector<std::size_t>>, kGalerkinChunks> chunk_region;
    std::vector<double> x, b;  ///< this level's correction and right-hand side (levels > 0)
    std::vector<double> t;     ///< scratch
  };
  void cycle(std::size_t l, const double* b, double* x);
  static constexpr std::size_t kMaxLevels = 20;
  std::vector<Level> levels_;  ///< storage, kept between setups; the first nlevels_ are in use
  std::size_t nlevels_ = 0;
  std::vector<int> local_;     ///< fine row -> its row in the chunk's A P, -1 if not in it
  std::vector<int> fine_;      ///< the chunk's fine rows
  Eigen::MatrixXd dense_;      ///< the coarsest matrix, dense
  std::vector<double> cx_, cy_, nx_, ny_;
  Eigen::LDLT<Eigen::MatrixXd> coarse_;
  Eigen::VectorXd coarse_b_, coarse_x_;
  int coarse_n_ = 0;
};

}  // namespace slosh::mps
