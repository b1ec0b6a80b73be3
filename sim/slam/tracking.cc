#include "sim/slam/tracking.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "sim/slam/pose_optimizer.h"
#include "sim/slam/projection_matcher.h"
#include "sim/slam/relocalizer.h"
#include "sim/slam/stereo_matcher.h"

namespace uavrecon::slam {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

OrbExtractorOptions ExtractorOptions(const uavrecon::v1::SlamSpec& spec) {
  OrbExtractorOptions o;
  o.num_features = spec.num_features();
  o.pyramid_levels = spec.pyramid_levels();
  o.scale_factor = spec.pyramid_scale_factor();
  o.fast_threshold_initial = spec.fast_threshold_initial();
  o.fast_threshold_min = spec.fast_threshold_min();
  return o;
}

constexpr int kLocalKeyFramesMax = 80;  // ORB-SLAM V-D
constexpr int kMinInliersAfterRelocalization = 50;
constexpr double kNearbyKeyFrameDistance_m = 1.0;
constexpr double kNearbyKeyFrameAxisCos = 0.866;  // 30 degrees
constexpr size_t kNearbyKeyFramesMax = 10;
constexpr double kMaxFrameIntervalRatio = 2.5;
constexpr int64_t kRevisitedKeyFrameAge = 30;
constexpr int kMaxExtrapolatedSteps = 50;
constexpr double kPriorBase_m = 1.0;
constexpr double kMaxSpeed_m_s = 2.0;

}  // namespace

Frame BuildStereoFrame(const OrbExtractor& extractor, const StereoCameraModel& camera,
                       const cv::Mat& left, const cv::Mat& right, double timestamp_s,
                       int64_t frame_id, StageTimings* timings) {
  const auto start = Clock::now();
  OrbFeatures fl = extractor.Extract(left);
  OrbFeatures fr = extractor.Extract(right);
  timings->orb_ms = MsSince(start);
  return BuildStereoFrame(extractor, camera, std::move(fl), std::move(fr), timestamp_s, frame_id,
                          timings);
}

Frame BuildStereoFrame(const OrbExtractor& extractor, const StereoCameraModel& camera,
                       OrbFeatures fl, OrbFeatures fr, double timestamp_s, int64_t frame_id,
                       StageTimings* timings) {
  const auto start = Clock::now();
  StereoMatches stereo = MatchStereo(fl, fr, extractor.scales(), camera);
  timings->stereo_ms = MsSince(start);
  Frame f;
  f.id = frame_id;
  f.timestamp_s = timestamp_s;
  f.keypoints = std::move(fl.keypoints);
  f.descriptors = std::move(fl.descriptors);
  f.u_right = std::move(stereo.u_right);
  f.depth_m = std::move(stereo.depth_m);
  f.map_point_ids.assign(f.keypoints.size(), -1);
  f.outlier.assign(f.keypoints.size(), 0);
  f.grid = KeypointGrid(f.keypoints, camera.width_px, camera.height_px);
  return f;
}

namespace {

TriangulationOptions MapperTriangulation(const uavrecon::v1::SlamSpec& spec,
                                         const StereoCameraModel& camera,
                                         const StereoSlamOptions& options) {
  TriangulationOptions t;
  if (!options.triangulate_with_keyframes) t.neighbours = 0;
  t.close_depth_m = spec.max_depth_baselines() * camera.baseline_m;
  return t;
}

}  // namespace

Tracker::Tracker(const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
                 const Eigen::Isometry3d& T_world_camera_first, const StereoSlamOptions& options)
    : camera_(camera),
      extractor_(ExtractorOptions(spec)),
      T_camera_world_first_(T_world_camera_first.inverse()),
      mapper_(&map_, camera, extractor_.scales(), MapperTriangulation(spec, camera, options)) {
  options_.close_depth_m = spec.max_depth_baselines() * camera.baseline_m;
  // The bound is for the default camera; a pixel of another focal length is another angle.
  options_.max_translation_std_m = MaxTranslationStdWithFewCloseInliers_m(camera);
}

