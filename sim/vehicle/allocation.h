// Rotor layout and control allocation of the fixed-tilt, fully-actuated hexarotor.
//
// Six rotors sit at the ends of arms of length L at azimuths psi_i = 30 deg + i * 60 deg in
// the FLU body plane (no arm points straight ahead, so the forward camera sees between two
// rotors). Each thrust axis is the body z axis rotated about its own arm by alpha_i =
// s_i * tilt, where s_i = +1 (counter-clockwise seen from above, even i) or -1 (clockwise, odd
// i) is the spin direction. Tying the tilt sign to the spin makes the yaw torque of the tilted
// thrust (-L sin(alpha_i) per newton) and the rotor's reaction torque (-s_i c cos(tilt)) add
// instead of cancel. This is the alternating fixed-tilt hexarotor of Rashad et al., "Fully
// Actuated Multirotor UAVs: A Literature Review", IEEE Robotics & Automation Magazine 2020
// (arXiv 2019), section "Fixed-tilt multirotors".
//
// Rotor i with thrust T_i >= 0 along unit axis n_i at hub p_i contributes the body wrench
//   force  = T_i n_i
//   torque = T_i (p_i x n_i - s_i c n_i)      (c = rotor drag torque per newton, metres)
// so the body wrench w = [force; torque] = A T with the 6x6 allocation matrix A whose column i
// is [n_i; p_i x n_i - s_i c n_i]. A has rank 6 for tilt > 0 and rank 4 at tilt 0 (the planar
// hexarotor cannot make a horizontal force without tilting its body).
//
// All functions are pure and thread-safe.
#ifndef UAVRECON_SIM_VEHICLE_ALLOCATION_H_
#define UAVRECON_SIM_VEHICLE_ALLOCATION_H_

#include <Eigen/Core>
#include <array>
#include <optional>

namespace uavrecon::vehicle {

inline constexpr int kNumRotors = 6;

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Geometry of the six rotors in the FLU body frame.
struct RotorLayout {
  std::array<Eigen::Vector3d, kNumRotors> hub_position_m;  // p_i
  std::array<Eigen::Vector3d, kNumRotors> thrust_axis;     // n_i, unit length
  std::array<int, kNumRotors> spin_direction;              // s_i: +1 CCW, -1 CW from above
};

// The layout described above. Requires arm_length_m > 0 (tilt may be any angle).
RotorLayout HexarotorLayout(double arm_length_m, double tilt_rad);

// Allocation matrix A (body wrench [force_n; torque_n_m] = A * rotor thrusts) of `layout`.
Matrix6d AllocationMatrix(const RotorLayout& layout, double drag_torque_m);

// Shorthand for AllocationMatrix(HexarotorLayout(arm_length_m, tilt_rad), drag_torque_m).
Matrix6d AllocationMatrix(double arm_length_m, double tilt_rad, double drag_torque_m);

// Numerical rank of `allocation`: singular values above `relative_tolerance` times the largest.
int AllocationRank(const Matrix6d& allocation, double relative_tolerance = 1e-9);

// A body wrench split by priority, as the controller produces it (all in the FLU body frame).
struct WrenchCommand {
  Eigen::Vector3d weight_force_n = Eigen::Vector3d::Zero();      // gravity compensation
  Eigen::Vector3d correction_force_n = Eigen::Vector3d::Zero();  // feedback + feed-forward
  Eigen::Vector3d torque_n_m = Eigen::Vector3d::Zero();
};

// Rotor thrusts for a wrench and how much of each part survived the thrust limits.
struct ThrustCommand {
  std::array<double, kNumRotors> thrust_n{};
  double correction_scale = 1.0;  // share of correction_force_n applied, in [0, 1]
  double torque_scale = 1.0;      // share of torque_n_m applied, in [0, 1]
  double weight_scale = 1.0;      // share of weight_force_n applied, in [0, 1]
  bool saturated = false;         // any scale below 1
};

// Maps a WrenchCommand to rotor thrusts in [0, max_thrust_n] through the inverse of a
// full-rank allocation matrix (pseudo-inverse otherwise). When the exact thrusts leave the
// limits, the parts give way in this order, each scaled by the largest factor in [0, 1] that
// fits while the parts above it stay whole:
//   1. the translational correction (position/velocity feedback and feed-forward),
//   2. the torque, only when even weight + torque alone do not fit,
//   3. the weight compensation, only when it alone does not fit (the commanded attitude is
//      beyond what the layout can hover at, see HoverPitchRange): the largest share that fits
//      with the full torque; if none does, weight + torque thrusts clamped rotor by rotor.
// So attitude control keeps priority over translation, and the vehicle never trades its weight
// support for a lateral manoeuvre. Scaling keeps each part's direction. Immutable after
// construction; Allocate is const and thread-safe.
class ThrustAllocator {
 public:
  // Requires max_thrust_n > 0.
  ThrustAllocator(const Matrix6d& allocation, double max_thrust_n);

  ThrustCommand Allocate(const WrenchCommand& wrench) const;

  const Matrix6d& allocation() const { return allocation_; }
  const Matrix6d& inverse() const { return inverse_; }

 private:
  Matrix6d allocation_;
  Matrix6d inverse_;
  double max_thrust_n_;
};

// Pitch angles (body rotation Rz(yaw) Ry(pitch), any yaw; positive = nose down) at which the
// rotors hold `weight_n` with zero torque and every thrust within [margin_n, max_thrust_n -
// margin_n]. For the alternating layout the range is asymmetric: nose down up to about the
// rotor tilt (two rotors push, four idle), nose up only to about atan(tan(tilt) / 2) (the
// pattern flips and the two pushing rotors run out first). Both {0, 0} when even level hover
// does not fit. Pure and thread-safe.
struct PitchRange {
  double min_rad = 0.0;  // <= 0
  double max_rad = 0.0;  // >= 0
};
PitchRange HoverPitchRange(const Matrix6d& allocation, double max_thrust_n, double weight_n,
                           double margin_n);

}  // namespace uavrecon::vehicle

#endif  // UAVRECON_SIM_VEHICLE_ALLOCATION_H_
