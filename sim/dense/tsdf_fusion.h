// Open3D 0.16's ScalableTSDFVolume::Integrate with the per-voxel loop our own and the voxels in
// our blocks (tsdf_blocks.h): the same voxels get the same values, bit for bit
// (tests/sim/dense/tsdf_fusion_test.cc compares every voxel of every block, and the blocks'
// order, with Open3D's own Integrate).
//
// Open3D's loop calls an out-of-line Image::PointerAt twice per voxel and divides one voxel
// at a time; ours projects eight voxels at a time with AVX2 (where the CPU has it; else the
// same loop in scalar form) and reads a depth-to-distance image made once per model instead
// of once per call. Open3D still makes the sampled point cloud, so the blocks are touched,
// made and fused in its order (which fixes the order of the block map, the cloud's order).
//
// Internal to sim/dense (TsdfModel); not thread-safe for one volume.
#ifndef UAVRECON_SIM_DENSE_TSDF_FUSION_H_
#define UAVRECON_SIM_DENSE_TSDF_FUSION_H_

#include <Eigen/Core>
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>

#include "sim/dense/tsdf_blocks.h"

namespace uavrecon::dense::internal {

enum class FusionKernel { kScalar, kAvx2 };

// ScalableTSDFVolume::Integrate(RGBDImage with `depth_m`, intrinsic, extrinsic) of a NoColor
// volume that holds `blocks`.
// `depth_m`: one float channel of the intrinsic's size; `distance_per_depth`:
// Image::CreateDepthToCameraDistanceMultiplierFloatImage(intrinsic). kAvx2 requires
// base::CpuHasAvx2().
void FuseDepth(const open3d::geometry::Image& depth_m, const open3d::camera::PinholeCameraIntrinsic& intrinsic,
               const Eigen::Matrix4d& extrinsic, const open3d::geometry::Image& distance_per_depth,
               FusionKernel kernel, TsdfBlocks* blocks);

}  // namespace uavrecon::dense::internal

#endif  // UAVRECON_SIM_DENSE_TSDF_FUSION_H_
