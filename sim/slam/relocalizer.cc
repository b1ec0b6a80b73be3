#include "sim/slam/relocalizer.h"

#include <algorithm>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim/slam/pose_optimizer.h"
#include "sim/slam/projection_matcher.h"

namespace uavrecon::slam {
namespace {

constexpr int kMinCandidateMatches = 15;
// Looser than ORB-SLAM's 0.75: our procedural textures repeat, so the second-best candidate
// is often the same corner one texture tile away; RANSAC removes the wrong ones.
constexpr double kRatio = 0.9;
constexpr int kMaxCandidates = 5;
constexpr int kMinGoodAfterRefinement = 50;
constexpr double kCandidateMargin_m = 5.0;

// Matches keyframe map points to frame keypoints: best frame keypoint per point, ratio 0.75,
// distance <= the low threshold, one point per keypoint. Returns (keypoint, point id) pairs.
std::vector<std::pair<int, int64_t>> MatchKeyFrame(const KeyFrame& kf, const Map& map,
                                                   const Frame& frame) {
  std::vector<int> best_for_keypoint(frame.size(), 256);
  std::vector<int64_t> point_for_keypoint(frame.size(), -1);
  for (int64_t pid : kf.frame.map_point_ids) {
    if (pid < 0) continue;
    auto it = map.points().find(pid);
    if (it == map.points().end()) continue;
    int best = 256, second = 256, best_j = -1;
    for (int j = 0; j < frame.size(); ++j) {
      const int d = HammingDistance(it->second.descriptor, frame.descriptors[j]);
      if (d < best) {
        second = best;
        best = d;
        best_j = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_j < 0 || best > kDescriptorDistanceLow || best > kRatio * second) continue;
    if (best < best_for_keypoint[best_j]) {
      best_for_keypoint[best_j] = best;
      point_for_keypoint[best_j] = pid;
    }
  }
  std::vector<std::pair<int, int64_t>> out;
  for (int j = 0; j < frame.size(); ++j) {
    if (point_for_keypoint[j] >= 0) out.push_back({j, point_for_keypoint[j]});
  }
  return out;
}

}  // namespace

bool Relocalize(const StereoCameraModel& camera, const PyramidScales& scales, Map* map,
                Frame* frame, const std::vector<int64_t>& candidates,
                const std::optional<PositionPrior>& prior) {
  auto plausible = [&](const Eigen::Vector3d& centre, double margin_m) {
    return !prior || (centre - prior->centre_world).norm() <= prior->radius_m + margin_m;
  };
  std::vector<std::pair<int, int64_t>> ranked;  // (-matches, keyframe id)
  std::map<int64_t, std::vector<std::pair<int, int64_t>>> matches_of;
  for (const auto& [kf_id, kf] : map->keyframes()) {
    if (!candidates.empty() &&
        std::find(candidates.begin(), candidates.end(), kf_id) == candidates.end()) {
      continue;
    }
    // A keyframe can only help if its points may be in view: within the prior's reach plus
    // a generous viewing distance.
    if (!plausible(kf.frame.CameraCentre_world(), kCandidateMargin_m)) continue;
    auto matches = MatchKeyFrame(kf, *map, *frame);
    if (static_cast<int>(matches.size()) < kMinCandidateMatches) continue;
    ranked.push_back({-static_cast<int>(matches.size()), kf_id});
    matches_of[kf_id] = std::move(matches);
  }
  std::sort(ranked.begin(), ranked.end());
  if (ranked.size() > kMaxCandidates) ranked.resize(kMaxCandidates);

  const cv::Matx33d K(camera.fx_px, 0, camera.cx_px, 0, camera.fy_px, camera.cy_px, 0, 0, 1);
  for (const auto& [negative_count, kf_id] : ranked) {
    const auto& matches = matches_of.at(kf_id);
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const auto& [j, pid] : matches) {
      const Eigen::Vector3d& p = map->points().at(pid).position_world;
      object.emplace_back(p.x(), p.y(), p.z());
      image.emplace_back(frame->keypoints[j].pt.x, frame->keypoints[j].pt.y);
    }
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    const bool solved = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 300,
                                           2.5f, 0.99, inliers, cv::SOLVEPNP_EPNP);
    if (!solved || inliers.size() < 10) continue;
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
      T.translation()[r] = tvec.at<double>(r);
    }
    frame->T_camera_world = T;
    frame->map_point_ids.assign(frame->size(), -1);
    for (int k : inliers) frame->map_point_ids[matches[k].first] = matches[k].second;
    int good = OptimizePose(*map, camera, scales, frame);
    if (good < 10) continue;
    for (int i = 0; i < frame->size(); ++i) {
      if (frame->outlier[i]) frame->map_point_ids[i] = -1;
    }
    if (good < kMinGoodAfterRefinement) {
      // More matches from the candidate's neighbourhood by projection (ORB-SLAM V-C).
      std::vector<int64_t> local;
      std::vector<int64_t> kfs = map->BestCovisible(kf_id, 10);
      kfs.insert(kfs.begin(), kf_id);
      for (int64_t id : kfs) {
        for (int64_t pid : map->keyframes().at(id).frame.map_point_ids) {
          if (pid >= 0) local.push_back(pid);
        }
      }
      std::sort(local.begin(), local.end());
      local.erase(std::unique(local.begin(), local.end()), local.end());
      SearchLocalPoints(local, camera, scales, 3.0, false, map, frame);
      good = OptimizePose(*map, camera, scales, frame);
      for (int i = 0; i < frame->size(); ++i) {
        if (frame->outlier[i]) frame->map_point_ids[i] = -1;
      }
    }
    if (good >= kMinGoodAfterRefinement && plausible(frame->CameraCentre_world(), 0.0)) return true;
  }
  frame->map_point_ids.assign(frame->size(), -1);
  frame->outlier.assign(frame->size(), 0);
  return false;
}

}  // namespace uavrecon::slam
