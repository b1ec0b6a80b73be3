#include "sim/eval/region_recall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/eval/icp_fitness.h"

namespace uavrecon::eval {

absl::StatusOr<std::vector<RegionRecall>> RecallByRegion(std::span<const Eigen::Vector3f> cloud,
                                                         std::span<const Eigen::Vector3f> samples,
                                                         std::span<const Eigen::Vector3f> normals,
                                                         double recall_threshold_m, int side_bands) {
  if (normals.size() != samples.size()) {
    return absl::InvalidArgumentError(absl::StrCat("normals: ", normals.size(), " for ",
                                                   samples.size(), " samples"));
  }
  if (!(recall_threshold_m > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("recall_threshold_m must be > 0, got ", recall_threshold_m));
  }
  if (side_bands < 1) {
    return absl::InvalidArgumentError(absl::StrCat("side_bands must be >= 1, got ", side_bands));
  }
  const float cos_45 = static_cast<float>(std::cos(std::numbers::pi / 4));
  std::vector<Eigen::Vector3f> top, underside, sides;
  float side_min_z = std::numeric_limits<float>::infinity(), side_max_z = -side_min_z;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (normals[i].z() >= cos_45) {
      top.push_back(samples[i]);
    } else if (normals[i].z() <= -cos_45) {
      underside.push_back(samples[i]);
    } else {
      sides.push_back(samples[i]);
      side_min_z = std::min(side_min_z, samples[i].z());
      side_max_z = std::max(side_max_z, samples[i].z());
    }
  }
  std::vector<RegionRecall> regions;
  auto add = [&](std::string name, const std::vector<Eigen::Vector3f>& region) {
    if (region.empty()) return;
    RegionRecall r;
    r.region = std::move(name);
    r.samples = static_cast<int64_t>(region.size());
    r.share = static_cast<double>(region.size()) / samples.size();
    r.recall = cloud.empty() ? 0.0 : OverlapFraction(cloud, region, recall_threshold_m);
    regions.push_back(std::move(r));
  };
  add("top", top);
  const double band_m = (side_max_z - side_min_z) / side_bands;
  for (int band = 0; band < side_bands && !sides.empty(); ++band) {
    const double lo = side_min_z + band * band_m, hi = side_min_z + (band + 1) * band_m;
    std::vector<Eigen::Vector3f> in_band;
    for (const Eigen::Vector3f& p : sides) {
      const bool last = band == side_bands - 1;
      if (p.z() >= lo && (p.z() < hi || (last && p.z() <= hi))) in_band.push_back(p);
    }
    add(absl::StrFormat("sides z in [%.2f, %.2f) m", lo, hi), in_band);
  }
  add("underside", underside);
  return regions;
}

}  // namespace uavrecon::eval