FrameResult Tracker::Track(const cv::Mat& left, const cv::Mat& right, double timestamp_s) {
  const auto start = Clock::now();
  OrbFeatures fl = extractor_.Extract(left);
  OrbFeatures fr = extractor_.Extract(right);
  const double orb_ms = MsSince(start);
  FrameResult result = TrackFeatures(std::move(fl), std::move(fr), timestamp_s);
  result.timings.orb_ms = orb_ms;
  return result;
}

FrameResult Tracker::TrackFeatures(OrbFeatures left, OrbFeatures right, double timestamp_s) {
  FrameResult result;
  result.frame_index = frame_count_;
  result.timestamp_s = timestamp_s;
  Frame frame = BuildStereoFrame(extractor_, camera_, std::move(left), std::move(right),
                                 timestamp_s, frame_count_, &result.timings);
  ++frame_count_;
  result.keypoints = frame.size();
  for (double d : frame.depth_m) result.stereo_keypoints += d > 0 ? 1 : 0;
  DescribeView(frame, &result);

  const auto start = Clock::now();
  if (state_ == uavrecon::v1::NOT_INITIALIZED) {
    if (Initialize(&frame)) {
      state_ = uavrecon::v1::OK;
      last_good_centre_ = frame.CameraCentre_world();
      last_good_time_s_ = timestamp_s;
      result.keyframe_inserted = true;
      result.tracked_inliers = result.stereo_keypoints;
    }
    result.timings.tracking_ms = MsSince(start);
  } else {
    bool ok = false, relocalized = false;
    const bool last_frame_tracked =
        state_ == uavrecon::v1::OK || state_ == uavrecon::v1::RELOCALIZED;
    // Ours: the timestamps tell when frames were dropped; the constant-velocity guess is then
    // meaningless (and can lock onto repeated texture), so relocalise instead.
    const double dt_s = timestamp_s - last_frame_.timestamp_s;
    int steps = 1;
    if (last_dt_s_ > 0 && dt_s > kMaxFrameIntervalRatio * last_dt_s_) {
      steps = std::min(kMaxExtrapolatedSteps, static_cast<int>(std::lround(dt_s / last_dt_s_)));
    } else if (dt_s > 0) {
      last_dt_s_ = dt_s;
    }
    if (steps > kMaxExtrapolatedSteps - 1) velocity_.reset();
    if (state_ == uavrecon::v1::OK || state_ == uavrecon::v1::RELOCALIZED) {
      if (velocity_) ok = TrackWithMotionModel(&frame, steps);
      // ORB-SLAM V-B: without a velocity (or when the motion model fails) track against the
      // reference keyframe by descriptor matching; we use PnP RANSAC on those matches.
      if (!ok && map_.keyframes().count(reference_keyframe_id_)) {
        frame.map_point_ids.assign(frame.size(), -1);
        ok = Relocalize(camera_, extractor_.scales(), &map_, &frame, {reference_keyframe_id_},
                        PriorFor(timestamp_s));
      }
    }
    if (!ok) {
      frame.map_point_ids.assign(frame.size(), -1);
      ok = Relocalize(camera_, extractor_.scales(), &map_, &frame, {}, PriorFor(timestamp_s));
      relocalized = ok;
      if (ok) last_relocalization_frame_id_ = frame.id;
    }
    int inliers = 0;
    if (ok) {
      inliers = TrackLocalMap(&frame, relocalized ? 5.0 : 1.0);
      const bool recent = frame.id - last_relocalization_frame_id_ < 10;
      // ORB-SLAM V-D: lost below a minimum of inliers (more right after relocalisation).
      // Ours (ORB-SLAM2 III-A's close/far split): and below a minimum of close stereo
      // inliers, which are what fixes the translation; without them the pose drifts while
      // the inlier count still looks healthy (measured on glass, docs/slam.md).
      // Issue 18: a pose the far points and fewer close ones still fix well is kept (a view
      // past an object's narrow top); glass, whose pose bends while the close inliers fall,
      // is not (TrackingOptions::max_translation_std_m).
      // The std is only needed (and only computed) below the close-inlier minimum: it costs
      // a pass over the inliers, and most frames have hundreds of close ones.
      result.close_inliers = CloseInliers(frame);
      if (result.close_inliers < kMinTrackedCloseInliers) {
        result.translation_std_m = PoseTranslationStd_m(map_, camera_, extractor_.scales(), frame);
      }
      ok = inliers >= (recent ? kMinInliersAfterRelocalization : kMinTrackedInliers) &&
           (result.close_inliers >= kMinTrackedCloseInliers ||
            result.translation_std_m <= options_.max_translation_std_m);
    }
    result.tracked_inliers = inliers;
    result.timings.tracking_ms = MsSince(start);
    if (ok) {
      state_ = relocalized ? uavrecon::v1::RELOCALIZED : uavrecon::v1::OK;
      last_good_centre_ = frame.CameraCentre_world();
      last_good_time_s_ = timestamp_s;
      // The velocity is only known across one regular frame interval between two tracked
      // frames (not across dropped frames or from a relocalised pose).
      if (last_frame_.size() > 0 && !relocalized && steps == 1 && last_frame_tracked) {
        velocity_ = frame.T_camera_world * last_frame_.T_camera_world.inverse();
      } else {
        velocity_.reset();
      }
      if (NeedNewKeyFrame(frame, inliers)) {
        const auto mapping_start = Clock::now();
        CreateKeyFrame(&frame, &result);
        result.timings.local_mapping_ms = MsSince(mapping_start);
      }
    } else {
      state_ = uavrecon::v1::LOST;
      velocity_.reset();
      frame.map_point_ids.assign(frame.size(), -1);
    }
  }
  result.state = state_;
  if (result.pose_valid()) result.T_world_camera = frame.T_camera_world.inverse();
  result.num_map_points = static_cast<int>(map_.points().size());
  result.num_keyframes = static_cast<int>(map_.keyframes().size());
  last_frame_ = std::move(frame);
  return result;
}

