#include "sim/dense/tsdf_model.h"

#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <utility>

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>

#include "absl/strings/str_cat.h"
#include "base/cpu_features.h"
#include "sim/dense/tsdf_fusion.h"

namespace uavrecon::dense {

struct TsdfModel::Volume {
  Volume(const TsdfOptions& options, const geometry::StereoCameraModel& camera)
      : blocks(options.voxel_size_m, options.truncation_m),
        intrinsic(camera.width_px, camera.height_px, camera.fx_px, camera.fy_px, camera.cx_px,
                  camera.cy_px),
        distance_per_depth(open3d::geometry::Image::CreateDepthToCameraDistanceMultiplierFloatImage(intrinsic)) {}
  internal::TsdfBlocks blocks;  // Open3D's ScalableTSDFVolume's, 8 bytes a voxel (tsdf_blocks.h)
  open3d::camera::PinholeCameraIntrinsic intrinsic;
  // What Open3D's Integrate makes on every call (|ray| per unit depth of each pixel); made once.
  std::shared_ptr<open3d::geometry::Image> distance_per_depth;
};

namespace {

// Open3D's loops run on this thread alone. They ask utility::EstimateMaxThreads(), which
// follows OpenMP's per-thread setting only when OMP_NUM_THREADS (or OMP_DYNAMIC) is in the
// environment and otherwise takes every physical core: so the variable is set once (never
// overriding a user's), and nthreads-var, which is per thread, is set to 1 on each call.
// Without this a one-thread mission used both cores for every fusion (measured: the dense
// stage read 20-36% of a frame with two missions on two cores, 6-12% with one per core).
void UseOneThread() {
  static std::once_flag once;
  std::call_once(once, [] { setenv("OMP_NUM_THREADS", "1", /*overwrite=*/0); });
  omp_set_num_threads(1);
}

// OK when every depth is finite and >= 0 and at least one is > 0.
absl::Status CheckDepthValues(const cv::Mat& depth_m) {
  int64_t with_depth = 0;
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* row = depth_m.ptr<float>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      if (!std::isfinite(row[x]) || row[x] < 0) {
        return absl::InvalidArgumentError(absl::StrCat("dense model: corrupted depth map: pixel (", x, ", ", y,
                                                       ") has depth ", row[x], " m"));
      }
      with_depth += row[x] > 0 ? 1 : 0;
    }
  }
  if (with_depth == 0) return absl::InvalidArgumentError("dense model: empty depth map (no pixel has depth)");
  return absl::OkStatus();
}

// Open3D's points with normals (ExtractPointCloud) as a DenseCloud.
DenseCloud CloudOf(open3d::pipelines::integration::ScalableTSDFVolume& volume) {
  DenseCloud cloud;
  const std::shared_ptr<open3d::geometry::PointCloud> points = volume.ExtractPointCloud();
  cloud.points_m.reserve(points->points_.size());
  cloud.normals.reserve(points->points_.size());
  for (size_t i = 0; i < points->points_.size(); ++i) {
    cloud.points_m.push_back(points->points_[i].cast<float>());
    const Eigen::Vector3d n = i < points->normals_.size() ? points->normals_[i] : Eigen::Vector3d::UnitZ();
    cloud.normals.push_back(n.normalized().cast<float>());
  }
  return cloud;
}

// Open3D's marching cubes (ExtractTriangleMesh) with vertex normals as a DenseMesh.
DenseMesh MeshOf(open3d::pipelines::integration::ScalableTSDFVolume& volume) {
  DenseMesh mesh;
  std::shared_ptr<open3d::geometry::TriangleMesh> triangles = volume.ExtractTriangleMesh();
  triangles->ComputeVertexNormals();
  mesh.vertices_m.reserve(triangles->vertices_.size());
  for (const auto& v : triangles->vertices_) mesh.vertices_m.push_back(v.cast<float>());
  for (const auto& n : triangles->vertex_normals_) mesh.normals.push_back(n.cast<float>());
  mesh.triangles.assign(triangles->triangles_.begin(), triangles->triangles_.end());
  return mesh;
}

}  // namespace

