// TsdfBlocks' contract: blocks made zeroed and once, iterated in the order of Open3D's own unit
// map after the same openings, and copied into Open3D's form with every voxel and that order,
// by ToOpen3d and by MoveToOpen3d (which leaves a map that orders new blocks as a new one).
#include "sim/dense/tsdf_blocks.h"

#include <algorithm>
#include <vector>

#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include "gtest/gtest.h"

namespace uavrecon::dense::internal {
namespace {

using open3d::pipelines::integration::ScalableTSDFVolume;
using open3d::pipelines::integration::TSDFVolumeColorType;

// Block indices in a scattered order, some repeated.
std::vector<Eigen::Vector3i> Openings() {
  std::vector<Eigen::Vector3i> indices;
  for (int i = 0; i < 60; ++i) indices.emplace_back((i * 7) % 11 - 5, (i * 5) % 13 - 6, i % 4);
  for (int i = 0; i < 10; ++i) indices.push_back(indices[3 * i]);  // opened again
  return indices;
}

std::vector<Eigen::Vector3i> Order(const TsdfBlocks& blocks) {
  std::vector<Eigen::Vector3i> order;
  for (const auto& [index, block] : blocks.blocks()) order.push_back(index);
  return order;
}

std::vector<Eigen::Vector3i> Order(const ScalableTSDFVolume& volume) {
  std::vector<Eigen::Vector3i> order;
  for (const auto& [index, unit] : volume.volume_units_) order.push_back(index);
  return order;
}

TEST(TsdfBlocksTest, BlocksAreMadeZeroedOnceAndIterateInOpenThreeDsOrder) {
  TsdfBlocks blocks(0.02, 0.08);
  ScalableTSDFVolume open3d(0.02, 0.08, TSDFVolumeColorType::NoColor);
  EXPECT_DOUBLE_EQ(blocks.block_length_m(), open3d.volume_unit_length_);
  EXPECT_EQ(blocks.resolution(), open3d.volume_unit_resolution_);
  EXPECT_EQ(blocks.depth_sampling_stride(), open3d.depth_sampling_stride_);
  // A block's voxel length and corner are what Open3D's unit for it holds, bit for bit.
  const Eigen::Vector3i index(-3, 7, 2);
  const open3d::pipelines::integration::UniformTSDFVolume unit(
      open3d.volume_unit_length_, open3d.volume_unit_resolution_, open3d.sdf_trunc_, TSDFVolumeColorType::NoColor,
      index.cast<double>() * open3d.volume_unit_length_);
  EXPECT_EQ(blocks.block_voxel_length_m(), unit.voxel_length_);
  EXPECT_EQ(blocks.BlockOrigin(index), unit.origin_);
  EXPECT_EQ(blocks.sdf_trunc_m(), unit.sdf_trunc_);
  for (const Eigen::Vector3i& index : Openings()) {
    TsdfBlocks::Block& block = blocks.Open(index);
    ASSERT_EQ(block.index, index);
    ASSERT_EQ(block.voxels.size(), 2u * 16 * 16 * 16);
    block.voxels[0] += 1.0f;  // counts the openings of this block
    open3d.volume_units_[index];
  }
  EXPECT_EQ(Order(blocks), Order(open3d));
  EXPECT_EQ(blocks.blocks().size(), 60u);
  for (const auto& [index, block] : blocks.blocks()) {
    const std::vector<Eigen::Vector3i> openings = Openings();
    const auto times = std::count(openings.begin(), openings.end(), index);
    ASSERT_EQ(block.voxels[0], static_cast<float>(times));  // kept between openings
    for (size_t i = 1; i < block.voxels.size(); ++i) ASSERT_EQ(block.voxels[i], 0.0f);
  }
}

TEST(TsdfBlocksTest, CopiesIntoOpenThreeDKeepEveryVoxelAndTheOrder) {
  TsdfBlocks blocks(0.02, 0.08);
  for (const Eigen::Vector3i& index : Openings()) {
    TsdfBlocks::Block& block = blocks.Open(index);
    for (size_t i = 0; i < block.voxels.size(); ++i) block.voxels[i] = static_cast<float>(i % 97) * 0.01f + index(0);
  }
  const std::vector<Eigen::Vector3i> order = Order(blocks);
  const TsdfBlocks::BlockMap before = blocks.blocks();
  for (const bool move : {false, true}) {
    const auto volume = move ? blocks.MoveToOpen3d() : blocks.ToOpen3d();
    ASSERT_EQ(Order(*volume), order) << "move " << move;
    for (const auto& [index, unit] : volume->volume_units_) {
      ASSERT_EQ(unit.index_, index);
      EXPECT_EQ(unit.volume_->origin_, index.cast<double>() * volume->volume_unit_length_);
      const std::vector<float>& voxels = before.at(index).voxels;
      for (size_t i = 0; i < unit.volume_->voxels_.size(); ++i) {
        ASSERT_EQ(unit.volume_->voxels_[i].tsdf_, voxels[2 * i]) << "move " << move;
        ASSERT_EQ(unit.volume_->voxels_[i].weight_, voxels[2 * i + 1]) << "move " << move;
      }
    }
  }
  // Moved out: no blocks, and new ones are ordered as in a new map.
  EXPECT_TRUE(blocks.blocks().empty());
  TsdfBlocks fresh(0.02, 0.08);
  for (int i = 0; i < 20; ++i) {
    blocks.Open(Openings()[i]);
    fresh.Open(Openings()[i]);
  }
  EXPECT_EQ(Order(blocks), Order(fresh));
  EXPECT_EQ(Order(*blocks.ToOpen3d()), Order(fresh));
}

}  // namespace
}  // namespace uavrecon::dense::internal
