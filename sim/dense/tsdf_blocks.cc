#include "sim/dense/tsdf_blocks.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <open3d/pipelines/integration/UniformTSDFVolume.h>

namespace uavrecon::dense::internal {
namespace {

using open3d::pipelines::integration::ScalableTSDFVolume;
using open3d::pipelines::integration::TSDFVolumeColorType;
using open3d::pipelines::integration::UniformTSDFVolume;

std::unique_ptr<ScalableTSDFVolume> EmptyOpen3dVolume(double voxel_length_m, double sdf_trunc_m, int resolution,
                                                      int depth_sampling_stride) {
  return std::make_unique<ScalableTSDFVolume>(voxel_length_m, sdf_trunc_m, TSDFVolumeColorType::NoColor, resolution,
                                              depth_sampling_stride);
}

// Block `index` with `voxels` (tsdf, weight pairs) added to `volume` as
// ScalableTSDFVolume::OpenVolumeUnit makes a unit.
void AddUnit(const Eigen::Vector3i& index, const std::vector<float>& voxels, ScalableTSDFVolume* volume) {
  auto& unit = volume->volume_units_[index];
  unit.volume_ = std::make_shared<UniformTSDFVolume>(volume->volume_unit_length_, volume->volume_unit_resolution_,
                                                     volume->sdf_trunc_, volume->color_type_,
                                                     index.cast<double>() * volume->volume_unit_length_);
  unit.index_ = index;
  auto& target = unit.volume_->voxels_;
  for (size_t i = 0; i < target.size(); ++i) {
    target[i].tsdf_ = voxels[2 * i];
    target[i].weight_ = voxels[2 * i + 1];
  }
}

constexpr size_t kBlocksPerTrim = 256;  // 8 MiB of blocks

}  // namespace

TsdfBlocks::TsdfBlocks(double voxel_length_m, double sdf_trunc_m)
    : voxel_length_m_(voxel_length_m),
      sdf_trunc_m_(sdf_trunc_m),
      // Open3D's own derivation of the block's edge, read back rather than redone.
      block_length_m_(EmptyOpen3dVolume(voxel_length_m, sdf_trunc_m, kResolution, kDepthSamplingStride)
                          ->volume_unit_length_) {}

TsdfBlocks::Block& TsdfBlocks::Open(const Eigen::Vector3i& index) {
  Block& block = blocks_[index];
  if (block.voxels.empty()) {
    block.index = index;
    block.voxels.assign(2 * static_cast<size_t>(kResolution) * kResolution * kResolution, 0.0f);
    made_order_.push_back(index);
  }
  return block;
}

std::unique_ptr<ScalableTSDFVolume> TsdfBlocks::ToOpen3d() const {
  std::unique_ptr<ScalableTSDFVolume> volume =
      EmptyOpen3dVolume(voxel_length_m_, sdf_trunc_m_, kResolution, kDepthSamplingStride);
  for (const Eigen::Vector3i& index : made_order_) AddUnit(index, blocks_.at(index).voxels, volume.get());
  return volume;
}

std::unique_ptr<ScalableTSDFVolume> TsdfBlocks::MoveToOpen3d() {
  std::unique_ptr<ScalableTSDFVolume> volume =
      EmptyOpen3dVolume(voxel_length_m_, sdf_trunc_m_, kResolution, kDepthSamplingStride);
  for (size_t i = 0; i < made_order_.size(); ++i) {
    std::vector<float>& voxels = blocks_.at(made_order_[i]).voxels;
    AddUnit(made_order_[i], voxels, volume.get());
    std::vector<float>().swap(voxels);
    // A block's 32 KiB come from the heap and Open3D's 192 KiB units mostly do not reuse
    // them, so the freed blocks stayed resident (the seed-1 mission's peak 457 MiB) until
    // handed back: glibc's malloc_trim releases the free pages inside its heaps (428 MiB).
#if defined(__GLIBC__)
    if (i % kBlocksPerTrim == kBlocksPerTrim - 1) malloc_trim(0);
#endif
  }
  // A new map, not clear(): a cleared map keeps its buckets, so blocks made after would
  // iterate in another order than in a new volume.
  BlockMap().swap(blocks_);
  made_order_.clear();
  return volume;
}

}  // namespace uavrecon::dense::internal
