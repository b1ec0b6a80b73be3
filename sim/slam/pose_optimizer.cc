#include "sim/slam/pose_optimizer.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <limits>

#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {
namespace {

constexpr int kRounds = 4;               // ORB-SLAM2: 4 optimisations, re-classifying between
constexpr int kMaxIterations = 10;       // per round (ORB-SLAM2: 10)
constexpr double kFunctionTolerance = 1e-6;   // relative cost change that ends a round
constexpr double kStepTolerance = 1e-10;      // |delta| that ends a round

struct Observation {
  int index;
  Eigen::Vector3d p_world;
  double u, v, ur;
  double inv_sigma, inv_sigma2;
  bool stereo;
};

// Whitened residual of `o` at pose T (reprojection_error.h). Returns the number of rows (2 or
// 3), 0 if the point is behind the camera. With J != null also fills the rows of
// d residual / d delta, delta = (omega, t) applied on the left.
int Residual(const StereoCameraModel& camera, const Observation& o, const Eigen::Matrix3d& R,
             const Eigen::Vector3d& t, double* r, Eigen::Matrix<double, 3, 6>* J) {
  const Eigen::Vector3d p = R * o.p_world + t;
  Eigen::Matrix3d dr_dp;
  const int rows = WhitenedResidual(camera, p, o.u, o.v, o.stereo ? o.ur : -1.0, o.inv_sigma, r,
                                    J != nullptr ? &dr_dp : nullptr);
  if (rows > 0 && J != nullptr) PoseJacobian(dr_dp, p, rows, J);
  return rows;
}

double TotalCost(const StereoCameraModel& camera, const std::vector<Observation>& obs,
                 const std::vector<char>& use, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  double cost = 0, weight, r[3];
  for (size_t k = 0; k < obs.size(); ++k) {
    if (!use[k]) continue;
    const int rows = Residual(camera, obs[k], R, t, r, nullptr);
    if (rows == 0) continue;
    double s = 0;
    for (int i = 0; i < rows; ++i) s += r[i] * r[i];
    cost += HuberCost(s, obs[k].stereo ? kChi2Stereo : kChi2Mono, &weight);
  }
  return cost;
}

// Levenberg-Marquardt on the 6-DoF pose with Huber IRLS weights. Deterministic.
Eigen::Isometry3d Minimize(const StereoCameraModel& camera, const std::vector<Observation>& obs,
                           const std::vector<char>& use, Eigen::Isometry3d T) {
  double lambda = 1e-4;
  double cost = TotalCost(camera, obs, use, T);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 3, 6> J;
    double r[3], weight;
    for (size_t k = 0; k < obs.size(); ++k) {
      if (!use[k]) continue;
      const int rows = Residual(camera, obs[k], R, t, r, &J);
      if (rows == 0) continue;
      double s = 0;
      for (int i = 0; i < rows; ++i) s += r[i] * r[i];
      HuberCost(s, obs[k].stereo ? kChi2Stereo : kChi2Mono, &weight);
      for (int i = 0; i < rows; ++i) {
        AddRankOneUpper(J, i, weight, &H);
        g += weight * r[i] * J.row(i).transpose();
      }
    }
    H.triangularView<Eigen::StrictlyLower>() = H.transpose();
    // Try steps with growing damping until the cost falls (at most a few tries).
    bool improved = false;
    for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> A = H;
      A.diagonal() *= 1.0 + lambda;
      const Eigen::Matrix<double, 6, 1> delta = A.ldlt().solve(-g);
      if (!delta.allFinite()) break;
      const Eigen::Isometry3d candidate = ApplyIncrement(delta.data(), T);
      const double candidate_cost = TotalCost(camera, obs, use, candidate);
      if (candidate_cost <= cost) {
        const double decrease = cost - candidate_cost;
        T = candidate;
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
        const bool converged = decrease <= kFunctionTolerance * cost ||
                               delta.squaredNorm() < kStepTolerance * kStepTolerance;
        cost = candidate_cost;
        if (converged) return T;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return T;
}

}  // namespace

int OptimizePose(const Map& map, const StereoCameraModel& camera, const PyramidScales& scales,
                 Frame* frame) {
  std::vector<Observation> obs;
  frame->outlier.assign(frame->size(), 0);
  for (int i = 0; i < frame->size(); ++i) {
    const int64_t pid = frame->map_point_ids[i];
    if (pid < 0) continue;
    const MapPoint* point = map.FindPoint(pid);
    if (point == nullptr) {
      frame->map_point_ids[i] = -1;
      continue;
    }
    const auto& k = frame->keypoints[i];
    const double inv_sigma2 = scales.inv_sigma2[k.octave];
    obs.push_back({i, point->position_world, k.pt.x, k.pt.y, frame->u_right[i],
                   std::sqrt(inv_sigma2), inv_sigma2, frame->u_right[i] >= 0});
  }
  if (obs.size() < 3) {
    for (const auto& o : obs) frame->outlier[o.index] = 1;
    return 0;
  }

  std::vector<char> use(obs.size(), 1);
  int inliers = 0;
  for (int round = 0; round < kRounds; ++round) {
    int residuals = 0;
    for (char u : use) residuals += u;
    if (residuals < 3) break;
    frame->T_camera_world = Minimize(camera, obs, use, frame->T_camera_world);

    // Classify every match (outliers may come back) with the chi-square test.
    inliers = 0;
    for (size_t k = 0; k < obs.size(); ++k) {
      const Observation& o = obs[k];
      const Eigen::Vector3d pc = frame->T_camera_world * o.p_world;
      bool outlier = pc.z() <= 0;
      if (!outlier) {
        const double chi2 = ObservationChi2(camera, pc, o.u, o.v, o.ur, o.inv_sigma2, o.stereo);
        outlier = chi2 > (o.stereo ? kChi2Stereo : kChi2Mono);
      }
      frame->outlier[o.index] = outlier ? 1 : 0;
      use[k] = outlier ? 0 : 1;
      if (!outlier) ++inliers;
    }
    if (inliers < 10) break;
  }
  return inliers;
}

double PoseTranslationStd_m(const Map& map, const StereoCameraModel& camera, const PyramidScales& scales,
                            const Frame& frame) {
  const Eigen::Matrix3d R = frame.T_camera_world.linear();
  const Eigen::Vector3d t = frame.T_camera_world.translation();
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 3, 6> J;
  double r[3];
  int used = 0;
  for (int i = 0; i < frame.size(); ++i) {
    const int64_t pid = frame.map_point_ids[i];
    if (pid < 0 || (i < static_cast<int>(frame.outlier.size()) && frame.outlier[i])) continue;
    const MapPoint* point = map.FindPoint(pid);
    if (point == nullptr) continue;
    const auto& k = frame.keypoints[i];
    const double inv_sigma2 = scales.inv_sigma2[k.octave];
    const Observation o{i, point->position_world, k.pt.x, k.pt.y, frame.u_right[i], std::sqrt(inv_sigma2),
                        inv_sigma2, frame.u_right[i] >= 0};
    const int rows = Residual(camera, o, R, t, r, &J);
    for (int row = 0; row < rows; ++row) AddRankOneUpper(J, row, 1.0, &H);
    used += rows > 0 ? 1 : 0;
  }
  if (used < 3) return std::numeric_limits<double>::infinity();
  H.triangularView<Eigen::StrictlyLower>() = H.transpose();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::Matrix<double, 6, 6> covariance = ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance.bottomRightCorner<3, 3>());
  return std::sqrt(std::max(eigen.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace uavrecon::slam