absl::Status ValidateTsdfOptions(const TsdfOptions& o) {
  if (!(o.voxel_size_m >= 0.002 && o.voxel_size_m <= 0.5)) {
    return absl::InvalidArgumentError(
        absl::StrCat("dense model: voxel_size_m = ", o.voxel_size_m, " must be in [0.002, 0.5]"));
  }
  if (!(o.truncation_m >= 2 * o.voxel_size_m && o.truncation_m <= 2.0)) {
    return absl::InvalidArgumentError(absl::StrCat("dense model: truncation_m = ", o.truncation_m,
                                                   " must be in [2 x voxel_size_m, 2]"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<TsdfModel>> TsdfModel::Create(const TsdfOptions& options,
                                                             const geometry::StereoCameraModel& camera) {
  if (absl::Status s = ValidateTsdfOptions(options); !s.ok()) return s;
  if (camera.width_px <= 0 || camera.height_px <= 0 || !(camera.fx_px > 0) || !(camera.fy_px > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("dense model: camera ", camera.width_px, "x",
                                                   camera.height_px, " px with fx ", camera.fx_px,
                                                   ", fy ", camera.fy_px, " must be positive"));
  }
  return std::unique_ptr<TsdfModel>(new TsdfModel(options, camera));
}

TsdfModel::TsdfModel(const TsdfOptions& options, const geometry::StereoCameraModel& camera)
    : options_(options), camera_(camera), volume_(std::make_unique<Volume>(options, camera)) {}

TsdfModel::~TsdfModel() = default;

absl::Status TsdfModel::Integrate(const cv::Mat& depth_m, const Eigen::Isometry3d& T_world_camera) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera_.width_px || depth_m.rows != camera_.height_px) {
    return absl::InvalidArgumentError(absl::StrCat(
        "dense model: depth must be CV_32FC1 of the camera's ", camera_.width_px, "x",
        camera_.height_px, " px, got type ", depth_m.type(), " of ", depth_m.cols, "x", depth_m.rows));
  }
  if (!T_world_camera.matrix().allFinite()) {
    return absl::InvalidArgumentError("dense model: the camera pose is not finite");
  }
  if (absl::Status usable = CheckDepthValues(depth_m); !usable.ok()) return usable;
  open3d::geometry::Image depth;
  depth.Prepare(depth_m.cols, depth_m.rows, 1, 4);
  for (int y = 0; y < depth_m.rows; ++y) {
    std::memcpy(depth.PointerAt<float>(0, y), depth_m.ptr<float>(y), sizeof(float) * depth_m.cols);
  }
  // Open3D takes the extrinsic as world -> camera. Its Integrate, with our voxel loop
  // (tsdf_fusion.h): the same voxels, bit for bit.
  UseOneThread();
  internal::FuseDepth(depth, volume_->intrinsic, T_world_camera.inverse().matrix(), *volume_->distance_per_depth,
                      base::CpuHasAvx2() ? internal::FusionKernel::kAvx2 : internal::FusionKernel::kScalar,
                      &volume_->blocks);
  ++integrated_frames_;
  return absl::OkStatus();
}

DenseCloud TsdfModel::ExtractCloud() const {
  if (integrated_frames_ == 0) return DenseCloud{};
  UseOneThread();
  return CloudOf(*volume_->blocks.ToOpen3d());
}

// ScalableTSDFVolume::ExtractPointCloud's loop (Open3D 0.16) without GetNormalAt: for each
// voxel of each volume unit, in the map's order, a point on each of its +x, +y, +z edges
// where the TSDF changes sign between two observed voxels with |tsdf| < 0.98, interpolated
// linearly, in the same double arithmetic (so the same bits; tests/sim/dense/tsdf_model_test).
std::vector<Eigen::Vector3f> TsdfModel::ExtractPoints() const {
  std::vector<Eigen::Vector3f> points;
  if (integrated_frames_ == 0) return points;
  const internal::TsdfBlocks& blocks = volume_->blocks;
  const double voxel_m = blocks.voxel_length_m(), half_voxel_m = voxel_m * 0.5;
  const int resolution = blocks.resolution();
  // A voxel's tsdf and weight (UniformTSDFVolume::IndexOf's order, two floats each).
  auto voxel_at = [resolution](const internal::TsdfBlocks::Block& block, const Eigen::Vector3i& idx) {
    return &block.voxels[2 * ((static_cast<size_t>(idx(0)) * resolution + idx(1)) * resolution + idx(2))];
  };
  auto observed = [](const float* v) { return v[1] != 0.0f && v[0] < 0.98f && v[0] >= -0.98f; };
  for (const auto& [index, block] : blocks.blocks()) {
    const Eigen::Vector3d unit_origin_m = blocks.BlockOrigin(index);
    for (int x = 0; x < resolution; ++x) {
      for (int y = 0; y < resolution; ++y) {
        for (int z = 0; z < resolution; ++z) {
          const Eigen::Vector3i idx0(x, y, z);
          const float* v0 = voxel_at(block, idx0);
          if (!observed(v0)) continue;
          const Eigen::Vector3d p0 =
              Eigen::Vector3d(half_voxel_m + voxel_m * x, half_voxel_m + voxel_m * y, half_voxel_m + voxel_m * z) +
              unit_origin_m;
          for (int i = 0; i < 3; ++i) {
            Eigen::Vector3i idx1 = idx0;
            idx1(i) += 1;
            const float* v1 = nullptr;
            if (idx1(i) < resolution) {
              v1 = voxel_at(block, idx1);
            } else {
              idx1(i) -= resolution;
              Eigen::Vector3i index1 = index;
              index1(i) += 1;
              const auto neighbour = blocks.blocks().find(index1);
              if (neighbour != blocks.blocks().end()) v1 = voxel_at(neighbour->second, idx1);
            }
            if (v1 == nullptr || !observed(v1) || !(v0[0] * v1[0] < 0)) continue;
            const float r0 = std::fabs(v0[0]), r1 = std::fabs(v1[0]);
            Eigen::Vector3d p = p0;
            const double p1_i = p0(i) + voxel_m;
            p(i) = (p0(i) * r1 + p1_i * r0) / (r0 + r1);
            points.push_back(p.cast<float>());
          }
        }
      }
    }
  }
  return points;
}

DenseMesh TsdfModel::ExtractMesh() const {
  if (integrated_frames_ == 0) return DenseMesh{};
  UseOneThread();
  return MeshOf(*volume_->blocks.ToOpen3d());
}

DenseSurface TsdfModel::TakeSurface() {
  if (integrated_frames_ == 0) return DenseSurface{};
  UseOneThread();
  const std::unique_ptr<open3d::pipelines::integration::ScalableTSDFVolume> volume = volume_->blocks.MoveToOpen3d();
  integrated_frames_ = 0;
  return DenseSurface{CloudOf(*volume), MeshOf(*volume)};
}

}  // namespace uavrecon::dense
