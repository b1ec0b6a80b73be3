#include "sim/eval/near_points.h"

#include <algorithm>
#include <cmath>

#include "base/check.h"

namespace uavrecon::eval {
namespace {

// A point within r (in float) may be up to a few float ulps beyond r in exact arithmetic:
// cells this much larger than r keep every such point in a neighbouring cell.
constexpr double kCellMargin = 1.001;
// Above this many cells the table would outgrow the cloud: use the hash map.
constexpr int64_t kMaxDenseCells = 1 << 22;
// Cell indices are clamped to this per axis, so the keys stay inside int64 whatever the
// coordinates (1e30 m read from a file): only points and queries more than 1e5 km out could
// share a wrong cell, and both are far from any ground truth.
constexpr double kMaxCellIndex = 1 << 20;

int64_t CellIndex(double scaled) {
  return static_cast<int64_t>(std::clamp(std::floor(scaled), -1.0, kMaxCellIndex));
}

// FLANN's L2_Simple on three floats, in its order.
float SquaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float result = 0.0f;
  const float d0 = a.x() - b.x();
  result += d0 * d0;
  const float d1 = a.y() - b.y();
  result += d1 * d1;
  const float d2 = a.z() - b.z();
  result += d2 * d2;
  return result;
}

}  // namespace

NearPointIndex::NearPointIndex(std::span<const Eigen::Vector3f> points, double radius_m)
    : radius_squared_(static_cast<float>(radius_m * radius_m)), cell_m_(radius_m * kCellMargin) {
  UAVRECON_CHECK(radius_m > 0.0);
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.empty()) return;
  Eigen::Vector3d lo = finite.front().cast<double>(), hi = lo;
  for (const Eigen::Vector3f& p : finite) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  origin_m_ = lo;
  nx_ = CellIndex((hi.x() - lo.x()) / cell_m_) + 1;
  ny_ = CellIndex((hi.y() - lo.y()) / cell_m_) + 1;
  nz_ = CellIndex((hi.z() - lo.z()) / cell_m_) + 1;
  std::vector<std::pair<CellKey, uint32_t>> keyed(finite.size());
  for (size_t i = 0; i < finite.size(); ++i) {
    const Eigen::Vector3d c = (finite[i].cast<double>() - origin_m_) / cell_m_;
    keyed[i] = {KeyOf(CellIndex(c.x()), CellIndex(c.y()), CellIndex(c.z())),
                static_cast<uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(finite.size());
  for (const auto& [key, index] : keyed) points_.push_back(finite[index]);
  const bool dense = nx_ * ny_ <= kMaxDenseCells && nx_ * ny_ * nz_ <= kMaxDenseCells;
  if (dense) dense_begin_.assign(static_cast<size_t>(nx_ * ny_ * nz_) + 1, 0);
  for (size_t i = 0; i < keyed.size();) {
    size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    if (dense) {
      dense_begin_[static_cast<size_t>(keyed[i].first) + 1] = static_cast<uint32_t>(j - i);
    } else {
      sparse_[keyed[i].first] = {static_cast<uint32_t>(i), static_cast<uint32_t>(j)};
    }
    i = j;
  }
  if (dense) {
    for (size_t k = 1; k < dense_begin_.size(); ++k) dense_begin_[k] += dense_begin_[k - 1];
  }
}

bool NearPointIndex::CellHolds(CellKey key, const Eigen::Vector3f& query) const {
  uint32_t begin = 0, end = 0;
  if (!dense_begin_.empty()) {
    begin = dense_begin_[static_cast<size_t>(key)];
    end = dense_begin_[static_cast<size_t>(key) + 1];
  } else {
    const auto found = sparse_.find(key);
    if (found == sparse_.end()) return false;
    std::tie(begin, end) = found->second;
  }
  for (uint32_t i = begin; i < end; ++i) {
    if (SquaredDistance(query, points_[i]) <= radius_squared_) return true;
  }
  return false;
}

bool NearPointIndex::AnyWithin(const Eigen::Vector3f& query) const {
  if (points_.empty() || !query.allFinite()) return false;
  const Eigen::Vector3d c = (query.cast<double>() - origin_m_) / cell_m_;
  const int64_t cx = CellIndex(c.x()), cy = CellIndex(c.y()), cz = CellIndex(c.z());
  for (int64_t ix = std::max<int64_t>(cx - 1, 0); ix <= std::min(cx + 1, nx_ - 1); ++ix) {
    for (int64_t iy = std::max<int64_t>(cy - 1, 0); iy <= std::min(cy + 1, ny_ - 1); ++iy) {
      for (int64_t iz = std::max<int64_t>(cz - 1, 0); iz <= std::min(cz + 1, nz_ - 1); ++iz) {
        if (CellHolds(KeyOf(ix, iy, iz), query)) return true;
      }
    }
  }
  return false;
}

}  // namespace uavrecon::eval
