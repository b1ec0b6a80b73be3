#include "client/sweep_spec.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/spec_loading.h"
#include "nlohmann/json.hpp"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"
#include "sim/spec/validate.h"

namespace uavrecon::client {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using Json = nlohmann::ordered_json;

// One field a point sets.
struct Setting {
  std::string path;
  Json value;
};

struct Point {
  std::string name;
  std::vector<Setting> settings;
};

// The node at a dotted `path` in `root`, or nullptr when a part is missing (const or not).
template <typename JsonT>
JsonT* Find(JsonT& root, const std::string& path) {
  JsonT* node = &root;
  for (absl::string_view part : absl::StrSplit(path, '.')) {
    if (!node->is_object()) return nullptr;
    auto it = node->find(std::string(part));
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

// "planner.voxel_resolution_m=0.4" -> the label-friendly "voxel_resolution_m=0.4".
std::string ShortSetting(const Setting& setting) {
  const size_t dot = setting.path.rfind('.');
  const std::string field = dot == std::string::npos ? setting.path : setting.path.substr(dot + 1);
  return absl::StrCat(field, "=", setting.value.is_string() ? setting.value.get<std::string>() : setting.value.dump());
}

class SweepReader {
 public:
  SweepReader(std::string file, Json defaults) : file_(std::move(file)), defaults_(std::move(defaults)) {}

  absl::Status Error(const std::string& field, const std::string& what) const {
    return absl::InvalidArgumentError(absl::StrCat(file_, ": ", field, ": ", what));
  }

  // Checks one `set` object or grid key against the spec's fields.
  absl::Status CheckPath(const std::string& field, const std::string& path) const {
    if (path.empty() || Find(defaults_, path) == nullptr) {
      return Error(field, absl::StrCat("'", path, "' is not a spec field (`uavrecon spec default` prints them all)"));
    }
    return absl::OkStatus();
  }

  absl::StatusOr<std::vector<Point>> Points(const Json& root) const {
    std::vector<Point> cases;
    if (auto it = root.find("cases"); it != root.end()) {
      if (!it->is_array() || it->empty()) return Error("cases", "must be a non-empty array of {name, set}");
      for (size_t i = 0; i < it->size(); ++i) {
        const Json& item = (*it)[i];
        const std::string field = absl::StrCat("cases[", i, "]");
        if (!item.is_object()) return Error(field, "must be an object {\"name\": ..., \"set\": {...}}");
        for (const auto& [key, value] : item.items()) {
          if (key != "name" && key != "set") return Error(field, absl::StrCat("unknown field '", key, "' (name, set)"));
        }
        auto name = item.find("name");
        if (name == item.end() || !name->is_string() || name->get<std::string>().empty()) {
          return Error(absl::StrCat(field, ".name"), "a non-empty string is required");
        }
        Point point{name->get<std::string>(), {}};
        for (const Point& earlier : cases) {
          if (earlier.name == point.name) return Error(absl::StrCat(field, ".name"), absl::StrCat("'", point.name, "' is used twice"));
        }
        if (auto set = item.find("set"); set != item.end()) {
          if (!set->is_object()) return Error(absl::StrCat(field, ".set"), "must be an object of field path -> value");
          for (const auto& [path, value] : set->items()) {
            if (absl::Status s = CheckPath(absl::StrCat(field, ".set"), path); !s.ok()) return s;
            point.settings.push_back({path, value});
          }
        }
        cases.push_back(std::move(point));
      }
    } else {
      cases.push_back({"", {}});
    }
    std::vector<std::pair<std::string, std::vector<Json>>> grid;
    if (auto it = root.find("grid"); it != root.end()) {
      if (!it->is_object() || it->empty()) return Error("grid", "must be a non-empty object of field path -> [values]");
      for (const auto& [path, values] : it->items()) {
        if (absl::Status s = CheckPath("grid", path); !s.ok()) return s;
        if (!values.is_array() || values.empty()) {
          return Error(absl::StrCat("grid.", path), "must be a non-empty array of values");
        }
        grid.emplace_back(path, std::vector<Json>(values.begin(), values.end()));
      }
    }
    std::vector<Point> points;
    for (const Point& base : cases) {
      std::vector<Point> combos = {base};
      for (const auto& [path, values] : grid) {
        std::vector<Point> next;
        for (const Point& combo : combos) {
          for (const Json& value : values) {
            Point point = combo;
            point.settings.push_back({path, value});
            point.name = point.name.empty() ? ShortSetting(point.settings.back())
                                            : absl::StrCat(point.name, ",", ShortSetting(point.settings.back()));
            next.push_back(std::move(point));
          }
        }
        combos = std::move(next);
      }
      for (Point& point : combos) {
        if (point.name.empty()) point.name = "base";
        points.push_back(std::move(point));
      }
    }
    return points;
  }

 private:
  std::string file_;
  Json defaults_;
};

// The base spec as JSON over the defaults, and the folder its relative files resolve against.
absl::StatusOr<std::pair<Json, fs::path>> BaseSpec(const Json& root, const fs::path& sweep_dir, const std::string& file) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  fs::path base_dir = sweep_dir;
  if (auto it = root.find("base_spec"); it != root.end()) {
    if (it->is_string() && it->get<std::string>() != "default") {
      const fs::path path = sweep_dir / it->get<std::string>();
      absl::StatusOr<v1::MissionSpec> loaded = spec::LoadMissionSpecFile(path.string());
      if (!loaded.ok()) {
        return absl::Status(loaded.status().code(), absl::StrCat(file, ": base_spec: ", loaded.status().message()));
      }
      spec = *loaded;
      base_dir = path.parent_path();
    } else if (it->is_object()) {
      absl::StatusOr<v1::MissionSpec> parsed = spec::MissionSpecFromJson(it->dump());
      if (!parsed.ok()) return absl::InvalidArgumentError(absl::StrCat(file, ": base_spec: ", parsed.status().message()));
      spec = *parsed;
    } else if (!it->is_string()) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": base_spec: must be \"default\", a spec file name or an object of spec fields"));
    }
  }
  absl::StatusOr<std::string> printed = spec::MissionSpecToJson(spec);
  if (!printed.ok()) return absl::InternalError(absl::StrCat(file, ": base_spec: ", printed.status().message()));
  return std::make_pair(Json::parse(*printed), base_dir);
}

}  // namespace

