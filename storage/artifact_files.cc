#include "storage/artifact_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace uavrecon::storage {
namespace fs = std::filesystem;
namespace {

absl::Status OsError(absl::string_view what, const fs::path& path) {
  return absl::InternalError(absl::StrCat("cannot ", what, " ", path.string(), ": ", std::strerror(errno)));
}

}  // namespace

absl::Status SyncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return OsError("open folder", dir);
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) return OsError("fsync folder", dir);
  return absl::OkStatus();
}

absl::Status WriteFileDurably(const fs::path& path, absl::string_view bytes) {
  const fs::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return OsError("create", temporary);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      absl::Status status = OsError("write", temporary);
      ::close(fd);
      return status;
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    absl::Status status = OsError("fsync", temporary);
    ::close(fd);
    return status;
  }
  if (::close(fd) != 0) return OsError("close", temporary);
  if (::rename(temporary.c_str(), path.c_str()) != 0) return OsError("rename to", path);
  return SyncDirectory(path.parent_path().empty() ? fs::path(".") : path.parent_path());
}

}  // namespace uavrecon::storage
