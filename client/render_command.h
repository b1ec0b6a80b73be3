// `uavrecon render --spec F --pose x,y,z,yaw_deg,pitch_deg --out DIR`: renders what the stereo
// camera sees from one vehicle pose and writes left.png, right.png (8-bit grey) and depth.png
// (16-bit, millimetres of z-depth; 0 where the ray sees the sky or lies beyond 65.535 m).
// The pose is the vehicle body's (position in metres, yaw and pitch in degrees, positive
// pitch looks down); the camera sits on its mount as in the spec. Exit 0, or 2 on bad input.
#ifndef UAVRECON_CLIENT_RENDER_COMMAND_H_
#define UAVRECON_CLIENT_RENDER_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddRenderCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_RENDER_COMMAND_H_