std::optional<PositionPrior> Tracker::PriorFor(double timestamp_s) const {
  if (last_good_time_s_ < 0) return std::nullopt;
  return PositionPrior{last_good_centre_,
                       kPriorBase_m + kMaxSpeed_m_s * (timestamp_s - last_good_time_s_)};
}

// ORB-SLAM2 III-D: the first stereo frame becomes a keyframe with map points at every close
// stereo keypoint, posed at the given anchor.
bool Tracker::Initialize(Frame* frame) {
  int close = 0;
  for (double d : frame->depth_m) close += (d > 0 && d < options_.close_depth_m) ? 1 : 0;
  if (close < options_.min_initial_stereo_points) return false;
  frame->T_camera_world = T_camera_world_first_;
  KeyFrame& kf = map_.AddKeyFrame(*frame);
  std::set<int64_t> created;
  for (int i = 0; i < frame->size(); ++i) {
    const double d = frame->depth_m[i];
    if (d <= 0 || d >= options_.close_depth_m) continue;
    const MapPoint& p =
        map_.AddMapPoint(frame->UnprojectStereo(i, camera_), kf.id, i, extractor_.scales());
    created.insert(p.id);
  }
  frame->map_point_ids = kf.frame.map_point_ids;
  mapper_.ProcessKeyFrame(kf.id, created);
  reference_keyframe_id_ = kf.id;
  last_keyframe_frame_id_ = frame->id;
  return true;
}

void Tracker::DescribeView(const Frame& frame, FrameResult* result) const {
  constexpr int kCols = 8, kRows = 6;
  std::array<bool, kCols * kRows> has_close{};
  for (int i = 0; i < frame.size(); ++i) {
    const double d = frame.depth_m[i];
    if (d <= 0 || d >= options_.close_depth_m) continue;
    ++result->close_stereo_keypoints;
    const cv::Point2f& p = frame.keypoints[i].pt;
    const int col = std::clamp(static_cast<int>(p.x * kCols / camera_.width_px), 0, kCols - 1);
    const int row = std::clamp(static_cast<int>(p.y * kRows / camera_.height_px), 0, kRows - 1);
    has_close[row * kCols + col] = true;
  }
  const int empty = static_cast<int>(std::count(has_close.begin(), has_close.end(), false));
  result->view_without_close_depth = static_cast<double>(empty) / (kCols * kRows);
}

