// Angle helpers shared by the simulation modules. Radians inside the code; degrees only where a
// person types them (the spec).
#ifndef UAVRECON_SIM_GEOMETRY_ANGLES_H_
#define UAVRECON_SIM_GEOMETRY_ANGLES_H_

#include <cmath>
#include <numbers>

namespace uavrecon::geometry {

constexpr double DegToRad(double degrees) { return degrees * std::numbers::pi / 180.0; }
constexpr double RadToDeg(double radians) { return radians * 180.0 / std::numbers::pi; }

// `angle_rad` wrapped into [-pi, pi).
inline double WrapToPi(double angle_rad) {
  double wrapped = std::fmod(angle_rad + std::numbers::pi, 2.0 * std::numbers::pi);
  if (wrapped < 0) wrapped += 2.0 * std::numbers::pi;
  return wrapped - std::numbers::pi;
}

}  // namespace uavrecon::geometry

#endif  // UAVRECON_SIM_GEOMETRY_ANGLES_H_
