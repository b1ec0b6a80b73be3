// Stereo and monocular reprojection residuals (ORB-SLAM2 III-B), their derivatives and the
// robust loss, shared by motion-only BA (pose_optimizer.h) and bundle adjustment
// (bundle_adjustment.h). A pose increment is a 6-vector delta = (omega, t) applied on the
// left: T <- exp(delta) * T, so d p_camera / d delta = [-[p_camera]x  I].
#ifndef UAVRECON_SIM_SLAM_REPROJECTION_ERROR_H_
#define UAVRECON_SIM_SLAM_REPROJECTION_ERROR_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/slam/types.h"

namespace uavrecon::slam {

// Points closer to the image plane than this give no residual (they are behind the camera).
inline constexpr double kMinResidualDepth_m = 1e-6;

// Residual (u_l, v, [disparity]) observed minus projected of a keypoint at (u, v) seeing the
// camera-frame point `p`. u and v are whitened by 1/sigma of the keypoint's level
// (`inv_sigma`, ORB-SLAM2 III-B). A stereo keypoint (ur >= 0) adds the disparity
// u - ur = bf / z with sigma 1 px at every level: our stereo matcher measures it on the
// full-resolution image (stereo_matcher.h), so a coarse keypoint's depth is as well known as
// a fine one's. This is ORB-SLAM2's (u_l, v, u_r) observation with a different (diagonal)
// weighting. Returns the number of rows (2 or 3), or 0 if p.z() < kMinResidualDepth_m. With
// `dr_dp` != null also fills its first rows with d r / d p.
inline int WhitenedResidual(const StereoCameraModel& camera, const Eigen::Vector3d& p, double u,
                            double v, double ur, double inv_sigma, double* r,
                            Eigen::Matrix3d* dr_dp) {
  if (p.z() < kMinResidualDepth_m) return 0;
  const bool stereo = ur >= 0;
  const double inv_z = 1.0 / p.z();
  const double x = p.x() * inv_z, y = p.y() * inv_z;
  r[0] = (u - (camera.fx_px * x + camera.cx_px)) * inv_sigma;
  r[1] = (v - (camera.fy_px * y + camera.cy_px)) * inv_sigma;
  if (stereo) r[2] = (u - ur) - camera.bf() * inv_z;
  if (dr_dp != nullptr) {
    dr_dp->row(0) = Eigen::RowVector3d(camera.fx_px * inv_z, 0, -camera.fx_px * x * inv_z) * -inv_sigma;
    dr_dp->row(1) = Eigen::RowVector3d(0, camera.fy_px * inv_z, -camera.fy_px * y * inv_z) * -inv_sigma;
    dr_dp->row(2) = Eigen::RowVector3d(0, 0, camera.bf() * inv_z * inv_z);
  }
  return stereo ? 3 : 2;
}

// d r / d delta from d r / d p (rows of WhitenedResidual) at camera-frame point `p`: a row a
// gives (p x a, a).
inline void PoseJacobian(const Eigen::Matrix3d& dr_dp, const Eigen::Vector3d& p, int rows,
                         Eigen::Matrix<double, 3, 6>* J) {
  for (int k = 0; k < rows; ++k) {
    const Eigen::Vector3d a = dr_dp.row(k).transpose();
    J->row(k).head<3>() = p.cross(a).transpose();
    J->row(k).tail<3>() = a.transpose();
  }
}

// Adds weight * J.row(row)' J.row(row) to the upper triangle of the 6x6 normal matrix H, with
// the arithmetic of Eigen's selfadjointView<Upper>().rankUpdate(J.row(row).transpose(), weight)
// (SelfadjointProduct.h, selfadjoint_rank1_update): column i gains (weight v_i) v_r for
// r <= i, each product rounded and then added, so the bits are the same. Eigen's call copies
// the strided row and runs a generic loop over runtime lengths: it was 15% of the tracking
// thread's instructions (issue 20). The strictly lower triangle is not touched.
inline void AddRankOneUpper(const Eigen::Matrix<double, 3, 6>& J, int row, double weight,
                            Eigen::Matrix<double, 6, 6>* H) {
  double v[6];
  for (int c = 0; c < 6; ++c) v[c] = J(row, c);
  for (int i = 0; i < 6; ++i) {
    const double scaled = weight * v[i];
    for (int r = 0; r <= i; ++r) (*H)(r, i) += scaled * v[r];
  }
}

// Huber cost of one observation's squared whitened residual `s`, with a^2 = `chi2` (Ceres's
// HuberLoss(a)): s below a^2, 2 a sqrt(s) - a^2 above. `weight` gets rho'(s), the IRLS weight
// (for Huber the same as Ceres's residual correction, since rho'' <= 0).
inline double HuberCost(double s, double chi2, double* weight) {
  if (s <= chi2) {
    *weight = 1.0;
    return s;
  }
  const double a = std::sqrt(chi2), root = std::sqrt(s);
  *weight = a / root;
  return 2.0 * a * root - chi2;
}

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