int Tracker::CloseInliers(const Frame& frame) const {
  int close = 0;
  for (int i = 0; i < frame.size(); ++i) {
    const double d = frame.depth_m[i];
    close += frame.map_point_ids[i] >= 0 && d > 0 && d < options_.close_depth_m ? 1 : 0;
  }
  return close;
}

void Tracker::DropOutliers(Frame* frame) const {
  for (int i = 0; i < frame->size(); ++i) {
    if (frame->map_point_ids[i] >= 0 && frame->outlier[i]) frame->map_point_ids[i] = -1;
  }
}

// ORB-SLAM V-B with the ORB-SLAM2 stereo search window.
// Ours: after `steps` frame intervals without frames (dropped frames, seen in the
// timestamps) the constant velocity is applied `steps` times: constant velocity in time.
bool Tracker::TrackWithMotionModel(Frame* frame, int steps) {
  Eigen::Isometry3d predicted = last_frame_.T_camera_world;
  for (int k = 0; k < steps && velocity_; ++k) predicted = *velocity_ * predicted;
  frame->T_camera_world = predicted;
  frame->map_point_ids.assign(frame->size(), -1);
  int matches = SearchFromLastFrame(last_frame_, map_, camera_, extractor_.scales(), 7.0, frame);
  if (matches < 20) {
    frame->map_point_ids.assign(frame->size(), -1);
    matches = SearchFromLastFrame(last_frame_, map_, camera_, extractor_.scales(), 14.0, frame);
  }
  if (matches < 20) return false;
  const int inliers = OptimizePose(map_, camera_, extractor_.scales(), frame);
  DropOutliers(frame);
  return inliers >= 10;
}

// ORB-SLAM V-D: local keyframes are those sharing points with the frame plus their best
// covisible neighbours; their points are searched by projection and the pose re-optimised.
void Tracker::UpdateLocalMap(const Frame& frame) {
  // Hash containers for the per-frame bookkeeping (issue 20: std::set and std::map inserts
  // were 8% of a mission); every loop below still runs in keyframe-id or first-seen order.
  absl::flat_hash_map<int64_t, int> count_of;
  for (int i = 0; i < frame.size(); ++i) {
    const int64_t pid = frame.map_point_ids[i];
    if (pid < 0) continue;
    const MapPoint* point = map_.FindPoint(pid);
    if (point == nullptr) continue;
    for (const auto& [kf_id, index] : point->observations) ++count_of[kf_id];
  }
  std::vector<std::pair<int64_t, int>> counts(count_of.begin(), count_of.end());
  std::sort(counts.begin(), counts.end());  // by keyframe id
  local_keyframes_.clear();
  absl::flat_hash_set<int64_t> in_local;
  int best = 0;
  for (const auto& [kf_id, count] : counts) {
    if (count > best) {
      best = count;
      reference_keyframe_id_ = kf_id;
    }
  }
  std::vector<std::pair<int, int64_t>> ranked;
  for (const auto& [kf_id, count] : counts) ranked.push_back({-count, kf_id});
  std::sort(ranked.begin(), ranked.end());
  for (const auto& [negative, kf_id] : ranked) {
    if (static_cast<int>(local_keyframes_.size()) >= kLocalKeyFramesMax) break;
    local_keyframes_.push_back(kf_id);
    in_local.insert(kf_id);
  }
  const size_t direct = local_keyframes_.size();
  for (size_t k = 0; k < direct; ++k) {
    if (static_cast<int>(local_keyframes_.size()) >= kLocalKeyFramesMax) break;
    for (int64_t n : map_.BestCovisible(local_keyframes_[k], 10)) {
      if (in_local.insert(n).second) {
        local_keyframes_.push_back(n);
        break;
      }
    }
  }
  // Ours (no loop closing): keyframes near the frame's pose guess join the local map too, so
  // a revisited place is tracked against its old points instead of mapped twice.
  const Eigen::Vector3d centre = frame.CameraCentre_world();
  const Eigen::Vector3d axis = frame.T_camera_world.inverse().linear().col(2);
  std::vector<std::pair<double, int64_t>> nearby;
  for (const auto& [kf_id, kf] : map_.keyframes()) {
    if (in_local.count(kf_id)) continue;
    const Eigen::Isometry3d T_world_kf = kf.frame.T_camera_world.inverse();
    const double distance = (T_world_kf.translation() - centre).norm();
    if (distance > kNearbyKeyFrameDistance_m) continue;
    if (T_world_kf.linear().col(2).dot(axis) < kNearbyKeyFrameAxisCos) continue;
    nearby.push_back({distance, kf_id});
  }
  std::sort(nearby.begin(), nearby.end());
  nearby_keyframes_.clear();
  for (size_t k = 0; k < nearby.size() && k < kNearbyKeyFramesMax; ++k) {
    nearby_keyframes_.push_back(nearby[k].second);
    local_keyframes_.push_back(nearby[k].second);
    in_local.insert(nearby[k].second);
  }
  local_points_.clear();
  const int64_t update = ++local_map_updates_;
  listed_in_update_.resize(static_cast<size_t>(map_.next_point_id()), 0);
  for (int64_t kf_id : local_keyframes_) {
    for (int64_t pid : map_.keyframes().at(kf_id).frame.map_point_ids) {
      if (pid < 0 || listed_in_update_[pid] == update) continue;
      if (map_.FindPoint(pid) == nullptr) continue;
      listed_in_update_[pid] = update;
      local_points_.push_back(pid);
    }
  }
}

