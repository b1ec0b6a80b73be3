#include "client/progress_printer.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "absl/strings/str_format.h"

namespace uavrecon::client {
namespace v1 = ::uavrecon::v1;

ProgressPrinter::ProgressPrinter() : terminal_(isatty(fileno(stderr)) != 0) {}

void ProgressPrinter::OnEvent(const v1::MissionEvent& event) {
  if (event.has_state_change()) {
    phase_ = v1::FlightPhase_Name(event.state_change().phase());
    if (!terminal_) std::cerr << absl::StrFormat("t=%7.1fs %s\n", event.sim_time_s(), event.state_change().reason());
    return;
  }
  if (event.has_nbv_plan() && !terminal_) {
    std::cerr << absl::StrFormat("t=%7.1fs NBV plan %d: %d views\n", event.sim_time_s(), event.nbv_plan().round(),
                                 event.nbv_plan().views_size());
    return;
  }
  if (event.has_log()) {  // warnings and errors always; they say what the mission gave up
    if (event.log().severity() < v1::LogLine::WARNING) return;
    std::cerr << absl::StrFormat("%st=%7.1fs %s: %s\n", terminal_ ? "\n" : "", event.sim_time_s(),
                                 v1::LogLine::Severity_Name(event.log().severity()), event.log().text());
    return;
  }
  if (!event.has_metrics()) return;
  const v1::MetricsSample& m = event.metrics();
  std::string line = absl::StrFormat("t=%7.1fs %-10s points %6d recall %5.1f%% precision %5.1f%%", m.sim_time_s(),
                                     phase_, m.map_points(), 100 * m.recall(), 100 * m.precision());
  if (m.dense_points() > 0) absl::StrAppendFormat(&line, " dense recall %5.1f%%", 100 * m.dense_recall());
  absl::StrAppendFormat(&line, " %s RTF %.2f", v1::TrackingState_Name(m.tracking_state()), m.real_time_factor());
  if (terminal_) {
    std::cerr << "\r" << line << "   " << std::flush;
  } else if (m.sim_time_s() >= next_minute_s_) {
    std::cerr << line << "\n";
    next_minute_s_ += 60.0;
  }
}

void ProgressPrinter::Finish() {
  if (terminal_) std::cerr << "\n";
}

}  // namespace uavrecon::client
