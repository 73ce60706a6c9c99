#include "slosh/mps/amg.hpp"
#include "slosh/mps/thread_regions.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace slosh::mps {

namespace {

/// v.resize(n), with 1/16 of headroom when the storage must grow: the sizes wander a little
/// from one step's hierarchy to the next, and an exact fit would reallocate at every step.
template <class V>
void resize_reusing(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}
/// v.assign(n, value), with the same headroom.
template <class T>
void assign_reusing(std::vector<T>& v, std::size_t n, T value) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.assign(n, value);
}

void spmv(const int* ptr, const int* idx, const MatrixValue* val, int n, const double* x, double* y) {
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    y[i] = row_times(idx, val, ptr[i], ptr[i + 1], x);
  }
}

/// Geometric aggregation: unknowns in one cell of a grid of spacing `cell` form an aggregate,
/// numbered in order of first appearance (deterministic). Returns the number of aggregates and
/// their centroids.
int aggregate(int n, const double* x, const double* y, double cell, std::vector<int>& agg,
              std::vector<double>& ax, std::vector<double>& ay) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::runtime_error("AMG aggregation: unknown " + std::to_string(i) + " has a position that is not finite");
    x0 = std::min(x0, x[i]); x1 = std::max(x1, x[i]);
    y0 = std::min(y0, y[i]); y1 = std::max(y1, y[i]);
  }
  // The grid's size in cells, checked before it is cast: positions spread over more cells than
  // max(64 n, 1e7) (a particle thrown far out, 40 MB of grid) are not aggregated (a
  // runtime_error: the caller falls back to another preconditioner, and the step's own checks
  // report the particle).
  const double ex = (x1 - x0) / cell, ey = (y1 - y0) / cell;
  if (!(ex >= 0.0 && ey >= 0.0 && (ex + 1.0) * (ey + 1.0) <= std::max(64.0 * n, 1e7)))
    throw std::runtime_error("AMG aggregation: positions span " + std::to_string(ex) + " x " + std::to_string(ey) +
                             " cells of " + std::to_string(cell) + " m");
  const auto gx = static_cast<long>(ex) + 1, gy = static_cast<long>(ey) + 1;
  std::vector<int> grid(static_cast<std::size_t>(gx * gy), -1);
  resize_reusing(agg, static_cast<std::size_t>(n));
  int na = 0;
  for (int i = 0; i < n; ++i) {
    const long c = static_cast<long>((y[i] - y0) / cell) * gx + static_cast<long>((x[i] - x0) / cell);
    int& g = grid[static_cast<std::size_t>(c)];
    if (g < 0) g = na++;
    agg[static_cast<std::size_t>(i)] = g;
  }
  assign_reusing(ax, static_cast<std::size_t>(na), 0.0);
  assign_reusing(ay, static_cast<std::size_t>(na), 0.0);
  std::vector<int> count(static_cast<std::size_t>(na), 0);
  for (int i = 0; i < n; ++i) {
    const auto a = static_cast<std::size_t>(agg[static_cast<std::size_t>(i)]);
    ax[a] += x[i];
    ay[a] += y[i];
    ++count[a];
  }
  for (std::size_t a = 0; a < ax.size(); ++a) {
    ax[a] /= count[a];
    ay[a] /= count[a];
  }
  return na;
}

