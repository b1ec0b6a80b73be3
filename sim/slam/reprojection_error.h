// Stereo and monocular reprojection residuals for Ceres (ORB-SLAM2 III-B). A pose is a
// 6-vector increment (angle-axis, translation) applied on the left of a fixed linearisation
// pose: p_camera = R(delta) * (T0 * p_world) + t(delta). Increments stay small, so the
// angle-axis parameterisation never nears its singularity.
#ifndef UAVRECON_SIM_SLAM_REPROJECTION_ERROR_H_
#define UAVRECON_SIM_SLAM_REPROJECTION_ERROR_H_

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

#include "sim/slam/types.h"

namespace uavrecon::slam {

// Residual (u_l, v, [disparity]) observed minus projected. u_l and v are whitened by 1/sigma
// of the keypoint's level (ORB-SLAM2 III-B). kStereo adds the disparity u_l - u_r = bf / z
// with sigma 1 px at every level: our stereo matcher measures it on the full-resolution
// image (stereo_matcher.h), so a coarse keypoint's depth is as well known as a fine one's.
// This is ORB-SLAM2's (u_l, v, u_r) observation with a different (diagonal) weighting.
template <bool kStereo>
struct ReprojectionError {
  ReprojectionError(const StereoCameraModel& camera, double u, double v, double ur,
                    double inv_sigma, const Eigen::Isometry3d& T0)
      : camera(camera), u(u), v(v), ur(ur), inv_sigma(inv_sigma), T0(T0) {}

  // Pose-and-point form: parameters delta[6], point_world[3].
  template <typename T>
  bool operator()(const T* delta, const T* point_world, T* residual) const {
    T p0[3];
    for (int r = 0; r < 3; ++r) {
      p0[r] = T(T0.translation()[r]);
      for (int c = 0; c < 3; ++c) p0[r] += T(T0.linear()(r, c)) * point_world[c];
    }
    return Residual(delta, p0, residual);
  }

  template <typename T>
  bool Residual(const T* delta, const T* p0, T* residual) const {
    T p[3];
    ceres::AngleAxisRotatePoint(delta, p0, p);
    p[0] += delta[3];
    p[1] += delta[4];
    p[2] += delta[5];
    if (p[2] < T(1e-6)) p[2] = T(1e-6);
    const T inv_z = T(1.0) / p[2];
    const T pu = T(camera.fx_px) * p[0] * inv_z + T(camera.cx_px);
    residual[0] = (T(u) - pu) * T(inv_sigma);
    residual[1] = (T(v) - (T(camera.fy_px) * p[1] * inv_z + T(camera.cy_px))) * T(inv_sigma);
    if constexpr (kStereo) residual[2] = T(u - ur) - T(camera.bf()) * inv_z;
    return true;
  }

  StereoCameraModel camera;
  double u, v, ur, inv_sigma;
  Eigen::Isometry3d T0;
};

// Pose-only form: the point is fixed, parameters delta[6].
template <bool kStereo>
struct PoseOnlyReprojectionError {
  PoseOnlyReprojectionError(const ReprojectionError<kStereo>& base, const Eigen::Vector3d& p0)
      : base(base), p0(p0) {}
  template <typename T>
  bool operator()(const T* delta, T* residual) const {
    const T p[3] = {T(p0.x()), T(p0.y()), T(p0.z())};
    return base.Residual(delta, p, residual);
  }
  ReprojectionError<kStereo> base;
  Eigen::Vector3d p0;  // T0 * p_world
};

// Chi-square of a stereo or monocular observation (same weighting as the residuals).
inline double ObservationChi2(const StereoCameraModel& camera, const Eigen::Vector3d& p_camera,
                              double u, double v, double ur, double inv_sigma2, bool stereo) {
  const double inv_z = 1.0 / p_camera.z();
  const double pu = camera.fx_px * p_camera.x() * inv_z + camera.cx_px;
  const double pv = camera.fy_px * p_camera.y() * inv_z + camera.cy_px;
  double chi2 = ((pu - u) * (pu - u) + (pv - v) * (pv - v)) * inv_sigma2;
  if (stereo) {
    const double dd = (u - ur) - camera.bf() * inv_z;
    chi2 += dd * dd;
  }
  return chi2;
}

// T = exp(delta) * T0.
inline Eigen::Isometry3d ApplyIncrement(const double* delta, const Eigen::Isometry3d& T0) {
  Eigen::Isometry3d inc = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d aa(delta[0], delta[1], delta[2]);
  const double angle = aa.norm();
  if (angle > 0) inc.linear() = Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix();
  inc.translation() = Eigen::Vector3d(delta[3], delta[4], delta[5]);
  Eigen::Isometry3d out = inc * T0;
  // Re-orthonormalise so accumulated increments never drift off SO(3).
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_REPROJECTION_ERROR_H_
