#include "client/mesh_command.h"

#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "sim/world/revolved_mesh.h"

namespace uavrecon::client {
namespace {

struct RevolveArgs {
  std::string out;
  std::string profile;
  int segments = 96;
};

// "r,z r,z ..." into points; INVALID_ARGUMENT naming the token that does not parse.
absl::StatusOr<std::vector<world::ProfilePoint>> ParseProfile(const std::string& text) {
  std::vector<world::ProfilePoint> profile;
  for (const absl::string_view token : absl::StrSplit(text, ' ', absl::SkipEmpty())) {
    const std::vector<absl::string_view> parts = absl::StrSplit(token, ',');
    world::ProfilePoint p;
    if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &p.radius_m) || !absl::SimpleAtod(parts[1], &p.z_m)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--profile: \"", token, "\" is not a point \"radius_m,z_m\""));
    }
    profile.push_back(p);
  }
  return profile;
}

int Revolve(const RevolveArgs& args) {
  std::vector<world::ProfilePoint> profile = world::OverhangNarrowTopProfile();
  if (!args.profile.empty()) {
    auto parsed = ParseProfile(args.profile);
    if (!parsed.ok()) {
      std::cerr << parsed.status().message() << "\n";
      return kExitBadInput;
    }
    profile = std::move(*parsed);
  }
  auto mesh = world::RevolveProfile(profile, args.segments);
  if (!mesh.ok()) {
    std::cerr << "--profile: " << mesh.status().message() << "\n";
    return kExitBadInput;
  }
  if (absl::Status written = world::WriteObjFile(*mesh, args.out); !written.ok()) {
    std::cerr << written.message() << "\n";
    return kExitError;
  }
  std::cerr << "wrote " << args.out << ": " << mesh->vertices.size() << " vertices, " << mesh->triangles.size()
            << " triangles, " << mesh->SurfaceArea_m2() << " m^2\n";
  return kExitOk;
}

}  // namespace

void AddMeshCommand(CLI::App& app, int* exit_code) {
  CLI::App* mesh = app.add_subcommand("mesh", "Make test objects as mesh files");
  mesh->require_subcommand(1);
  auto args = std::make_shared<RevolveArgs>();
  CLI::App* revolve = mesh->add_subcommand(
      "revolve", "Write a profile revolved about z as an OBJ file without normals or UVs (default: the "
                 "3.4 m overhang with a narrow top)");
  revolve->add_option("--out", args->out, "OBJ file to write")->required();
  revolve->add_option("--profile", args->profile, "Points \"radius_m,z_m\" separated by spaces, z increasing");
  revolve->add_option("--segments", args->segments, "Steps around the axis")->check(CLI::Range(3, 4096))
      ->capture_default_str();
  revolve->callback([exit_code, args] { *exit_code = Revolve(*args); });
}

}  // namespace uavrecon::client
