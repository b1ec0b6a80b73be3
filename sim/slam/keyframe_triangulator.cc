#include "sim/slam/keyframe_triangulator.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "base/cpu_features.h"
#include "sim/slam/epipolar_kernels.h"
#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {
namespace {

constexpr double kChi2Epipolar = 3.84;  // 95%, 1 dof (distance to the epipolar line)

struct View {
  const KeyFrame* kf;
  Eigen::Matrix3d R;  // camera from world
  Eigen::Vector3d t;
  Eigen::Vector3d centre_world;
};

View MakeView(const KeyFrame& kf) {
  return {&kf, kf.frame.T_camera_world.linear(), kf.frame.T_camera_world.translation(),
          kf.frame.CameraCentre_world()};
}

Eigen::Vector3d Normalised(const StereoCameraModel& camera, const cv::KeyPoint& k) {
  return Eigen::Vector3d((k.pt.x - camera.cx_px) / camera.fx_px,
                         (k.pt.y - camera.cy_px) / camera.fy_px, 1.0);
}

// Cos of the angle the stereo pair subtends at a keypoint's depth; 2 (never wins) if mono.
double CosStereoParallax(const StereoCameraModel& camera, const Frame& f, int i) {
  if (f.depth_m[i] <= 0) return 2.0;
  return std::cos(2.0 * std::atan2(0.5 * camera.baseline_m, f.depth_m[i]));
}

bool PassesChi2(const StereoCameraModel& camera, const PyramidScales& scales, const View& view,
                int index, const Eigen::Vector3d& p_world) {
  const Frame& f = view.kf->frame;
  const Eigen::Vector3d pc = view.R * p_world + view.t;
  if (pc.z() <= 0) return false;
  const auto& k = f.keypoints[index];
  const bool stereo = f.u_right[index] >= 0;
  const double chi2 = ObservationChi2(camera, pc, k.pt.x, k.pt.y, f.u_right[index],
                                      scales.inv_sigma2[k.octave], stereo);
  return chi2 <= (stereo ? kChi2Stereo : kChi2Mono);
}

// Linear (DLT) triangulation on normalised image coordinates; false at infinity.
bool TriangulateDlt(const View& a, const Eigen::Vector3d& xa, const View& b,
                    const Eigen::Vector3d& xb, Eigen::Vector3d* p_world) {
  Eigen::Matrix<double, 3, 4> Pa, Pb;
  Pa << a.R, a.t;
  Pb << b.R, b.t;
  Eigen::Matrix4d A;
  A.row(0) = xa.x() * Pa.row(2) - Pa.row(0);
  A.row(1) = xa.y() * Pa.row(2) - Pa.row(1);
  A.row(2) = xb.x() * Pb.row(2) - Pb.row(0);
  A.row(3) = xb.y() * Pb.row(2) - Pb.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return false;
  *p_world = h.head<3>() / h(3);
  return p_world->allFinite();
}

// Gauss-Newton on the point over its observations (same residuals as the bundle adjuster).
void RefinePoint(const StereoCameraModel& camera, const PyramidScales& scales,
                            const std::vector<std::pair<const View*, int>>& views,
                            Eigen::Vector3d* p_world) {
  constexpr int kIterations = 5;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& [view, index] : views) {
      const Frame& f = view->kf->frame;
      const Eigen::Vector3d pc = view->R * *p_world + view->t;
      if (pc.z() <= 0) return;
      const auto& k = f.keypoints[index];
      const double inv_sigma = std::sqrt(scales.inv_sigma2[k.octave]);
      const double inv_z = 1.0 / pc.z();
      Eigen::Matrix3d J;  // rows: d residual / d p_camera (residual = observed - projected)
      J.row(0) << -camera.fx_px * inv_z * inv_sigma, 0,
          camera.fx_px * pc.x() * inv_z * inv_z * inv_sigma;
      J.row(1) << 0, -camera.fy_px * inv_z * inv_sigma,
          camera.fy_px * pc.y() * inv_z * inv_z * inv_sigma;
      J.row(2) << 0, 0, camera.bf() * inv_z * inv_z;
      Eigen::Vector3d r((k.pt.x - (camera.fx_px * pc.x() * inv_z + camera.cx_px)) * inv_sigma,
                        (k.pt.y - (camera.fy_px * pc.y() * inv_z + camera.cy_px)) * inv_sigma,
                        (k.pt.x - f.u_right[index]) - camera.bf() * inv_z);
      const int rows = f.u_right[index] >= 0 ? 3 : 2;
      const Eigen::MatrixXd Jw = J.topRows(rows) * view->R;
      H += Jw.transpose() * Jw;
      g += Jw.transpose() * r.head(rows);
    }
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    if (!step.allFinite()) return;
    *p_world += step;
    if (step.squaredNorm() < 1e-12) return;
  }
}

