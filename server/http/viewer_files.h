// Which files of the web folder the HTTP face serves: the viewer's pages and their assets,
// nothing else (not package.json, node_modules/, scripts/ or anything a deployment put
// beside them), and no name a client can bend out of the folder.
#ifndef UAVRECON_SERVER_HTTP_VIEWER_FILES_H_
#define UAVRECON_SERVER_HTTP_VIEWER_FILES_H_

#include <filesystem>
#include <optional>
#include <string>

#include "absl/strings/string_view.h"

namespace uavrecon::server::http {

struct ViewerFile {
  std::filesystem::path path;  // inside the web folder
  const char* content_type;    // "text/html; charset=utf-8", ...
};

// The file that answers GET `url_path` (already percent-decoded, as the HTTP library hands it
// over): "/" is index.html; otherwise an .html page at the top of `web_dir`, or a .js, .css,
// .png or .svg file under css/, js/ or vendor/. nullopt (a 404) for anything else: another
// folder or extension, "..", a NUL or a backslash in the path, a file that does not exist or
// is not a regular file, or one that resolves (through a link) outside `web_dir`.
std::optional<ViewerFile> ResolveViewerFile(const std::filesystem::path& web_dir, absl::string_view url_path);

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_VIEWER_FILES_H_
