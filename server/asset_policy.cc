#include "server/asset_policy.h"

#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace uavrecon::server {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
namespace {

bool IsInside(const fs::path& path, const fs::path& dir) {
  auto [dir_end, path_it] = std::mismatch(dir.begin(), dir.end(), path.begin(), path.end());
  return dir_end == dir.end() && path_it != path.end();
}

absl::Status Refuse(const std::string& field, const std::string& value, const std::string& why) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": '", value.substr(0, 200), "' ", why));
}

}  // namespace

AssetPolicy::AssetPolicy(fs::path assets_dir) {
  if (assets_dir.empty()) return;
  std::error_code error;
  assets_dir_ = fs::canonical(assets_dir, error);
  if (error) assets_dir_ = fs::absolute(assets_dir).lexically_normal();
}

absl::StatusOr<std::string> AssetPolicy::ResolveOne(const std::string& field, const std::string& value,
                                                    const fs::path& upload_dir) const {
  const fs::path requested(value);
  if (requested.is_absolute()) return Refuse(field, value, "is an absolute path; name a file in the assets folder or upload it");
  for (const fs::path& part : requested) {
    if (part == "..") return Refuse(field, value, "contains '..'; paths must stay inside the assets folder");
  }
  std::error_code error;
  // An uploaded file is named by its plain file name.
  if (requested.has_filename() && requested == requested.filename() && fs::is_directory(upload_dir, error)) {
    const fs::path candidate = fs::canonical(upload_dir / requested, error);
    if (!error) {
      const fs::path canonical_upload_dir = fs::canonical(upload_dir);
      if (IsInside(candidate, canonical_upload_dir) && fs::is_regular_file(candidate)) return candidate.string();
    }
  }
  if (assets_dir_.empty()) {
    return Refuse(field, value, "is not an uploaded file, and this server has no --assets-dir to read files from");
  }
  const fs::path lexical = assets_dir_ / requested;
  if (!fs::exists(fs::symlink_status(lexical, error))) {
    return Refuse(field, value, "does not exist in the server's assets folder");
  }
  const fs::path resolved = fs::canonical(lexical, error);
  if (error) return Refuse(field, value, absl::StrCat("cannot be resolved: ", error.message()));
  if (!IsInside(resolved, assets_dir_)) return Refuse(field, value, "leads out of the assets folder (symlink)");
  if (!fs::is_regular_file(resolved)) return Refuse(field, value, "is not a regular file");
  return resolved.string();
}

absl::StatusOr<v1::MissionSpec> AssetPolicy::Resolve(const v1::MissionSpec& spec, const fs::path& upload_dir) const {
  v1::MissionSpec resolved = spec;
  struct FileField {
    const char* name;
    std::string* value;
  };
  const FileField fields[] = {
      {"scene.object.mesh.path", resolved.mutable_scene()->mutable_object()->mutable_mesh()->mutable_path()},
      {"scene.texture.image_path", resolved.mutable_scene()->mutable_texture()->mutable_image_path()},
      {"scene.ground.texture.image_path",
       resolved.mutable_scene()->mutable_ground()->mutable_texture()->mutable_image_path()},
      {"eval.reference_cloud_path", resolved.mutable_eval()->mutable_reference_cloud_path()},
  };
  for (const FileField& field : fields) {
    if (field.value->empty()) continue;
    absl::StatusOr<std::string> path = ResolveOne(field.name, *field.value, upload_dir);
    if (!path.ok()) return path.status();
    *field.value = *path;
  }
  return resolved;
}

absl::StatusOr<std::map<std::string, std::string>> CheckUploads(
    const google::protobuf::RepeatedPtrField<v1::AssetUpload>& uploads, int64_t max_total_bytes) {
  std::map<std::string, std::string> files;
  int64_t total = 0;
  for (int i = 0; i < uploads.size(); ++i) {
    const std::string& name = uploads[i].name();
    bool plain = !name.empty() && name.size() <= 128 && name.front() != '.';
    for (char c : name) plain = plain && (absl::ascii_isalnum(c) || c == '.' || c == '_' || c == '-');
    if (!plain) {
      return absl::InvalidArgumentError(absl::StrCat("assets[", i, "].name '", name.substr(0, 80),
                                                     "' must be a plain file name of A-Z, a-z, 0-9, '.', '_', '-'"));
    }
    total += static_cast<int64_t>(uploads[i].content().size());
    if (total > max_total_bytes) {
      return absl::InvalidArgumentError(absl::StrCat("assets: uploads exceed the server's limit of ",
                                                     max_total_bytes, " bytes (at assets[", i, "] '", name, "')"));
    }
    if (!files.emplace(name, uploads[i].content()).second) {
      return absl::InvalidArgumentError(absl::StrCat("assets[", i, "].name '", name, "' is uploaded twice"));
    }
  }
  return files;
}

}  // namespace uavrecon::server