/// C = A B for A in compressed rows (rows_a x inner) and B (inner x cols_b), Gustavson's
/// row-by-row product, columns in order of first encounter. Written into c, whose storage is
/// reused: a setup every step then allocates nothing new once the hierarchy has reached its size
/// (fresh pages cost 16 % of the step at 85,000 particles). One pass where it can: each thread
/// fills its block of rows into its own region of c, sized from the last product's count
/// (`region`, per thread, updated here) with a 5 % margin, and the regions are then moved
/// together. Without a last count, or if a region overflows, a counting pass and a filling pass
/// (the counting pass was 28 % of the products' instructions). Each row is summed in double (in
/// `acc`, by position in the row) and its entries rounded to MatrixValue once, at the row's end.
/// Row i of the product is row `arows[i]` of A when `arows` is given (a subset of A's rows), and
/// A's column j stands for B's row `acols[j]` when `acols` is given (B holds a subset of rows).
void multiply(const int* aptr, const int* aidx, const MatrixValue* aval, int rows_a, const int* arows,
              const int* acols, const CsrMatrix& b, CsrMatrix& c, std::vector<std::size_t>& region) {
  c.rows = rows_a;
  c.cols = b.cols;
  assign_reusing(c.ptr, static_cast<std::size_t>(rows_a) + 1, 0);
  RegionFill fill(region, static_cast<std::size_t>(omp_get_max_threads()));
  const bool counted = fill.fresh;
  const auto& base = fill.start;
  auto& used = fill.used;
  bool overflow = false;
  if (!counted) {
    resize_reusing(c.idx, base.back());
    resize_reusing(c.val, base.back());
    // one pass into the regions
#pragma omp parallel reduction(|| : overflow)
    {
      std::vector<std::size_t> pos(static_cast<std::size_t>(b.cols), 0);
      std::vector<double> acc(static_cast<std::size_t>(b.cols));
      const auto tid = static_cast<std::size_t>(omp_get_thread_num());
      std::size_t k = base[tid];
      const std::size_t end = base[tid + 1];
      bool full = false;
#pragma omp for schedule(static)
      for (int i = 0; i < rows_a; ++i) {
        if (full) continue;  // this thread's region is too small: the passes below redo all rows
        const std::size_t start = k;
        const int ai = arows != nullptr ? arows[i] : i;
        for (int q0 = aptr[ai]; q0 < aptr[ai + 1] && !full; ++q0) {
          const int j = acols != nullptr ? acols[aidx[q0]] : aidx[q0];
          const double a = aval[q0];
          for (int q = b.ptr[static_cast<std::size_t>(j)]; q < b.ptr[static_cast<std::size_t>(j) + 1]; ++q) {
            const int col = b.idx[static_cast<std::size_t>(q)];
            std::size_t& p = pos[static_cast<std::size_t>(col)];
            if (p < start || p >= k || c.idx[p] != col) {
              if (k == end) {
                full = true;
                break;
              }
              p = k++;
              c.idx[p] = col;
              acc[p - start] = 0.0;
            }
            acc[p - start] += a * static_cast<double>(b.val[static_cast<std::size_t>(q)]);
          }
        }
        if (!full)
          for (std::size_t p = start; p < k; ++p) c.val[p] = static_cast<MatrixValue>(acc[p - start]);
        c.ptr[static_cast<std::size_t>(i) + 1] = static_cast<int>(k - start);
      }
      used[tid] = k - base[tid];
      overflow = overflow || full;
    }
  }
  if (counted || overflow) {
#pragma omp parallel
    {
      std::vector<int> marker(static_cast<std::size_t>(b.cols), -1);
      std::size_t mine = 0;
#pragma omp for schedule(static)
      for (int i = 0; i < rows_a; ++i) {
        int count = 0;
        const int ai = arows != nullptr ? arows[i] : i;
        for (int k = aptr[ai]; k < aptr[ai + 1]; ++k) {
          const int j = acols != nullptr ? acols[aidx[k]] : aidx[k];
          for (int q = b.ptr[static_cast<std::size_t>(j)]; q < b.ptr[static_cast<std::size_t>(j) + 1]; ++q) {
            const int col = b.idx[static_cast<std::size_t>(q)];
            if (marker[static_cast<std::size_t>(col)] != i) {
              marker[static_cast<std::size_t>(col)] = i;
              ++count;
            }
          }
        }
        c.ptr[static_cast<std::size_t>(i) + 1] = count;
        mine += static_cast<std::size_t>(count);
      }
      used[static_cast<std::size_t>(omp_get_thread_num())] = mine;  // each thread's rows, counted
    }
  }
  for (int i = 0; i < rows_a; ++i) c.ptr[static_cast<std::size_t>(i) + 1] += c.ptr[static_cast<std::size_t>(i)];
  const auto nnz = static_cast<std::size_t>(c.ptr.back());
  if (counted || overflow) {
    resize_reusing(c.idx, nnz);
    resize_reusing(c.val, nnz);
#pragma omp parallel
    {
      std::vector<int> pos(static_cast<std::size_t>(b.cols), -1);
      std::vector<double> acc(static_cast<std::size_t>(b.cols));
#pragma omp for schedule(static)
      for (int i = 0; i < rows_a; ++i) {
        const int start = c.ptr[static_cast<std::size_t>(i)];
        int end = start;
        const int ai = arows != nullptr ? arows[i] : i;
        for (int k = aptr[ai]; k < aptr[ai + 1]; ++k) {
          const int j = acols != nullptr ? acols[aidx[k]] : aidx[k];
          const double a = aval[k];
          for (int q = b.ptr[static_cast<std::size_t>(j)]; q < b.ptr[static_cast<std::size_t>(j) + 1]; ++q) {
            const int col = b.idx[static_cast<std::size_t>(q)];
            int& p = pos[static_cast<std::size_t>(col)];
            if (p < start || p >= end || c.idx[static_cast<std::size_t>(p)] != col) {
              p = end++;
              c.idx[static_cast<std::size_t>(p)] = col;
              acc[static_cast<std::size_t>(p - start)] = 0.0;
            }
            acc[static_cast<std::size_t>(p - start)] += a * static_cast<double>(b.val[static_cast<std::size_t>(q)]);
          }
        }
        for (int p = start; p < end; ++p)
          c.val[static_cast<std::size_t>(p)] = static_cast<MatrixValue>(acc[static_cast<std::size_t>(p - start)]);
      }
    }
  } else {
    compact_regions(base, used, c.idx.data(), c.val.data());
    c.idx.resize(nnz);
    c.val.resize(nnz);
  }
  size_regions(region, used, 0.05, 64);
}