absl::Status ValidateSweepId(const std::string& id) {
  bool ok = !id.empty() && id.size() <= 55 && id.front() != '-';
  for (char c : id) ok = ok && (absl::ascii_islower(c) || absl::ascii_isdigit(c) || c == '-');
  if (ok) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("sweep id '", id.substr(0, 80), "' must be 1-55 characters of a-z, 0-9 and '-', not starting with '-'"));
}

absl::StatusOr<Sweep> LoadSweep(const std::string& path, const SweepLoadOptions& options) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read sweep file ", path));
  std::stringstream text;
  text << in.rdbuf();
  const Json root = Json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return absl::InvalidArgumentError(absl::StrCat(path, ": not valid JSON"));
  if (!root.is_object()) return absl::InvalidArgumentError(absl::StrCat(path, ": the top level must be an object"));
  for (const auto& [key, value] : root.items()) {
    static const char* kKnown[] = {"name", "description", "base_spec", "trials", "first_seed", "cases", "grid",
                                   "icp_reference"};
    if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown)) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ": unknown field '", key, "' (name, description, base_spec, trials, first_seed, cases, grid, icp_reference)"));
    }
  }
  Sweep sweep;
  auto name = root.find("name");
  if (name == root.end() || !name->is_string()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": name: a string is required (the default sweep id)"));
  }
  sweep.id = options.sweep_id.empty() ? name->get<std::string>() : options.sweep_id;
  if (absl::Status s = ValidateSweepId(sweep.id); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", s.message()));
  }
  if (auto it = root.find("description"); it != root.end()) {
    if (!it->is_string()) return absl::InvalidArgumentError(absl::StrCat(path, ": description: must be a string"));
    sweep.description = it->get<std::string>();
  }
  auto trials = root.find("trials");
  if (trials != root.end()) {
    if (!trials->is_number_integer() || trials->get<int64_t>() < 1 || trials->get<int64_t>() > 100) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": trials: ", trials->dump(), " is not an integer in [1, 100]"));
    }
    sweep.trials = trials->get<int>();
  }
  if (options.trials > 0) sweep.trials = std::min(options.trials, 100);
  uint64_t first_seed = 1;
  if (auto it = root.find("first_seed"); it != root.end()) {
    if (!it->is_number_unsigned()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": first_seed: ", it->dump(), " is not a non-negative integer"));
    }
    first_seed = it->get<uint64_t>();
  }

  const fs::path sweep_dir = fs::path(path).parent_path();
  absl::StatusOr<std::pair<Json, fs::path>> base = BaseSpec(root, sweep_dir, path);
  if (!base.ok()) return base.status();
  sweep.spec_base_dir = base->second;
  SweepReader reader(path, base->first);
  absl::StatusOr<std::vector<Point>> points = reader.Points(root);
  if (!points.ok()) return points.status();
  if (points->size() * sweep.trials > 1000) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", points->size(), " points x ", sweep.trials,
                                                   " trials is more than 1000 missions"));
  }
  for (const Point& point : *points) sweep.points.push_back(point.name);
  if (auto it = root.find("icp_reference"); it != root.end()) {
    if (!it->is_string() || std::find(sweep.points.begin(), sweep.points.end(), it->get<std::string>()) == sweep.points.end()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": icp_reference: ", it->dump(), " is not one of the points (",
                                                     absl::StrJoin(sweep.points, ", "), ")"));
    }
    sweep.icp_reference = it->get<std::string>();
  }

  spec::ValidationOptions validation = CliValidationOptions((sweep.spec_base_dir / "sweep").string());
  if (options.files_are_remote) {
    validation.check_files = false;
    validation.inspect_mesh = nullptr;
  }
  // The specs of every point first (each checked once), then the missions trial-major.
  std::vector<v1::MissionSpec> point_specs;
  std::vector<std::vector<std::string>> point_settings;
  for (const Point& point : *points) {
    Json spec_json = base->first;
    std::vector<std::string> settings;
    for (const Setting& setting : point.settings) {
      *Find(spec_json, setting.path) = setting.value;
      settings.push_back(absl::StrCat(setting.path, "=", setting.value.dump()));
    }
    absl::StatusOr<v1::MissionSpec> spec = spec::MissionSpecFromJson(spec_json.dump());
    if (!spec.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": point '", point.name, "': ", spec.status().message()));
    }
    const std::vector<spec::SpecProblem> problems = spec::FindSpecProblems(*spec, validation);
    if (!problems.empty()) {
      std::string message = absl::StrCat(path, ": point '", point.name, "' makes an invalid spec:");
      for (const spec::SpecProblem& problem : problems) absl::StrAppend(&message, "\n  ", problem.message);
      return absl::InvalidArgumentError(message);
    }
    point_specs.push_back(*std::move(spec));
    point_settings.push_back(std::move(settings));
  }
  for (int trial = 0; trial < sweep.trials; ++trial) {
    for (size_t p = 0; p < points->size(); ++p) {
      const std::string& point = (*points)[p].name;
      SweepMission mission;
      mission.index = static_cast<int>(sweep.missions.size());
      mission.mission_id = absl::StrFormat("%s-%03d", sweep.id, mission.index);
      mission.point = point;
      mission.trial = trial;
      mission.spec = point_specs[p];
      mission.spec.set_seed(first_seed + static_cast<uint64_t>(trial));
      mission.spec.set_display_name(absl::StrCat(sweep.id, " ", point, " trial ", trial));
      mission.settings = point_settings[p];
      mission.labels = {{"sweep", sweep.id},
                        {"sweep_point", point},
                        {"sweep_trial", absl::StrCat(trial)},
                        {"sweep_index", absl::StrCat(mission.index)}};
      if (!sweep.icp_reference.empty()) mission.labels["sweep_icp_reference"] = sweep.icp_reference;
      sweep.missions.push_back(std::move(mission));
    }
  }
  return sweep;
}

}  // namespace uavrecon::client
