// The files of a result folder as ImportMission and `uavrecon-server --import` receive them
// from a client or a cluster node: PLY clouds, summary.json, metrics.csv (issue 22: the
// import parsers were not fuzzed). The first byte picks the parser.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/mission/result_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      (void)uavrecon::mission::ParsePlyCloudBytes(bytes, "cloud.ply");
      break;
    case 1:
      (void)uavrecon::mission::ParseSummaryJson(bytes, "summary.json");
      break;
    default:
      (void)uavrecon::mission::ParseMetricsCsv(bytes);
      break;
  }
  return 0;
}
