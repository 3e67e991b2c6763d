// Exact Euclidean nearest neighbour over a growing set of points (docs/design.md §3 step 5).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/box.h"

namespace dpw {

// Returns Σ_d (a_d − b_d)², summed in dimension order (the one distance every path uses).
template <int D>
inline double SquaredDistance(const Vec<D>& a, const Vec<D>& b) {
  double s = 0.0;
  for (int d = 0; d < D; ++d) {
    const double t = a[d] - b[d];
    s += t * t;
  }
  return s;
}

// A set of points in R^D, indexed 0, 1, … in insertion order, answering exact nearest
// neighbour queries: the point of least SquaredDistance, ties to the lowest index.
// Below kLinearLimit points a linear scan; from there a uniform grid over the bounding
// box with about kPointsPerCell points a cell, rebuilt whenever the set doubles (or a
// point falls outside the box), searched ring by ring around the query's cell until no
// unvisited cell can hold a closer point. Cells are stored flat, row-major, with room
// for kInline points each (more spill to a side list), so a ring's cells along the last
// dimension are one contiguous run of memory. Clustered sets stay exact, only slower.
// Not thread-safe; copying allowed (value type).
template <int D>
class NearestIndex {
 public:
  // Default size from which the grid is used (measured: dpw-bench-learner).
  static constexpr size_t kLinearLimit = 32;
  static constexpr double kPointsPerCell = 1.5;
  static constexpr int kInline = 4;

  // The answer to a query: the point's index and its squared distance.
  struct Hit {
    uint32_t index;
    double d2;
  };

  // Creates an empty index whose grid covers `bounds` (grown if points fall outside),
  // scanning linearly below `linear_limit` points (>= 1).
  explicit NearestIndex(const Box<D>& bounds, size_t linear_limit = kLinearLimit)
      : lo_(bounds.lo), hi_(bounds.hi), linear_limit_(std::max<size_t>(1, linear_limit)) {}

  // Returns the number of points.
  size_t size() const { return points_.size(); }
  // Returns point `i`; requires i < size().
  const Vec<D>& point(size_t i) const { return points_[i]; }

  // Appends `p` and returns its index.
  uint32_t Add(const Vec<D>& p) {
    const uint32_t idx = static_cast<uint32_t>(points_.size());
    points_.push_back(p);
    const size_t n = points_.size();
    if (n < linear_limit_) return idx;
    if (cells_.empty() || n > 2 * built_size_ || !InsideGrid(p)) {
      Rebuild();
    } else {
      Insert(CellOf(p), {p, idx});
    }
    return idx;
  }

  // Returns the nearest point to `q`; requires size() > 0.
  Hit Nearest(const Vec<D>& q) const {
    if (cells_.empty()) return LinearNearest(q);
    return GridNearest(q);
  }

  // Returns the nearest point to `q` by scanning every point; requires size() > 0.
  // Four interleaved lanes, each keeping its first minimum; merged to the lowest index.
  Hit LinearNearest(const Vec<D>& q) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double best[4] = {kInf, kInf, kInf, kInf};
    uint32_t idx[4] = {0, 0, 0, 0};
    const uint32_t n = static_cast<uint32_t>(points_.size());
    const Vec<D>* p = points_.data();
    uint32_t i = 0;
    for (; i + 4 <= n; i += 4) {
      for (uint32_t l = 0; l < 4; ++l) {
        const double d2 = SquaredDistance<D>(p[i + l], q);
        const bool lt = d2 < best[l];
        best[l] = lt ? d2 : best[l];
        idx[l] = lt ? i + l : idx[l];
      }
    }
    for (; i < n; ++i) {
      const double d2 = SquaredDistance<D>(p[i], q);
      if (d2 < best[0] || (d2 == best[0] && i < idx[0])) best[0] = d2, idx[0] = i;
    }
    Hit hit{idx[0], best[0]};
    for (int l = 1; l < 4; ++l)
      if (best[l] < hit.d2 || (best[l] == hit.d2 && idx[l] < hit.index)) hit = {idx[l], best[l]};
    return hit;
  }

 private:
  struct Entry {
    Vec<D> p;
    uint32_t index;
  };
  struct Cell {
    uint32_t count = 0;                 // entries held, inline and spilled
    uint32_t spill = kNoSpill;          // index into spill_ when count > kInline
    Entry inline_entries[kInline];
  };
  static constexpr uint32_t kNoSpill = std::numeric_limits<uint32_t>::max();

  void Insert(size_t cell_index, const Entry& e) {
    Cell& cell = cells_[cell_index];
    if (cell.count < kInline) {
      cell.inline_entries[cell.count++] = e;
      return;
    }
    if (cell.spill == kNoSpill) {
      cell.spill = static_cast<uint32_t>(spill_.size());
      spill_.emplace_back();
    }
    spill_[cell.spill].push_back(e);
    ++cell.count;
  }

  // Scans the cells [first, last] (contiguous in memory) for a closer point.
  void ScanRun(const Vec<D>& q, size_t first, size_t last, Hit* best) const {
    for (size_t ci = first; ci <= last; ++ci) {
      const Cell& cell = cells_[ci];
      const uint32_t inl = cell.count < kInline ? cell.count : kInline;
      for (uint32_t j = 0; j < inl; ++j) Consider(cell.inline_entries[j], q, best);
      if (cell.count > kInline)
        for (const Entry& e : spill_[cell.spill]) Consider(e, q, best);
    }
  }

