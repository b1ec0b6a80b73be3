// The dense model's voxels (tsdf_model.h): the blocks of Open3D 0.16's ScalableTSDFVolume
// (16^3 voxels each, made where depth lands), found by the same hash map and made in the same
// order, so that the map's order (which is the extracted cloud's order) is Open3D's; but 8
// bytes a voxel (tsdf, weight) where Open3D's TSDFVoxel takes 48 (a grid index and a colour
// that a NoColor volume never reads). Each fusion streams through every voxel of the ~200
// blocks in view: with Open3D's voxels it was bound by memory (4.4 ms a keyframe for 8.5 M
// instructions; docs/mission.md, issue 20's thirteenth step), and the model took six times
// the memory.
//
// Open3D's own extraction (points with normals, marching cubes) runs on ToOpen3d's copy.
// Internal to sim/dense; not thread-safe.
#ifndef UAVRECON_SIM_DENSE_TSDF_BLOCKS_H_
#define UAVRECON_SIM_DENSE_TSDF_BLOCKS_H_

#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/utility/Helper.h>

namespace uavrecon::dense::internal {

class TsdfBlocks {
 public:
  // As ScalableTSDFVolume(voxel_length_m, sdf_trunc_m, NoColor) with its defaults: 16 voxels
  // per block edge, the depth sampled at every 4th pixel to find the blocks in reach.
  TsdfBlocks(double voxel_length_m, double sdf_trunc_m);

  struct Block {
    Eigen::Vector3i index;  // the block spans [index, index + 1) * block_length_m()
    // Two floats a voxel, its tsdf then its weight; voxel (x, y, z) at 2 (x r^2 + y r + z),
    // Open3D's UniformTSDFVolume::IndexOf. All 0 when made (Open3D's TSDFVoxel()).
    std::vector<float> voxels;
  };
  using BlockMap = std::unordered_map<Eigen::Vector3i, Block, open3d::utility::hash_eigen<Eigen::Vector3i>>;

  // The block at `index`, made if new (ScalableTSDFVolume::OpenVolumeUnit).
  Block& Open(const Eigen::Vector3i& index);
  const BlockMap& blocks() const { return blocks_; }

  // An Open3D volume with these blocks, made in the order they were made here (so its map
  // iterates in this map's order) and every voxel's tsdf and weight copied.
  std::unique_ptr<open3d::pipelines::integration::ScalableTSDFVolume> ToOpen3d() const;
  // The same volume, each block freed once copied, so that the two forms are not held whole
  // at once; leaves no blocks.
  std::unique_ptr<open3d::pipelines::integration::ScalableTSDFVolume> MoveToOpen3d();

  double voxel_length_m() const { return voxel_length_m_; }        // ScalableTSDFVolume::voxel_length_
  double sdf_trunc_m() const { return sdf_trunc_m_; }               // sdf_trunc_
  int resolution() const { return kResolution; }                    // volume_unit_resolution_
  double block_length_m() const { return block_length_m_; }         // volume_unit_length_
  int depth_sampling_stride() const { return kDepthSamplingStride; }  // depth_sampling_stride_
  // What a block's UniformTSDFVolume holds as voxel_length_ and origin_.
  double block_voxel_length_m() const { return block_length_m_ / static_cast<double>(kResolution); }
  Eigen::Vector3d BlockOrigin(const Eigen::Vector3i& index) const { return index.cast<double>() * block_length_m_; }

 private:
  static constexpr int kResolution = 16;

  static constexpr int kDepthSamplingStride = 4;

  double voxel_length_m_, sdf_trunc_m_, block_length_m_;
  BlockMap blocks_;
  std::vector<Eigen::Vector3i> made_order_;
};

}  // namespace uavrecon::dense::internal

#endif  // UAVRECON_SIM_DENSE_TSDF_BLOCKS_H_
