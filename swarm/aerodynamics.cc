#include "swarm/aerodynamics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfswarm {

void DownwashField::Build(std::span<const Wake> wakes) {
  // The wakes' columns, and the range they span.
  const std::size_t n = wakes.size();
  scratch_.resize(n);
  std::int64_t x_lo = 0, x_hi = -1, y_lo = 0, y_hi = -1;
  int count = 0;
  radius_max_ = spread_max_ = reach_max_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Wake& w = wakes[i];
    Scratch& s = scratch_[i];
    if (!(w.reach_m > 0) || !w.origin_W.allFinite()) {
      s.bucket = -1;
      continue;
    }
    s = {Cell(w.origin_W.x()), Cell(w.origin_W.y()), 0};
    if (count++ == 0) {
      x_lo = x_hi = s.cx;
      y_lo = y_hi = s.cy;
    } else {
      x_lo = std::min(x_lo, s.cx);
      x_hi = std::max(x_hi, s.cx);
      y_lo = std::min(y_lo, s.cy);
      y_hi = std::max(y_hi, s.cy);
    }
    radius_max_ = std::max(radius_max_, w.radius_m);
    spread_max_ = std::max(spread_max_, w.spread);
    reach_max_ = std::max(reach_max_, w.reach_m);
  }
  // Hash buckets: a power of two, at least twice the vehicles; the dense grid may use twice as
  // many. Allocated for the largest swarm seen.
  std::size_t hash_buckets = 16;
  while (hash_buckets < 2 * n) hash_buckets *= 2;
  const std::size_t capacity = 2 * hash_buckets;
  if (capacity > capacity_) {
    capacity_ = capacity;
    start_.assign(capacity_ + 2, 0);
    fill_.assign(capacity_ + 1, 0);
    bounds_.resize(capacity_ + 1);
    row_top_.resize(capacity_);
    block_top_.resize(capacity_);
  }
  // The span in doubles: cells far apart would overflow an integer difference.
  const double nx = static_cast<double>(x_hi) - static_cast<double>(x_lo) + 3;
  const double ny = static_cast<double>(y_hi) - static_cast<double>(y_lo) + 3;
  dense_ = count > 0 && nx * ny <= static_cast<double>(capacity);
  std::size_t buckets = hash_buckets;
  if (dense_) {
    x0_ = x_lo - 1;
    y0_ = y_lo - 1;
    nx_ = static_cast<std::int64_t>(nx);
    ny_ = static_cast<std::int64_t>(ny);
    buckets = static_cast<std::size_t>(nx_ * ny_);
  } else {
    mask_ = static_cast<std::uint32_t>(hash_buckets - 1);
  }
  sentinel_ = static_cast<std::uint32_t>(buckets);
  std::fill(start_.begin(), start_.begin() + buckets + 2, 0);
  for (std::size_t i = 0; i < n; ++i) {
    Scratch& s = scratch_[i];
    if (s.bucket < 0) continue;
    const std::uint32_t b = Bucket(s.cx, s.cy);
    s.bucket = static_cast<std::int32_t>(b);
    const Eigen::Vector3d& o = wakes[i].origin_W;
    Bounds& box = bounds_[b];
    if (start_[b + 1]++ == 0) {
      box = {o.x(), o.x(), o.y(), o.y(), o.z(), o.z()};
    } else {
      box = {std::min(box.x_lo, o.x()), std::max(box.x_hi, o.x()), std::min(box.y_lo, o.y()),
             std::max(box.y_hi, o.y()), std::min(box.z_lo, o.z()), std::max(box.z_hi, o.z())};
    }
  }
  if (dense_) {
    // The highest origin in each 3 x 3 block of columns (inner columns only: Sample asks only
    // about a drone in one), as the maximum over rows of the maximum over columns.
    constexpr double kNone = -std::numeric_limits<double>::infinity();
    auto top = [&](std::int64_t b) { return start_[b + 1] > 0 ? bounds_[b].z_hi : kNone; };
    for (std::int64_t iy = 0; iy < ny_; ++iy) {
      for (std::int64_t ix = 1; ix < nx_ - 1; ++ix) {
        const std::int64_t b = iy * nx_ + ix;
        row_top_[b] = std::max(std::max(top(b - 1), top(b)), top(b + 1));
      }
    }
    for (std::int64_t iy = 1; iy < ny_ - 1; ++iy) {
      for (std::int64_t ix = 1; ix < nx_ - 1; ++ix) {
        const std::int64_t b = iy * nx_ + ix;
        block_top_[b] = std::max(std::max(row_top_[b - nx_], row_top_[b]), row_top_[b + nx_]);
      }
    }
  }
  for (std::size_t b = 1; b < buckets + 2; ++b) start_[b] += start_[b - 1];
  entries_.resize(count);
  std::copy(start_.begin(), start_.begin() + buckets + 1, fill_.begin());
  for (std::size_t i = 0; i < n; ++i) {
    const Scratch& s = scratch_[i];
    if (s.bucket < 0) continue;
    entries_[fill_[s.bucket]++] = {wakes[i], static_cast<std::int32_t>(i),
                                   static_cast<std::int32_t>(s.cx),
                                   static_cast<std::int32_t>(s.cy)};
  }
}

}  // namespace cfswarm
