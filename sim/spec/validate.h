// Validation of a filled MissionSpec: every value and cross-field check, all problems at once.
//
// Each problem names its field path and the offending value, for example
// `planner.voxel_resolution_m must be > 0, got -0.4`. Cross-field checks include: the polar
// cylinder encloses the object with room for the vehicle, the camera rate divides the physics
// rate, the vehicle can hover, and files named by the spec exist (and, with an inspector, parse).
#ifndef UAVRECON_SIM_SPEC_VALIDATE_H_
#define UAVRECON_SIM_SPEC_VALIDATE_H_

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/spec/cost.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::spec {

struct SpecProblem {
  std::string field_path;  // e.g. "planner.voxel_resolution_m"
  std::string message;     // the whole sentence, starting with the field path
};

// What a mesh inspector learns from a mesh file, after the spec's scale and pose.
struct MeshFacts {
  double footprint_radius_m = 0.0;  // largest horizontal distance of a vertex from the z axis
  double top_z_m = 0.0;             // highest vertex
  double surface_area_m2 = 0.0;     // of all triangles, scaled (admission by cost, cost.h)
};

// Loads and measures a mesh file; returns INVALID_ARGUMENT/NOT_FOUND when it cannot.
using MeshInspector = std::function<absl::StatusOr<MeshFacts>(
    const std::filesystem::path& resolved_path, const uavrecon::v1::MeshSpec& mesh)>;

struct ValidationOptions {
  // Relative file paths in the spec resolve against this folder (empty: the working folder).
  std::filesystem::path base_dir;
  // Check that named files exist and are regular files.
  bool check_files = true;
  // When set, mesh files are also parsed and measured, and the enclosure check uses the
  // measured footprint. The world library provides one (sim/world).
  MeshInspector inspect_mesh;
  // Specs whose estimated cost exceeds these are refused (cost.h); a server sets its own.
  CostLimits cost_limits;
};

// Returns every problem of `spec`; empty when it is valid. Never crashes. Thread-safe.
std::vector<SpecProblem> FindSpecProblems(const uavrecon::v1::MissionSpec& spec,
                                          const ValidationOptions& options = {});

// OK, or INVALID_ARGUMENT whose message holds one problem per line.
absl::Status ValidateMissionSpec(const uavrecon::v1::MissionSpec& spec,
                                 const ValidationOptions& options = {});

// The rules of one section, for the module that consumes it: OK, or INVALID_ARGUMENT naming
// every problem of the section (one per line, with its field path and value). FindSpecProblems
// applies the same rules; a module may add only what needs its own internals (the vehicle's
// rotor allocation rank, the SLAM camera model). Thread-safe.
absl::Status ValidateVehicleSpec(const uavrecon::v1::VehicleSpec& vehicle);  // Hexarotor::Create
absl::Status ValidateCameraSpec(const uavrecon::v1::CameraSpec& camera);     // StereoRenderer::Create
absl::Status ValidateSlamSpec(const uavrecon::v1::SlamSpec& slam);           // StereoSlam::Create
absl::Status ValidateDenseSpec(const uavrecon::v1::DenseSpec& dense);        // DenseMapper::Create
absl::Status ValidatePlannerSpec(const uavrecon::v1::PlannerSpec& planner);  // CreatePlanner

// `path` resolved against `base_dir` when relative.
std::filesystem::path ResolveSpecPath(const std::filesystem::path& base_dir,
                                      const std::string& path);

// Horizontal radius of the smallest z-axis cylinder around the analytic object (0 for MESH,
// which needs its file). Used by validation and the planner's tests.
double AnalyticFootprintRadius_m(const uavrecon::v1::ObjectSpec& object);

}  // namespace uavrecon::spec

#endif  // UAVRECON_SIM_SPEC_VALIDATE_H_
