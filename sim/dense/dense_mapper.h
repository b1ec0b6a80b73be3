// A mission's dense model (issue 17, docs/dense.md): the stereo depth of every SLAM keyframe,
// fused with SLAM's estimate of the keyframe's pose as it is made. With the spec's
// refuse_at_end the depth maps are also kept (in millimetres, 0.6 MB per 640x480 keyframe)
// so that the model can be fused again from the final poses once local BA has moved them;
// off by default, because on the reference mission it changed nothing measurable
// (docs/dense.md) and costs the memory and a second fusion.
//
// Knows nothing of the world or ground truth: it sees images, timestamps and SLAM's poses.
// Not thread-safe: one caller at a time. Deterministic: the model depends only on the calls
// and their order.
#ifndef UAVRECON_SIM_DENSE_DENSE_MAPPER_H_
#define UAVRECON_SIM_DENSE_DENSE_MAPPER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/dense/fusion_region.h"
#include "sim/dense/stereo_depth.h"
#include "sim/dense/tsdf_model.h"
#include "sim/geometry/stereo_camera_model.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::dense {

// The library's options from a spec's dense section (validated by the spec's rules).
StereoDepthOptions StereoDepthOptionsFromSpec(const uavrecon::v1::DenseSpec& spec);
TsdfOptions TsdfOptionsFromSpec(const uavrecon::v1::DenseSpec& spec);

class DenseMapper {
 public:
  // INVALID_ARGUMENT when the section is off or breaks the spec's rules
  // (spec::ValidateDenseSpec, the sentence FindSpecProblems gives), or the camera cannot work.
  static absl::StatusOr<std::unique_ptr<DenseMapper>> Create(const uavrecon::v1::DenseSpec& spec,
                                                             const geometry::StereoCameraModel& camera,
                                                             const FusionRegion& region = FusionRegion{});

  // The depth of keyframe `timestamp_s`'s rectified pair, fused at `T_world_camera` (SLAM's
  // estimate) and kept. INVALID_ARGUMENT for images that are not the camera's CV_8UC1 pair.
  // A pair with no depth inside the region (sky, far ground) is skipped: OK, nothing fused or
  // kept, keyframes() unchanged. With `stereo_depth_m` the pair's whole depth map (CV_32FC1,
  // metres, 0 where none; before the region cut, so the ground's rays too) is also returned,
  // for the coverage planner's occupancy map; it is left empty when the images are refused.
  absl::Status AddKeyFrame(double timestamp_s, const cv::Mat& left, const cv::Mat& right,
                           const Eigen::Isometry3d& T_world_camera, cv::Mat* stereo_depth_m = nullptr);

  // The pair's depth as AddKeyFrame makes it (DepthFromStereo with the spec's options, CV_32FC1
  // metres, 0 where none), from the pair alone: const and safe beside AddKeyFrame and
  // AddKeyFrameDepth on another thread, so that it can be made ahead of SLAM's pose (the
  // mission makes it while a keyframe is mapped). The errors of AddKeyFrame's images.
  absl::StatusOr<cv::Mat> StereoDepth(const cv::Mat& left, const cv::Mat& right) const;

  // AddKeyFrame with the pair's StereoDepth already made (`depth_m`, which it consumes): the
  // same model, bit for bit. INVALID_ARGUMENT for a depth map that is not CV_32FC1 of the
  // camera's size.
  absl::Status AddKeyFrameDepth(double timestamp_s, cv::Mat depth_m, const Eigen::Isometry3d& T_world_camera,
                                cv::Mat* stereo_depth_m = nullptr);

  // With refuse_at_end (else a no-op): fuses every kept depth map again, in the order they
  // came, into a new volume: at
  // `final_pose(timestamp_s)` where it has one (the keyframe's final estimate), else at the
  // pose it was first fused at (a keyframe SLAM has culled since).
  using FinalPose = std::function<std::optional<Eigen::Isometry3d>(double timestamp_s)>;
  void Refuse(const FinalPose& final_pose);

  DenseCloud ExtractCloud() const { return model_->ExtractCloud(); }
  std::vector<Eigen::Vector3f> ExtractPoints() const { return model_->ExtractPoints(); }  // no normals
  DenseMesh ExtractMesh() const { return model_->ExtractMesh(); }
  // The cloud and the mesh, leaving the model empty (TsdfModel::TakeSurface); keyframes()
  // unchanged.
  DenseSurface TakeSurface() { return model_->TakeSurface(); }
  int keyframes() const { return static_cast<int>(kept_.size()); }

 private:
  struct KeptDepth {
    double timestamp_s;
    Eigen::Isometry3d T_world_camera;
    cv::Mat depth_mm;  // CV_16UC1, 0 where there is none; empty unless keep_depth_
  };
  DenseMapper(const uavrecon::v1::DenseSpec& spec, const geometry::StereoCameraModel& camera,
              const FusionRegion& region, std::unique_ptr<TsdfModel> model);
  static cv::Mat Metres(const cv::Mat& depth_mm);

  StereoDepthOptions depth_options_;
  TsdfOptions tsdf_options_;
  geometry::StereoCameraModel camera_;
  FusionRegion region_;
  bool keep_depth_;  // spec.refuse_at_end
  std::unique_ptr<TsdfModel> model_;
  std::vector<KeptDepth> kept_;
};

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_DENSE_MAPPER_H_
