// Exact Euclidean nearest neighbour over a growing set of points (DESIGN §3 step 5).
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
// unvisited cell can hold a closer point. Clustered sets stay exact, only slower.
// Not thread-safe; copying allowed (value type).
template <int D>
class NearestIndex {
 public:
  static constexpr size_t kLinearLimit = 48;
  static constexpr double kPointsPerCell = 2.0;

  // The answer to a query: the point's index and its squared distance.
  struct Hit {
    uint32_t index;
    double d2;
  };

  // Creates an empty index whose grid covers `bounds` (grown if points fall outside).
  explicit NearestIndex(const Box<D>& bounds) : lo_(bounds.lo), hi_(bounds.hi) {}

  // Returns the number of points.
  size_t size() const { return points_.size(); }
  // Returns point `i`; requires i < size().
  const Vec<D>& point(size_t i) const { return points_[i]; }

  // Appends `p` and returns its index.
  uint32_t Add(const Vec<D>& p) {
    const uint32_t idx = static_cast<uint32_t>(points_.size());
    points_.push_back(p);
    const size_t n = points_.size();
    if (n < kLinearLimit) return idx;
    if (cells_.empty() || n > 2 * built_size_ || !InsideGrid(p)) {
      Rebuild();
    } else {
      cells_[CellOf(p)].push_back({p, idx});
    }
    return idx;
  }

  // Returns the nearest point to `q`; requires size() > 0.
  Hit Nearest(const Vec<D>& q) const {
    if (cells_.empty()) return LinearNearest(q);
    return GridNearest(q);
  }

  // Returns the nearest point to `q` by scanning every point; requires size() > 0.
  Hit LinearNearest(const Vec<D>& q) const {
    Hit best{0, std::numeric_limits<double>::infinity()};
    const size_t n = points_.size();
    for (size_t i = 0; i < n; ++i) {
      const double d2 = SquaredDistance<D>(points_[i], q);
      if (d2 < best.d2) best = {static_cast<uint32_t>(i), d2};
    }
    return best;
  }

 private:
  struct Entry {
    Vec<D> p;
    uint32_t index;
  };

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
    cells_.assign(total, {});
    for (size_t i = 0; i < points_.size(); ++i)
      cells_[CellOf(points_[i])].push_back({points_[i], static_cast<uint32_t>(i)});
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

  // Scans every cell at Chebyshev distance exactly r from cell c.
  void ScanRing(const Vec<D>& q, const int* c, int r, Hit* best) const {
    const int g = cells_per_dim_;
    int lo[D], hi[D], i[D];
    for (int d = 0; d < D; ++d) {
      lo[d] = std::max(0, c[d] - r);
      hi[d] = std::min(g - 1, c[d] + r);
      i[d] = lo[d];
    }
    while (true) {
      bool on_ring = r == 0;
      size_t cell = 0;
      for (int d = 0; d < D; ++d) {
        on_ring |= (i[d] == c[d] - r) || (i[d] == c[d] + r);
        cell = cell * g + i[d];
      }
      if (on_ring) {
        for (const Entry& e : cells_[cell]) {
          const double d2 = SquaredDistance<D>(e.p, q);
          if (d2 < best->d2 || (d2 == best->d2 && e.index < best->index)) *best = {e.index, d2};
        }
      }
      int d = D - 1;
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
  Vec<D> width_{}, inv_width_{};
  double slack_ = 0.0;
  int cells_per_dim_ = 0;
  size_t built_size_ = 0;
  std::vector<std::vector<Entry>> cells_;
};

}  // namespace dpw
