// Mission progress on stderr, for `run` (embedded) and `watch` / `submit --watch` (remote):
// a rewritten line on a terminal; when stderr is not a terminal, one line per state change
// and NBV plan and one per sim-minute, so logs stay short and free of control characters.
#ifndef UAVRECON_CLIENT_PROGRESS_PRINTER_H_
#define UAVRECON_CLIENT_PROGRESS_PRINTER_H_

#include <string>

#include "sim/mission/mission_result.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

class ProgressPrinter : public mission::MissionObserver {
 public:
  ProgressPrinter();
  void OnEvent(const uavrecon::v1::MissionEvent& event) override;
  // Ends the rewritten line on a terminal.
  void Finish();

 private:
  bool terminal_;
  std::string phase_ = "TAKEOFF";
  double next_minute_s_ = 0.0;
};

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_PROGRESS_PRINTER_H_
