// Which files a submitted spec may name, and where they are (issue 8: a client must never be
// able to make the server read an arbitrary file).
//
// A spec names files in scene.object.mesh.path, scene.texture.image_path,
// scene.ground.texture.image_path and eval.reference_cloud_path. Each non-empty path must be
// relative, without `..` components, and resolve (after following every symlink) to a
// regular file inside either the mission's upload folder (a plain name of a file uploaded
// with the spec) or the server's assets folder. Anything else is INVALID_ARGUMENT naming the
// field and the value. Resolution only inspects paths (lstat/readlink); no file is opened.
#ifndef UAVRECON_SERVER_ASSET_POLICY_H_
#define UAVRECON_SERVER_ASSET_POLICY_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::server {

class AssetPolicy {
 public:
  // `assets_dir` empty: only uploads and built-in shapes and textures.
  explicit AssetPolicy(std::filesystem::path assets_dir);

  // The spec with every file path replaced by the absolute, symlink-free path it may be read
  // from. `upload_dir` is the folder holding the mission's uploads (may not exist).
  absl::StatusOr<uavrecon::v1::MissionSpec> Resolve(const uavrecon::v1::MissionSpec& spec,
                                                    const std::filesystem::path& upload_dir) const;

  const std::filesystem::path& assets_dir() const { return assets_dir_; }

 private:
  absl::StatusOr<std::string> ResolveOne(const std::string& field, const std::string& value,
                                         const std::filesystem::path& upload_dir) const;
  std::filesystem::path assets_dir_;  // canonical, or empty
};

// Checks uploads: plain file names ([A-Za-z0-9._-], not starting with '.'), no duplicates, at
// most `max_total_bytes` in all. INVALID_ARGUMENT naming the upload.
absl::StatusOr<std::map<std::string, std::string>> CheckUploads(
    const google::protobuf::RepeatedPtrField<uavrecon::v1::AssetUpload>& uploads, int64_t max_total_bytes);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_ASSET_POLICY_H_