void transpose(const CsrMatrix& a, CsrMatrix& t) {
  t.rows = a.cols;
  t.cols = a.rows;
  assign_reusing(t.ptr, static_cast<std::size_t>(t.rows) + 1, 0);
  for (int c : a.idx) ++t.ptr[static_cast<std::size_t>(c) + 1];
  for (int i = 0; i < t.rows; ++i) t.ptr[static_cast<std::size_t>(i) + 1] += t.ptr[static_cast<std::size_t>(i)];
  resize_reusing(t.idx, a.idx.size());
  resize_reusing(t.val, a.val.size());
  std::vector<int> fill(t.ptr.begin(), t.ptr.end() - 1);
  for (int i = 0; i < a.rows; ++i)
    for (int k = a.ptr[static_cast<std::size_t>(i)]; k < a.ptr[static_cast<std::size_t>(i) + 1]; ++k) {
      const auto c = static_cast<std::size_t>(a.idx[static_cast<std::size_t>(k)]);
      const auto p = static_cast<std::size_t>(fill[c]++);
      t.idx[p] = i;
      t.val[p] = a.val[static_cast<std::size_t>(k)];
    }
}

void inverse_diagonal(const int* ptr, const int* idx, const MatrixValue* val, int n, std::vector<double>& d) {
  assign_reusing(d, static_cast<std::size_t>(n), 1.0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    for (int k = ptr[i]; k < ptr[i + 1]; ++k)
      if (idx[k] == i) {
        d[static_cast<std::size_t>(i)] = 1.0 / static_cast<double>(val[k]);
        break;
      }
}

}  // namespace