int Tracker::TrackLocalMap(Frame* frame, double radius_factor) {
  UpdateLocalMap(*frame);
  // Points already matched count as visible (ORB-SLAM V-D).
  for (int i = 0; i < frame->size(); ++i) {
    const int64_t pid = frame->map_point_ids[i];
    if (pid < 0) continue;
    if (MapPoint* point = map_.FindPoint(pid)) ++point->visible;
  }
  SearchLocalPoints(local_points_, camera_, extractor_.scales(), radius_factor, true, &map_, frame);
  const int inliers = OptimizePose(map_, camera_, extractor_.scales(), frame);
  DropOutliers(frame);
  for (int i = 0; i < frame->size(); ++i) {
    const int64_t pid = frame->map_point_ids[i];
    if (pid < 0) continue;
    if (MapPoint* point = map_.FindPoint(pid)) {
      ++point->found;
      point->last_seen_frame_id = frame->id;
    }
  }
  return inliers;
}

// ORB-SLAM2 III-D keyframe decision, with local mapping always idle (it runs inline).
bool Tracker::NeedNewKeyFrame(const Frame& frame, int inliers) const {
  if (frame.id - last_relocalization_frame_id_ < options_.max_frames_between_keyframes &&
      static_cast<int>(map_.keyframes().size()) > options_.max_frames_between_keyframes) {
    return false;
  }
  if (!map_.keyframes().count(reference_keyframe_id_)) return true;
  // ORB-SLAM2 counts the reference keyframe's points seen by >= 3 keyframes; as the issue
  // asks, we compare with all of the reference keyframe's points (ORB-SLAM's 90% rule), which
  // measured a smaller drift on our sequences (more keyframes, more bundle adjustment).
  const int min_observations = 1;
  const int reference_matches = map_.TrackedPoints(reference_keyframe_id_, min_observations);
  int tracked_close = 0, untracked_close = 0;
  for (int i = 0; i < frame.size(); ++i) {
    const double d = frame.depth_m[i];
    if (d <= 0 || d >= options_.close_depth_m) continue;
    if (frame.map_point_ids[i] >= 0) {
      ++tracked_close;
    } else {
      ++untracked_close;
    }
  }
  const bool need_close = tracked_close < 100 && untracked_close > 70;
  const double ratio = options_.keyframe_tracked_ratio;
  const bool c2 = (inliers < reference_matches * ratio || need_close) && inliers > 15;
  // Local mapping runs inline, so it is always idle; we model ORB-SLAM2's mapping thread as
  // busy for a few frames after each keyframe (its 174 ms per keyframe, Table IV) so the
  // keyframe rate matches the threaded system instead of inserting on every frame.
  const int64_t since = frame.id - last_keyframe_frame_id_;
  const int busy = options_.mapping_busy_frames;
  const bool c1 = since >= options_.max_frames_between_keyframes || since >= busy ||
                  inliers < 0.25 * reference_matches || need_close;
  return c1 && c2;
}

