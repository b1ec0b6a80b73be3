#include "sim/slam/pose_optimizer.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {
namespace {

constexpr int kRounds = 4;               // ORB-SLAM2: 4 optimisations, re-classifying between
constexpr int kMaxIterations = 10;       // per round (ORB-SLAM2: 10)
constexpr double kMinDepth_m = 1e-6;
constexpr double kFunctionTolerance = 1e-6;   // relative cost change that ends a round
constexpr double kStepTolerance = 1e-10;      // |delta| that ends a round

struct Observation {
  int index;
  Eigen::Vector3d p_world;
  double u, v, ur;
  double inv_sigma, inv_sigma2;
  bool stereo;
};

// Huber cost of one observation's squared whitened residual `s` (Ceres's HuberLoss(a) with
// a^2 = `chi2`: s below a^2, 2 a sqrt(s) - a^2 above) and its IRLS weight rho'(s).
inline double Huber(double s, double chi2, double* weight) {
  if (s <= chi2) {
    *weight = 1.0;
    return s;
  }
  const double a = std::sqrt(chi2), r = std::sqrt(s);
  *weight = a / r;
  return 2.0 * a * r - chi2;
}

// Whitened residual (observed minus projected, as ReprojectionError) of `o` at pose T.
// Returns the number of rows (2 or 3), 0 if the point is behind the camera. With J != null
// also fills the rows of d residual / d delta, delta = (omega, t) applied on the left.
int Residual(const StereoCameraModel& camera, const Observation& o, const Eigen::Matrix3d& R,
             const Eigen::Vector3d& t, double* r, Eigen::Matrix<double, 3, 6>* J) {
  const Eigen::Vector3d p = R * o.p_world + t;
  if (p.z() < kMinDepth_m) return 0;
  const double inv_z = 1.0 / p.z();
  const double x = p.x() * inv_z, y = p.y() * inv_z;
  r[0] = (o.u - (camera.fx_px * x + camera.cx_px)) * o.inv_sigma;
  r[1] = (o.v - (camera.fy_px * y + camera.cy_px)) * o.inv_sigma;
  if (o.stereo) r[2] = (o.u - o.ur) - camera.bf() * inv_z;
  if (J != nullptr) {
    // d r / d p, then d p / d delta = [-[p]x  I], so a row a gives (p x a, a).
    Eigen::Vector3d a[3];
    a[0] = Eigen::Vector3d(camera.fx_px * inv_z, 0, -camera.fx_px * x * inv_z) * -o.inv_sigma;
    a[1] = Eigen::Vector3d(0, camera.fy_px * inv_z, -camera.fy_px * y * inv_z) * -o.inv_sigma;
    a[2] = Eigen::Vector3d(0, 0, camera.bf() * inv_z * inv_z);
    const int rows = o.stereo ? 3 : 2;
    for (int k = 0; k < rows; ++k) {
      J->row(k).head<3>() = p.cross(a[k]).transpose();
      J->row(k).tail<3>() = a[k].transpose();
    }
  }
  return o.stereo ? 3 : 2;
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
    cost += Huber(s, obs[k].stereo ? kChi2Stereo : kChi2Mono, &weight);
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
      Huber(s, obs[k].stereo ? kChi2Stereo : kChi2Mono, &weight);
      for (int i = 0; i < rows; ++i) {
        H.selfadjointView<Eigen::Upper>().rankUpdate(J.row(i).transpose(), weight);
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
    auto it = map.points().find(pid);
    if (it == map.points().end()) {
      frame->map_point_ids[i] = -1;
      continue;
    }
    const auto& k = frame->keypoints[i];
    const double inv_sigma2 = scales.inv_sigma2[k.octave];
    obs.push_back({i, it->second.position_world, k.pt.x, k.pt.y, frame->u_right[i],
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

}  // namespace uavrecon::slam
