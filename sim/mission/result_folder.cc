#include "sim/mission/result_folder.h"

#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"
#include "proto/artifact_kinds.h"
#include "sim/spec/json.h"

namespace uavrecon::mission {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
namespace {

absl::StatusOr<std::string> ReadWholeFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read ", path.string()));
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

}  // namespace

// Both from the one table next to the proto, which the server's store uses too.
std::string ResultFileName(v1::ArtifactKind kind) { return proto::ArtifactFileName(kind); }

std::vector<v1::ArtifactKind> ResultFileKinds() {
  std::vector<v1::ArtifactKind> kinds;
  for (const proto::ArtifactFile& file : proto::ArtifactFiles()) kinds.push_back(file.kind);
  return kinds;
}

absl::StatusOr<ResultFolder> ReadResultFolder(const fs::path& dir) {
  if (!fs::is_directory(dir)) return absl::NotFoundError(absl::StrCat("result folder ", dir.string(), " does not exist"));
  ResultFolder folder;
  if (fs::exists(dir / "spec.json")) {
    absl::StatusOr<v1::MissionSpec> spec = spec::LoadMissionSpecFile((dir / "spec.json").string());
    if (!spec.ok()) return spec.status();
    folder.spec = *std::move(spec);
  }
  if (const fs::path path = dir / "labels.json"; fs::exists(path)) {
    absl::StatusOr<std::string> text = ReadWholeFile(path);
    if (!text.ok()) return text.status();
    const nlohmann::json labels = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (!labels.is_object()) return absl::InvalidArgumentError(absl::StrCat(path.string(), ": not a JSON object of labels"));
    for (const auto& [key, value] : labels.items()) {
      if (!value.is_string()) {
        return absl::InvalidArgumentError(absl::StrCat(path.string(), ": label '", key, "' is not a string"));
      }
      folder.labels[key] = value.get<std::string>();
    }
  }
  for (v1::ArtifactKind kind : ResultFileKinds()) {
    const fs::path path = dir / ResultFileName(kind);
    if (!fs::exists(path)) {
      if (kind == v1::CLOUD_PLY || kind == v1::SUMMARY_JSON) {
        return absl::NotFoundError(absl::StrCat("result folder ", dir.string(), " has no ", path.filename().string()));
      }
      continue;
    }
    absl::StatusOr<std::string> bytes = ReadWholeFile(path);
    if (!bytes.ok()) return bytes.status();
    folder.files.emplace_back(kind, *std::move(bytes));
  }
  return folder;
}

std::string MissionIdForResultFolder(const fs::path& dir) {
  std::string name = fs::path(dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(dir).lexically_normal().parent_path().filename().string();
  std::string id;
  for (char c : name) {
    const char lower = absl::ascii_tolower(static_cast<unsigned char>(c));
    const bool keep = absl::ascii_isdigit(lower) || (lower >= 'a' && lower <= 'z');
    if (keep) id += lower;
    else if (!id.empty() && id.back() != '-') id += '-';
  }
  while (!id.empty() && id.back() == '-') id.pop_back();
  if (id.size() > 63) id.resize(63);
  return id.empty() ? "imported" : id;
}

std::string LabelsJsonBytes(const std::map<std::string, std::string>& labels) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [key, value] : labels) object[key] = value;
  return object.dump(1) + "\n";
}

}  // namespace uavrecon::mission