// The keypoints of a keyframe without a map point, with what the epipolar test reads of them
// laid out by member (structure of arrays), so that the test runs two at a time.
struct FreeKeypoints {
  std::vector<int> index;
  std::vector<double> x_px, y_px;
  std::vector<double> threshold;  // kChi2Epipolar * scale^2 at the keypoint's octave
};

FreeKeypoints FreeKeypointsOf(const Frame& f, const PyramidScales& scales) {
  FreeKeypoints free;
  for (int j = 0; j < f.size(); ++j) {
    if (f.map_point_ids[j] >= 0) continue;
    const cv::KeyPoint& k = f.keypoints[j];
    free.index.push_back(j);
    free.x_px.push_back(k.pt.x);
    free.y_px.push_back(k.pt.y);
    free.threshold.push_back(kChi2Epipolar * scales.scale[k.octave] * scales.scale[k.octave]);
  }
  return free;
}

// The keypoints of `free` (their frame indices, ascending) within the 95% band of the epipolar
// line (a, b, c) in pixels: (a x + b y + c)^2 / (a^2 + b^2) <= threshold, with
// inv_norm2 = 1 / (a^2 + b^2). The scalar test's arithmetic, also on SSE2's two lanes and
// AVX2's four (epipolar_avx2.cc).
void NearEpipolarLine(const FreeKeypoints& free, const Eigen::Vector3d& line, double inv_norm2,
                      std::vector<int>* near) {
  near->clear();
  const int n = static_cast<int>(free.index.size());
  int k = 0;
  if (base::CpuHasAvx2() && n >= 4) {  // four at a time, then the rest below
    // In parts through a buffer on the stack, appended: resizing `near` to n for the kernel's
    // output zeroed n ints per call, 9% of the tracking thread's instructions (issue 20).
    constexpr int kPart = 256;  // a multiple of 4
    int part_found[kPart];
    for (int start = 0; start + 4 <= n; start += kPart) {
      const int length = std::min(kPart, n - start);
      int done = 0;
      const int found = internal::NearEpipolarLineAvx2(
          free.x_px.data() + start, free.y_px.data() + start, free.threshold.data() + start,
          free.index.data() + start, length, line.x(), line.y(), line.z(), inv_norm2, part_found, &done);
      near->insert(near->end(), part_found, part_found + found);
      k = start + done;
      if (done < length) break;  // the last part's remainder (fewer than 4) goes below
    }
  }
#if defined(__SSE2__)
  const __m128d a = _mm_set1_pd(line.x()), b = _mm_set1_pd(line.y()), c = _mm_set1_pd(line.z());
  const __m128d inverse = _mm_set1_pd(inv_norm2);
  for (; k + 2 <= n; k += 2) {
    const __m128d e = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a, _mm_loadu_pd(&free.x_px[k])),
                                            _mm_mul_pd(b, _mm_loadu_pd(&free.y_px[k]))),
                                 c);
    const __m128d distance = _mm_mul_pd(_mm_mul_pd(e, e), inverse);
    const int pass = _mm_movemask_pd(_mm_cmpngt_pd(distance, _mm_loadu_pd(&free.threshold[k])));
    if (pass & 1) near->push_back(free.index[k]);
    if (pass & 2) near->push_back(free.index[k + 1]);
  }
#endif
  for (; k < n; ++k) {
    const double e = line.x() * free.x_px[k] + line.y() * free.y_px[k] + line.z();
    if (!(e * e * inv_norm2 > free.threshold[k])) near->push_back(free.index[k]);
  }
}

