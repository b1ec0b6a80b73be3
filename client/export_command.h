// `uavrecon export-sequence --spec F --out DIR [--planner P] [--max-sim-time S]`: flies the
// spec's mission and writes exactly the stereo frames our SLAM sees, with the calibration and
// the true trajectory, in the EuRoC/ASL layout, so ORB-SLAM2/3, Basalt or OpenVINS can run on
// the same images:
//   DIR/mav0/cam0/data/<t_ns>.png, cam0/data.csv, cam0/sensor.yaml   (left, reference)
//   DIR/mav0/cam1/...                                               (right)
//   DIR/mav0/state_groundtruth_estimate0/data.csv                    (body pose and velocity)
// Timestamps are sim time in nanoseconds. Exit 0, 2 on bad input, 3 if the mission failed
// (the frames flown until then are still written).
#ifndef UAVRECON_CLIENT_EXPORT_COMMAND_H_
#define UAVRECON_CLIENT_EXPORT_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddExportCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EXPORT_COMMAND_H_
