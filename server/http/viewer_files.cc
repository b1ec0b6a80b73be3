#include "server/http/viewer_files.h"

#include <system_error>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"

namespace uavrecon::server::http {
namespace fs = std::filesystem;
namespace {

const char* ContentTypeOf(absl::string_view name) {
  if (absl::EndsWith(name, ".html")) return "text/html; charset=utf-8";
  if (absl::EndsWith(name, ".js")) return "text/javascript; charset=utf-8";
  if (absl::EndsWith(name, ".css")) return "text/css; charset=utf-8";
  if (absl::EndsWith(name, ".png")) return "image/png";
  if (absl::EndsWith(name, ".svg")) return "image/svg+xml";
  return nullptr;
}

bool AllowedName(absl::string_view relative) {
  for (absl::string_view part : absl::StrSplit(relative, '/')) {
    if (part.empty() || part == "." || part == ".." || absl::StartsWith(part, ".")) return false;
  }
  const bool top_level = relative.find('/') == absl::string_view::npos;
  if (top_level) return absl::EndsWith(relative, ".html");
  const bool in_asset_folder =
      absl::StartsWith(relative, "css/") || absl::StartsWith(relative, "js/") || absl::StartsWith(relative, "vendor/");
  return in_asset_folder && !absl::EndsWith(relative, ".html");
}

}  // namespace

std::optional<ViewerFile> ResolveViewerFile(const fs::path& web_dir, absl::string_view url_path) {
  if (web_dir.empty() || !absl::StartsWith(url_path, "/")) return std::nullopt;
  if (url_path.find('\0') != absl::string_view::npos || url_path.find('\\') != absl::string_view::npos) {
    return std::nullopt;
  }
  absl::string_view relative = url_path.substr(1);
  if (relative.empty()) relative = "index.html";
  const char* content_type = ContentTypeOf(relative);
  if (content_type == nullptr || !AllowedName(relative)) return std::nullopt;
  std::error_code error;
  const fs::path root = fs::canonical(web_dir, error);
  if (error) return std::nullopt;
  const fs::path file = fs::canonical(root / std::string(relative), error);
  if (error || !fs::is_regular_file(file, error)) return std::nullopt;
  const std::string root_text = root.string() + "/";
  if (!absl::StartsWith(file.string(), root_text)) return std::nullopt;  // a link out of the folder
  return ViewerFile{file, content_type};
}

}  // namespace uavrecon::server::http