void AmgPreconditioner::setup(const int* ptr, const int* idx, const MatrixValue* val, int n, const double* x,
                              const double* y, double cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("AMG setup: the aggregation cell must be positive and finite, got " +
                                std::to_string(cell) + " m");
  // The levels' storage outlives each setup and is reused (never shrunk, never moved, so the
  // pointers into each level's own matrix stay valid); nlevels_ are in use.
  if (levels_.size() < kMaxLevels) levels_.resize(kMaxLevels);
  nlevels_ = 1;
  Level& first = levels_[0];
  first.ptr = ptr;
  first.idx = idx;
  first.val = val;
  first.n = n;
  // positions of the level being coarsened: the caller's for level 0 (no copy), then the
  // centroids of the last level's aggregates
  const double* lx = x;
  const double* ly = y;
  double c = cell;
  std::vector<int> agg;
  std::vector<std::pair<int, double>> entries;
  // A P and P^T (A P) of one chunk of the coarse rows (below): local, so that they are freed
  // before the solve.
  CsrMatrix ap, rap;
  while (levels_[nlevels_ - 1].n > coarsest_target && nlevels_ < kMaxLevels) {
    Level& L = levels_[nlevels_ - 1];
    const int ln = L.n;
    const int na = aggregate(ln, lx, ly, c, agg, nx_, ny_);
    if (na >= ln) {  // nothing merged at this cell size: grow it
      c *= coarsening;
      continue;
    }
    inverse_diagonal(L.ptr, L.idx, L.val, ln, L.inv_diag);
    // Smoothed prolongator P = (I - w D^-1 A) P0: row i puts 1 on agg(i) and -w a_ik / a_ii on
    // agg(k) for every k of its row (duplicates merged).
    CsrMatrix& P = L.p;
    P.rows = ln;
    P.cols = na;
    assign_reusing(P.ptr, static_cast<std::size_t>(ln) + 1, 0);
    const double w = prolongator_weight;
    // Strength filter (Vanek et al. 1996): the smoothing uses only connections with
    // |a_ij| >= theta max_k |a_ik|; dropped entries are added to the diagonal, which keeps the
    // row sums. It keeps P, and with it the Galerkin products, sparse.
    const double theta = strength_threshold;
    auto row_entries = [&](int i, std::vector<std::pair<int, double>>& e) {
      e.clear();
      double amax = 0.0, diag = 0.0;
      for (int k = L.ptr[i]; k < L.ptr[i + 1]; ++k) {
        if (L.idx[k] == i) diag = L.val[k];
        else amax = std::max(amax, std::abs(static_cast<double>(L.val[k])));
      }
      double dropped = 0.0;
      for (int k = L.ptr[i]; k < L.ptr[i + 1]; ++k)
        if (L.idx[k] != i && std::abs(L.val[k]) < theta * amax) dropped += L.val[k];
      const double s = -w / (diag + dropped);
      e.emplace_back(agg[static_cast<std::size_t>(i)], 1.0);
      for (int k = L.ptr[i]; k < L.ptr[i + 1]; ++k) {
        const bool self = L.idx[k] == i;
        if (!self && std::abs(L.val[k]) < theta * amax) continue;
        const int a = agg[static_cast<std::size_t>(L.idx[k])];
        const double v = s * (self ? diag + dropped : L.val[k]);
        bool found = false;
        for (auto& [col, val2] : e)
          if (col == a) {
            val2 += v;
            found = true;
            break;
          }
        if (!found) e.emplace_back(a, v);
      }
    };
    // One evaluation per row where it can: each thread writes its block of rows into its own
    // region of P, sized from the last setup's count with a margin, and the regions are then
    // moved together (as the neighbour list is built). Without a last count, or if a region
    // overflows, a counting pass and a filling pass. Twice the evaluation was 3 % of a step at
    // 85,000 particles; the regions cost no memory beyond P's own 10 % margin.
    RegionFill fill(L.p_region, static_cast<std::size_t>(omp_get_max_threads()));
    const bool counted = fill.fresh;
    const auto& base = fill.start;
    auto& used = fill.used;
    if (!counted) {
      resize_reusing(P.idx, base.back());
      resize_reusing(P.val, base.back());
    }
    bool overflow = false;
#pragma omp parallel private(entries) reduction(|| : overflow)
    {
      const auto tid = static_cast<std::size_t>(omp_get_thread_num());
      std::size_t k = base[tid];
      const std::size_t end = base[tid + 1];
#pragma omp for schedule(static)
      for (int i = 0; i < ln; ++i) {
        row_entries(i, entries);
        P.ptr[static_cast<std::size_t>(i) + 1] = static_cast<int>(entries.size());
        for (const auto& [col, v] : entries) {
          if (!counted && k < end) {
            P.idx[k] = col;
            P.val[k] = static_cast<MatrixValue>(v);
          }
          ++k;
        }
      }
      used[tid] = k - base[tid];
      overflow = overflow || k > end;
    }
    for (int i = 0; i < ln; ++i) P.ptr[static_cast<std::size_t>(i) + 1] += P.ptr[static_cast<std::size_t>(i)];
    const auto nnz = static_cast<std::size_t>(P.ptr.back());
    if (counted || overflow) {
      resize_reusing(P.idx, nnz);
      resize_reusing(P.val, nnz);
#pragma omp parallel private(entries)
      {
#pragma omp for schedule(static)
        for (int i = 0; i < ln; ++i) {
          row_entries(i, entries);
          auto q = static_cast<std::size_t>(P.ptr[static_cast<std::size_t>(i)]);
          for (const auto& [col, v] : entries) {
            P.idx[q] = col;
            P.val[q] = static_cast<MatrixValue>(v);
            ++q;
          }
        }
      }
    } else {
      compact_regions(base, used, P.idx.data(), P.val.data());
      P.idx.resize(nnz);
      P.val.resize(nnz);
    }
    size_regions(L.p_region, used, 0.1, 256);
    transpose(P, L.r);
    // A_c = P^T (A P), a chunk of its rows at a time. The product A P, whole, was the largest
    // transient of the step (7.3 MB at 85,000 particles, the step's peak memory); a chunk needs
    // only the rows of A P that its rows of P^T reach. Each row of A P and of A_c is computed as
    // by the whole product, so A_c is the same bit for bit.
    Level& next = levels_[nlevels_];
    CsrMatrix& ac = next.own;
    ac.rows = na;
    ac.cols = na;
    assign_reusing(ac.ptr, static_cast<std::size_t>(na) + 1, 0);
    assign_reusing(local_, static_cast<std::size_t>(ln), -1);
    std::size_t ac_nnz = 0;
    const int chunks = std::min(kGalerkinChunks, na);
    for (int ch = 0; ch < chunks; ++ch) {
      const auto i0 = static_cast<int>(static_cast<long>(na) * ch / chunks);
      const auto i1 = static_cast<int>(static_cast<long>(na) * (ch + 1) / chunks);
      fine_.clear();
      for (int q = L.r.ptr[static_cast<std::size_t>(i0)]; q < L.r.ptr[static_cast<std::size_t>(i1)]; ++q) {
        const auto j = static_cast<std::size_t>(L.r.idx[static_cast<std::size_t>(q)]);
        if (local_[j] < 0) {
          local_[j] = static_cast<int>(fine_.size());
          fine_.push_back(static_cast<int>(j));
        }
      }
      auto& reg = L.chunk_region[static_cast<std::size_t>(ch)];
      multiply(L.ptr, L.idx, L.val, static_cast<int>(fine_.size()), fine_.data(), nullptr, P, ap, reg.first);
      multiply(L.r.ptr.data() + i0, L.r.idx.data(), L.r.val.data(), i1 - i0, nullptr, local_.data(), ap, rap,
               reg.second);
      const auto m = static_cast<std::size_t>(rap.ptr.back());
      resize_reusing(ac.idx, ac_nnz + m);
      resize_reusing(ac.val, ac_nnz + m);
      std::copy(rap.idx.begin(), rap.idx.begin() + static_cast<long>(m), ac.idx.begin() + static_cast<long>(ac_nnz));
      std::copy(rap.val.begin(), rap.val.begin() + static_cast<long>(m), ac.val.begin() + static_cast<long>(ac_nnz));
      for (int i = 0; i < i1 - i0; ++i)
        ac.ptr[static_cast<std::size_t>(i0 + i) + 1] = static_cast<int>(ac_nnz) + rap.ptr[static_cast<std::size_t>(i) + 1];
      ac_nnz += m;
      for (const int j : fine_) local_[static_cast<std::size_t>(j)] = -1;
    }
    next.ptr = next.own.ptr.data();
    next.idx = next.own.idx.data();
    next.val = next.own.val.data();
    next.n = na;
    assign_reusing(next.x, static_cast<std::size_t>(na), 0.0);
    assign_reusing(next.b, static_cast<std::size_t>(na), 0.0);
    assign_reusing(L.t, static_cast<std::size_t>(ln), 0.0);
    ++nlevels_;
    cx_.swap(nx_);
    cy_.swap(ny_);
    lx = cx_.data();
    ly = cy_.data();
    c *= coarsening;
  }
  // Coarsest level: dense LDLT (robust also for a nearly singular regularised cluster).
  const Level& C = levels_[nlevels_ - 1];
  coarse_n_ = C.n;
  dense_.setZero(C.n, C.n);
  for (int i = 0; i < C.n; ++i)
    for (int k = C.ptr[i]; k < C.ptr[i + 1]; ++k) dense_(i, C.idx[k]) += C.val[k];
  coarse_.compute(dense_);
  if (coarse_.info() != Eigen::Success) throw std::runtime_error("AMG: the coarsest matrix cannot be factorised");
  coarse_b_.resize(C.n);
  coarse_x_.resize(C.n);
}