// ORB-SLAM2 III-D: the keyframe gets map points at its close untracked stereo keypoints.
void Tracker::CreateKeyFrame(Frame* frame, FrameResult* result) {
  KeyFrame& kf = map_.AddKeyFrame(*frame);
  const int64_t kf_id = kf.id;
  std::vector<std::pair<double, int>> by_depth;
  for (int i = 0; i < frame->size(); ++i) {
    const double d = frame->depth_m[i];
    if (d > 0 && d < options_.close_depth_m && frame->map_point_ids[i] < 0) {
      by_depth.push_back({d, i});
    }
  }
  std::sort(by_depth.begin(), by_depth.end());

  // Ours, in the spirit of ORB-SLAM's map point fusion (we have no loop closing): no new point
  // where a revisited point (first mapped more than kRevisitedKeyFrameAge keyframes ago)
  // projects within 2 px at a depth within 3%, unmatched; that place is mapped already, and a
  // second point there would only duplicate it.
  std::set<int64_t> matched(frame->map_point_ids.begin(), frame->map_point_ids.end());
  std::map<std::pair<int, int>, std::vector<Eigen::Vector3d>> projected;  // cell -> (u, v, z)
  constexpr double kCell_px = 4.0;
  // Revisited: points first mapped by keyframes far older than the current window.
  std::set<int64_t> revisited_points;
  for (int64_t pid : local_points_) {
    const MapPoint* point = map_.FindPoint(pid);
    if (point != nullptr && point->first_keyframe_id < kf_id - kRevisitedKeyFrameAge) {
      revisited_points.insert(pid);
    }
  }
  for (int64_t pid : revisited_points) {
    if (matched.count(pid)) continue;
    const MapPoint* point = map_.FindPoint(pid);
    if (point == nullptr) continue;
    const Eigen::Vector3d pc = frame->T_camera_world * point->position_world;
    double u, v;
    if (!ProjectToImage(pc, camera_, &u, &v)) continue;
    projected[{static_cast<int>(u / kCell_px), static_cast<int>(v / kCell_px)}].push_back(
        Eigen::Vector3d(u, v, pc.z()));
  }
  auto already_mapped = [&](int i) {
    const auto& k = frame->keypoints[i];
    const int cu = static_cast<int>(k.pt.x / kCell_px), cv = static_cast<int>(k.pt.y / kCell_px);
    for (int du = -1; du <= 1; ++du) {
      for (int dv = -1; dv <= 1; ++dv) {
        auto it = projected.find({cu + du, cv + dv});
        if (it == projected.end()) continue;
        for (const Eigen::Vector3d& p : it->second) {
          if (std::abs(p.x() - k.pt.x) <= 2.0 && std::abs(p.y() - k.pt.y) <= 2.0 &&
              std::abs(p.z() - frame->depth_m[i]) <= 0.03 * frame->depth_m[i]) {
            return true;
          }
        }
      }
    }
    return false;
  };
  std::set<int64_t> created;
  for (const auto& [d, i] : by_depth) {
    if (already_mapped(i)) continue;
    const MapPoint& p =
        map_.AddMapPoint(frame->UnprojectStereo(i, camera_), kf_id, i, extractor_.scales());
    created.insert(p.id);
  }
  const LocalMappingStats stats = mapper_.ProcessKeyFrame(kf_id, created);
  result->timings.bundle_adjustment_ms = stats.bundle_adjustment_ms;
  result->keyframe_inserted = true;
  // Local BA refined this keyframe: continue tracking from the refined pose and points.
  auto it = map_.keyframes().find(kf_id);
  if (it != map_.keyframes().end()) {
    frame->T_camera_world = it->second.frame.T_camera_world;
    frame->map_point_ids = it->second.frame.map_point_ids;
    reference_keyframe_id_ = kf_id;
  }
  frame->outlier.assign(frame->size(), 0);
  last_keyframe_frame_id_ = frame->id;
}

}  // namespace uavrecon::slam
