// Sweeps: many missions from one file, for parameter studies such as the thesis's Table 5.6
// (9 cases x 5 trials). A sweep file is JSON:
//   {
//     "name": "thesis-table-5-6",          // the default sweep id: [a-z0-9-], 1-55 characters
//     "description": "...",                // optional
//     "base_spec": "default" | "spec.json" (relative to the sweep file) | { spec fields },
//     "trials": 5,                          // missions per point, seeds first_seed + trial
//     "first_seed": 1,                      // optional, default 1
//     "cases": [{"name": "case-1", "set": {"planner.nop_threshold": 15}}],   // optional
//     "grid": {"planner.voxel_resolution_m": [0.2, 0.4]},                   // optional
//     "icp_reference": "case-name"          // optional: a point whose cloud the others are
//   }                                       // ICP-compared against, trial by trial
// Field paths are the MissionSpec JSON paths that `uavrecon spec default` prints. The points
// are every case (in file order) times every grid combination (keys in file order, the first
// key varying slowest); a sweep with neither is one point. Missions are trial-major: mission i
// is point i % P, trial i / P (P points), so raising the trials keeps every earlier mission's
// index and id. Its id is "<sweep id>-<i, 3 digits>", with the labels sweep, sweep_point,
// sweep_trial, sweep_index (and sweep_icp_reference when set), so a server can list the
// sweep and `sweep report` can group it without the file.
#ifndef UAVRECON_CLIENT_SWEEP_SPEC_H_
#define UAVRECON_CLIENT_SWEEP_SPEC_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

struct SweepMission {
  int index = 0;
  std::string mission_id;
  std::string point;
  int trial = 0;
  uavrecon::v1::MissionSpec spec;  // complete and valid; seed = first_seed + trial
  std::map<std::string, std::string> labels;
  std::vector<std::string> settings;  // "path=value" for each field the point sets
};

struct Sweep {
  std::string id;
  std::string description;
  std::filesystem::path spec_base_dir;  // relative files in the specs resolve against this
  std::vector<std::string> points;      // point names in order
  std::string icp_reference;            // a point name, or empty
  int trials = 1;
  std::vector<SweepMission> missions;
};

struct SweepLoadOptions {
  std::string sweep_id;           // empty: the file's "name"
  bool files_are_remote = false;  // the missions run on a server: do not check their files here
  int trials = 0;                 // > 0: this many trials instead of the file's (a quick first pass)
};

// Reads, expands and validates the sweep at `path`. INVALID_ARGUMENT naming the file and the
// field (`cases[2].set: 'planner.voxel_resolutin_m' is not a spec field`) for any mistake,
// including a spec a point makes invalid (with the point's name); NOT_FOUND for a missing file.
absl::StatusOr<Sweep> LoadSweep(const std::string& path, const SweepLoadOptions& options = {});

// A sweep id must be 1-55 characters of a-z, 0-9 and '-', not starting with '-', so that
// "<id>-<index>" is a valid mission id.
absl::Status ValidateSweepId(const std::string& id);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_SWEEP_SPEC_H_
