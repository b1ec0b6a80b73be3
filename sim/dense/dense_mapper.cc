#include "sim/dense/dense_mapper.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "sim/spec/validate.h"

namespace uavrecon::dense {

StereoDepthOptions StereoDepthOptionsFromSpec(const uavrecon::v1::DenseSpec& spec) {
  StereoDepthOptions o;
  o.num_disparities = spec.num_disparities();
  o.block_size_px = spec.block_size_px();
  o.max_left_right_difference_px = spec.left_right_check() ? 1.0 : -1.0;
  o.edge_margin_px = spec.edge_margin_px();
  o.min_depth_m = spec.min_depth_m();
  o.max_depth_m = spec.max_depth_m();
  return o;
}

TsdfOptions TsdfOptionsFromSpec(const uavrecon::v1::DenseSpec& spec) {
  TsdfOptions o;
  o.voxel_size_m = spec.voxel_size_m();
  o.truncation_m = spec.truncation_m();
  return o;
}

absl::StatusOr<std::unique_ptr<DenseMapper>> DenseMapper::Create(const uavrecon::v1::DenseSpec& spec,
                                                                 const geometry::StereoCameraModel& camera,
                                                                 const FusionRegion& region) {
  // The spec's own rules first (one source of rules: the same sentence as FindSpecProblems).
  if (absl::Status s = spec::ValidateDenseSpec(spec); !s.ok()) return s;
  if (!spec.enabled()) return absl::InvalidArgumentError("dense model: dense.enabled is false");
  if (absl::Status s = ValidateStereoDepthOptions(StereoDepthOptionsFromSpec(spec)); !s.ok()) return s;
  absl::StatusOr<std::unique_ptr<TsdfModel>> model = TsdfModel::Create(TsdfOptionsFromSpec(spec), camera);
  if (!model.ok()) return model.status();
  return std::unique_ptr<DenseMapper>(new DenseMapper(spec, camera, region, *std::move(model)));
}

DenseMapper::DenseMapper(const uavrecon::v1::DenseSpec& spec, const geometry::StereoCameraModel& camera,
                         const FusionRegion& region, std::unique_ptr<TsdfModel> model)
    : depth_options_(StereoDepthOptionsFromSpec(spec)),
      tsdf_options_(TsdfOptionsFromSpec(spec)),
      camera_(camera),
      region_(region),
      keep_depth_(spec.refuse_at_end()),
      model_(std::move(model)) {}

cv::Mat DenseMapper::Metres(const cv::Mat& depth_mm) {
  cv::Mat depth_m;
  depth_mm.convertTo(depth_m, CV_32FC1, 1e-3);
  return depth_m;
}

absl::StatusOr<cv::Mat> DenseMapper::StereoDepth(const cv::Mat& left, const cv::Mat& right) const {
  return DepthFromStereo(left, right, camera_, depth_options_);
}

absl::Status DenseMapper::AddKeyFrame(double timestamp_s, const cv::Mat& left, const cv::Mat& right,
                                      const Eigen::Isometry3d& T_world_camera, cv::Mat* stereo_depth_m) {
  if (stereo_depth_m != nullptr) stereo_depth_m->release();
  absl::StatusOr<cv::Mat> depth_m = StereoDepth(left, right);
  if (!depth_m.ok()) return depth_m.status();
  return AddKeyFrameDepth(timestamp_s, *std::move(depth_m), T_world_camera, stereo_depth_m);
}

absl::Status DenseMapper::AddKeyFrameDepth(double timestamp_s, cv::Mat depth_m, const Eigen::Isometry3d& T_world_camera,
                                           cv::Mat* stereo_depth_m) {
  if (stereo_depth_m != nullptr) stereo_depth_m->release();
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera_.width_px || depth_m.rows != camera_.height_px) {
    return absl::InvalidArgumentError(absl::StrCat("dense keyframe: depth must be CV_32FC1 of the camera's ",
                                                   camera_.width_px, "x", camera_.height_px, " px, got type ",
                                                   depth_m.type(), " of ", depth_m.cols, "x", depth_m.rows));
  }
  if (stereo_depth_m != nullptr) *stereo_depth_m = depth_m.clone();
  // Kept in millimetres, and fused from the kept copy, so a re-fusion with the same poses
  // gives the same volume.
  KeepInsideRegion(region_, camera_, T_world_camera, &depth_m);
  if (cv::countNonZero(depth_m) == 0) return absl::OkStatus();  // nothing of the object in view
  KeptDepth kept{timestamp_s, T_world_camera, cv::Mat()};
  depth_m.convertTo(kept.depth_mm, CV_16UC1, 1e3);
  if (absl::Status s = model_->Integrate(Metres(kept.depth_mm), T_world_camera); !s.ok()) return s;
  if (!keep_depth_) kept.depth_mm.release();
  kept_.push_back(std::move(kept));
  return absl::OkStatus();
}

void DenseMapper::Refuse(const FinalPose& final_pose) {
  if (!keep_depth_) return;
  model_ = TsdfModel::Create(tsdf_options_, camera_).value();  // the options were valid at Create
  for (KeptDepth& kept : kept_) {
    if (const std::optional<Eigen::Isometry3d> pose = final_pose(kept.timestamp_s)) kept.T_world_camera = *pose;
    // Sizes and poses were accepted when the keyframe was added.
    (void)model_->Integrate(Metres(kept.depth_mm), kept.T_world_camera);
  }
}

}  // namespace uavrecon::dense