  static void Consider(const Entry& e, const Vec<D>& q, Hit* best) {
    const double d2 = SquaredDistance<D>(e.p, q);
    if (d2 < best->d2 || (d2 == best->d2 && e.index < best->index)) *best = {e.index, d2};
  }

  bool InsideGrid(const Vec<D>& p) const {
    for (int d = 0; d < D; ++d)
      if (!(p[d] >= lo_[d] && p[d] <= hi_[d])) return false;
    return true;
  }

  int CellCoord(double x, int d) const {
    const double t = (x - lo_[d]) * inv_width_[d];
    if (!(t > 0.0)) return 0;
    const int c = t >= static_cast<double>(cells_per_dim_) ? cells_per_dim_ - 1 : static_cast<int>(t);
    return std::min(c, cells_per_dim_ - 1);
  }

  size_t CellOf(const Vec<D>& p) const {
    size_t cell = 0;
    for (int d = 0; d < D; ++d) cell = cell * cells_per_dim_ + CellCoord(p[d], d);
    return cell;
  }

  void Rebuild() {
    for (const auto& p : points_) {
      for (int d = 0; d < D; ++d) {
        if (p[d] < lo_[d]) lo_[d] = p[d] - 0.01 * (hi_[d] - p[d]);
        if (p[d] > hi_[d]) hi_[d] = p[d] + 0.01 * (p[d] - lo_[d]);
      }
    }
    const double n = static_cast<double>(points_.size());
    cells_per_dim_ = std::max(1, static_cast<int>(std::pow(n / kPointsPerCell, 1.0 / D)));
    size_t total = 1;
    for (int d = 0; d < D; ++d) {
      const double extent = std::max(hi_[d] - lo_[d], 1e-300);
      width_[d] = extent / cells_per_dim_;
      inv_width_[d] = cells_per_dim_ / extent;
      // Slack for rounding in cell assignment: far below any real gap between points.
      slack_ = std::max(slack_, 1e-9 * (std::fabs(lo_[d]) + extent));
      total *= static_cast<size_t>(cells_per_dim_);
    }
    cells_.assign(total, Cell{});
    spill_.clear();
    for (size_t i = 0; i < points_.size(); ++i)
      Insert(CellOf(points_[i]), {points_[i], static_cast<uint32_t>(i)});
    built_size_ = points_.size();
  }

  Hit GridNearest(const Vec<D>& q) const {
    int c[D];
    for (int d = 0; d < D; ++d) c[d] = CellCoord(q[d], d);
    Hit best{std::numeric_limits<uint32_t>::max(), std::numeric_limits<double>::infinity()};
    const int g = cells_per_dim_;
    for (int r = 0;; ++r) {
      ScanRing(q, c, r, &best);
      // Lower bound on the distance from q to any cell outside the block of radius r.
      double bound = std::numeric_limits<double>::infinity();
      for (int d = 0; d < D; ++d) {
        if (c[d] - r > 0) bound = std::min(bound, q[d] - (lo_[d] + (c[d] - r) * width_[d]));
        if (c[d] + r < g - 1) bound = std::min(bound, lo_[d] + (c[d] + r + 1) * width_[d] - q[d]);
      }
      if (bound == std::numeric_limits<double>::infinity()) break;  // every cell scanned
      const double b = bound - slack_;
      if (b > 0.0 && b * b > best.d2) break;
    }
    return best;
  }

  // Scans every cell at Chebyshev distance exactly r from cell c: over the first D−1
  // dimensions an odometer; along the last, a whole contiguous run where the row is on
  // the ring, else only the run's two end cells.
  void ScanRing(const Vec<D>& q, const int* c, int r, Hit* best) const {
    const int g = cells_per_dim_;
    constexpr int kLast = D - 1;
    const int run_lo = std::max(0, c[kLast] - r), run_hi = std::min(g - 1, c[kLast] + r);
    int lo[D], hi[D], i[D];
    for (int d = 0; d < kLast; ++d) {
      lo[d] = std::max(0, c[d] - r);
      hi[d] = std::min(g - 1, c[d] + r);
      i[d] = lo[d];
    }
    while (true) {
      bool on_ring = r == 0;
      size_t row = 0;
      for (int d = 0; d < kLast; ++d) {
        on_ring |= (i[d] == c[d] - r) || (i[d] == c[d] + r);
        row = row * g + i[d];
      }
      const size_t base = row * g;
      if (on_ring) {
        ScanRun(q, base + run_lo, base + run_hi, best);
      } else {
        if (c[kLast] - r >= 0) ScanRun(q, base + c[kLast] - r, base + c[kLast] - r, best);
        if (c[kLast] + r <= g - 1) ScanRun(q, base + c[kLast] + r, base + c[kLast] + r, best);
      }
      int d = kLast - 1;
      while (d >= 0 && i[d] == hi[d]) {
        i[d] = lo[d];
        --d;
      }
      if (d < 0) break;
      ++i[d];
    }
  }

  std::vector<Vec<D>> points_;
  Vec<D> lo_, hi_;
  size_t linear_limit_;
  Vec<D> width_{}, inv_width_{};
  double slack_ = 0.0;
  int cells_per_dim_ = 0;
  size_t built_size_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::vector<Entry>> spill_;
};

}  // namespace dpw