struct Candidate {
  double cos_parallax;
  int64_t keyframe_id;
  int index;
  bool operator<(const Candidate& o) const {
    return std::tie(cos_parallax, keyframe_id, index) <
           std::tie(o.cos_parallax, o.keyframe_id, o.index);
  }
};

}  // namespace

std::vector<int64_t> TriangulateNewPoints(int64_t keyframe_id, const StereoCameraModel& camera,
                                          const PyramidScales& scales,
                                          const TriangulationOptions& options, Map* map,
                                          TriangulationStats* stats) {
  std::vector<int64_t> created;
  const KeyFrame& kf1 = map->keyframes().at(keyframe_id);
  const Frame& f1 = kf1.frame;
  const View v1 = MakeView(kf1);
  // Keypoints of the new keyframe without a map point. Close stereo keypoints are left out:
  // tracking mapped each of them already or chose not to (a revisited place).
  std::vector<int> free1;
  for (int i = 0; i < f1.size(); ++i) {
    if (f1.map_point_ids[i] >= 0) continue;
    if (f1.depth_m[i] > 0 && f1.depth_m[i] < options.close_depth_m) continue;
    free1.push_back(i);
  }
  if (free1.empty()) return created;
  std::vector<Eigen::Vector3d> ray1(f1.size());  // world-frame bearing of each free keypoint
  for (int i : free1) ray1[i] = (v1.R.transpose() * Normalised(camera, f1.keypoints[i])).normalized();

  const Eigen::Matrix3d K_inv_T =
      (Eigen::Matrix3d() << 1.0 / camera.fx_px, 0, 0, 0, 1.0 / camera.fy_px, 0,
       -camera.cx_px / camera.fx_px, -camera.cy_px / camera.fy_px, 1.0)
          .finished();
  std::vector<std::vector<Candidate>> candidates(f1.size());
  std::vector<View> views;
  for (int64_t kf2_id : map->BestCovisible(keyframe_id, options.neighbours)) {
    const KeyFrame& kf2 = map->keyframes().at(kf2_id);
    const Frame& f2 = kf2.frame;
    const View v2 = MakeView(kf2);
    // ORB-SLAM2: a neighbour closer than the stereo baseline adds nothing to the stereo pair.
    if ((v2.centre_world - v1.centre_world).norm() < camera.baseline_m) continue;
    const Eigen::Matrix3d R21 = v2.R * v1.R.transpose();
    const Eigen::Vector3d t21 = v2.t - R21 * v1.t;
    Eigen::Matrix3d t_cross;
    t_cross << 0, -t21.z(), t21.y(), t21.z(), 0, -t21.x(), -t21.y(), t21.x(), 0;
    const Eigen::Matrix3d E21 = t_cross * R21;

    const FreeKeypoints free2 = FreeKeypointsOf(f2, scales);
    // Best match of each free keypoint of kf1; kf2 keypoints claimed by several keep the best.
    std::vector<std::pair<int, int>> claim(f2.size(), {1 << 30, -1});  // (distance, i)
    std::vector<int> near_line;
    for (int i : free1) {
      const cv::KeyPoint& k1 = f1.keypoints[i];
      const Eigen::Vector3d line = K_inv_T * (E21 * Normalised(camera, k1));  // pixels
      const double inv_norm2 = 1.0 / (line.x() * line.x() + line.y() * line.y());
      NearEpipolarLine(free2, line, inv_norm2, &near_line);
      int best = options.max_descriptor_distance + 1, second = 256, best_j = -1;
      for (const int j : near_line) {
        const int d = HammingDistance(f1.descriptors[i], f2.descriptors[j]);
        if (d < best) {
          second = best;
          best = d;
          best_j = j;
        } else if (d < second) {
          second = d;
        }
      }
      if (best_j < 0 || best > options.ratio * second) continue;
      if (best < claim[best_j].first) claim[best_j] = {best, i};
    }
    for (int j : free2.index) {
      const int i = claim[j].second;
      if (i < 0) continue;
      const Eigen::Vector3d ray2 =
          (v2.R.transpose() * Normalised(camera, f2.keypoints[j])).normalized();
      candidates[i].push_back({ray1[i].dot(ray2), kf2_id, j});
      ++stats->matches;
    }
    views.push_back(v2);
  }
  auto view_of = [&](int64_t id) -> const View& {
    return *std::find_if(views.begin(), views.end(),
                         [id](const View& v) { return v.kf->id == id; });
  };

  const double ratio_factor = options.scale_consistency * scales.scale_factor;
  for (int i : free1) {
    std::vector<Candidate>& list = candidates[i];
    if (list.empty()) continue;
    std::sort(list.begin(), list.end());  // widest parallax first
    const cv::KeyPoint& k1 = f1.keypoints[i];
    const double cos_stereo1 = CosStereoParallax(camera, f1, i);
    Eigen::Vector3d p_world;
    size_t chosen = list.size();
    for (size_t c = 0; c < list.size(); ++c) {
      const Candidate& cand = list[c];
      const View& v2 = view_of(cand.keyframe_id);
      const Frame& f2 = v2.kf->frame;
      if (f2.map_point_ids[cand.index] >= 0) continue;  // taken by an earlier keypoint
      const double cos_parallax = cand.cos_parallax;
      const double cos_stereo =
          std::min(cos_stereo1, CosStereoParallax(camera, f2, cand.index));
      if (cos_parallax <= 0 || cos_parallax >= options.max_cos_parallax ||
          cos_parallax >= cos_stereo) {
        continue;
      }
      const cv::KeyPoint& k2 = f2.keypoints[cand.index];
      if (!TriangulateDlt(v1, Normalised(camera, k1), v2, Normalised(camera, k2), &p_world)) {
        continue;
      }
      if (!PassesChi2(camera, scales, v1, i, p_world) ||
          !PassesChi2(camera, scales, v2, cand.index, p_world)) {
        continue;
      }
      const double ratio_distance =
          (p_world - v2.centre_world).norm() / (p_world - v1.centre_world).norm();
      const double ratio_octave = scales.scale[k1.octave] / scales.scale[k2.octave];
      if (ratio_distance * ratio_factor < ratio_octave ||
          ratio_distance > ratio_octave * ratio_factor) {
        continue;
      }
      chosen = c;
      break;
    }
    if (chosen == list.size()) continue;
    // Every view that agrees with the pair's point, refined over all of them together.
    std::vector<std::pair<const View*, int>> agreeing = {{&v1, i},
                                                         {&view_of(list[chosen].keyframe_id),
                                                          list[chosen].index}};
    for (size_t c = 0; c < list.size(); ++c) {
      if (c == chosen) continue;
      const View& v = view_of(list[c].keyframe_id);
      if (v.kf->frame.map_point_ids[list[c].index] >= 0) continue;
      if (PassesChi2(camera, scales, v, list[c].index, p_world)) agreeing.push_back({&v, list[c].index});
    }
    RefinePoint(camera, scales, agreeing, &p_world);
    std::vector<std::pair<const View*, int>> kept;
    for (const auto& [v, index] : agreeing) {
      if (PassesChi2(camera, scales, *v, index, p_world)) kept.push_back({v, index});
    }
    if (static_cast<int>(kept.size()) < options.min_views || kept[0].first != &v1) continue;
    // Ours: a point within stereo range that no view matched in stereo is most likely an
    // occlusion corner (seen by one camera of the pair only), which moves with the viewpoint.
    if ((v1.R * p_world + v1.t).z() < options.close_depth_m &&
        std::none_of(kept.begin(), kept.end(),
                     [](const auto& v) { return v.first->kf->frame.u_right[v.second] >= 0; })) {
      continue;
    }
    MapPoint& p = map->AddMapPoint(p_world, keyframe_id, i, scales);
    const int64_t pid = p.id;
    p.triangulated = true;
    p.first_depth_m = (v1.R * p_world + v1.t).z();
    for (size_t k = 1; k < kept.size(); ++k) {
      map->AddObservation(pid, kept[k].first->kf->id, kept[k].second);
    }
    stats->extra_observations += static_cast<int>(kept.size()) - 2;
    map->UpdatePoint(pid, scales);
    created.push_back(pid);
    ++stats->created;
  }
  return created;
}

}  // namespace uavrecon::slam
