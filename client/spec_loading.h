// Spec loading shared by the CLI's commands: load a JSON file (or "-"), validate it with the
// mesh inspector of sim/world, and report every problem in one status.
#ifndef UAVRECON_CLIENT_SPEC_LOADING_H_
#define UAVRECON_CLIENT_SPEC_LOADING_H_

#include <filesystem>
#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "sim/spec/validate.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

// Folder that relative paths in the spec file at `path` resolve against ("" for stdin).
std::filesystem::path SpecBaseDir(const std::string& path);

// Validation options for a spec file at `path`: its folder as base, meshes parsed.
spec::ValidationOptions CliValidationOptions(const std::string& path);

// The filled, valid spec, or INVALID_ARGUMENT / NOT_FOUND with every problem, one per line,
// followed by a count line.
absl::StatusOr<uavrecon::v1::MissionSpec> LoadAndValidateSpec(const std::string& path);
// The same with the spec's relative files resolved against `base_dir` (when not empty) instead
// of the spec file's folder: a result folder's copied spec names them as its first run did.
absl::StatusOr<uavrecon::v1::MissionSpec> LoadAndValidateSpec(const std::string& path,
                                                              const std::filesystem::path& base_dir);

// Command-line overrides shared by the commands that fly a spec.
struct SpecOverrides {
  std::string planner;          // helix, double-helix, nbv, nbv-plus, coverage, known-model; empty keeps the spec's
  int64_t seed = -1;            // negative keeps the spec's
  double max_sim_time_s = -1;   // non-positive keeps the spec's
  // The spec runs on a server: files it names are the server's (or uploads), so they are not
  // checked here; the server checks them.
  bool files_are_remote = false;
};

// LoadAndValidateSpec with the overrides applied before validation. INVALID_ARGUMENT naming
// the accepted values for an unknown --planner.
absl::StatusOr<uavrecon::v1::MissionSpec> LoadSpecWithOverrides(const std::string& path,
                                                                 const SpecOverrides& overrides);

// Prints spec::FindSpecWarnings of `spec` (read from `path`), one "warning: ..." line each, to
// `out`; returns how many.
int PrintSpecWarnings(const uavrecon::v1::MissionSpec& spec, const std::string& path, std::ostream& out);

// Writes `spec` as spec.json's JSON (spec::MissionSpecToJson) to `path`, atomically: the
// copy of the spec a result folder keeps. INTERNAL when it cannot be printed or written.
absl::Status WriteSpecJson(const std::filesystem::path& path, const uavrecon::v1::MissionSpec& spec);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_SPEC_LOADING_H_