void AmgPreconditioner::cycle(std::size_t l, const double* b, double* x) {
  if (l + 1 == nlevels_) {  // coarsest
    const int n = levels_[l].n;
    for (int i = 0; i < n; ++i) coarse_b_[i] = b[i];
    coarse_x_ = coarse_.solve(coarse_b_);
    for (int i = 0; i < n; ++i) x[i] = coarse_x_[i];
    return;
  }
  Level& L = levels_[l];
  Level& C = levels_[l + 1];
  const int n = L.n;
  const double w = smoother_weight;
  // pre-smoothing from zero
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) x[i] = w * L.inv_diag[static_cast<std::size_t>(i)] * b[i];
  // residual, restriction, coarse correction, prolongation
  spmv(L.ptr, L.idx, L.val, n, x, L.t.data());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) L.t[static_cast<std::size_t>(i)] = b[i] - L.t[static_cast<std::size_t>(i)];
  spmv(L.r.ptr.data(), L.r.idx.data(), L.r.val.data(), C.n, L.t.data(), C.b.data());
  cycle(l + 1, C.b.data(), C.x.data());
  spmv(L.p.ptr.data(), L.p.idx.data(), L.p.val.data(), n, C.x.data(), L.t.data());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) x[i] += L.t[static_cast<std::size_t>(i)];
  // post-smoothing
  spmv(L.ptr, L.idx, L.val, n, x, L.t.data());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    x[i] += w * L.inv_diag[static_cast<std::size_t>(i)] * (b[i] - L.t[static_cast<std::size_t>(i)]);
}

void AmgPreconditioner::apply(const double* r, double* z) { cycle(0, r, z); }

}  // namespace slosh::mps
