#include "ratchet/durable_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace ratchet {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err, const std::string& after = "") {
  throw std::runtime_error("cannot write " + what + " '" + path + "': " + std::strerror(err) +
                           " (check that the directory exists and is writable and that the disk is not full)" +
                           after);
}

}  // namespace

void write_file_durably(const std::string& path, const std::string& bytes, const std::string& what) {
  const std::string tmp = path + ".tmp";
  const std::string kept = "; '" + path + "' is unchanged";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(what, tmp, errno, kept);
  auto give_up = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(what, tmp, err, kept);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) give_up(n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  // Without the fsync a power loss after the rename can leave an empty file
  // under the final name (delayed allocation).
  if (::fsync(fd) != 0 && errno != EINVAL) give_up(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(what, tmp, err, kept);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(what, path, err, kept);
  }
  // The rename itself is durable once the directory is: best effort, since
  // some file systems refuse fsync on directories and the new file is
  // complete either way.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void sync_stream(std::FILE* f, const std::string& path) {
  if (std::fflush(f) != 0) fail("to", path, errno);
  // EINVAL: a stream that cannot be synced (a pipe, /dev/null): nothing to make durable.
  if (::fsync(::fileno(f)) != 0 && errno != EINVAL) fail("to", path, errno);
}

}  // namespace ratchet
