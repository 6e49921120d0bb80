#include "core/file_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <memory>
#include <system_error>

#include "core/error.h"

namespace faceanim::core {
namespace {

/// The reason for an errno, in the words faceanim's messages use for the common two.
std::string reasonOf(int error) {
  switch (error) {
    case ENOENT: return "no such file";
    case EISDIR: return "it is a directory";
    default: return std::strerror(error);
  }
}

[[noreturn]] void fail(std::string_view action, const std::filesystem::path& path, int error) {
  const std::string reason = reasonOf(error);
  throw IoError(fmt::format("cannot {} {}: {}", action, path.string(), reason), path, reason);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string readUpTo(const std::filesystem::path& path, std::size_t limit) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) fail("read", path, errno);
  std::string bytes;
  char chunk[65536];
  while (bytes.size() < limit) {
    const std::size_t want = std::min(sizeof chunk, limit - bytes.size());
    const std::size_t got = std::fread(chunk, 1, want, f.get());
    bytes.append(chunk, got);
    if (got < want) break;
  }
  if (std::ferror(f.get())) fail("read", path, errno);
  return bytes;
}

/// What a file that is not a regular one is, for "it is a character device".
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuseKind(const std::filesystem::path& path, mode_t mode) {
  const std::string reason = S_ISDIR(mode) ? "it is a directory"
                                           : fmt::format("it is {} (a data file must be a regular file)", kindOf(mode));
  throw IoError(fmt::format("cannot read {}: {}", path.string(), reason), path, reason);
}

[[noreturn]] void tooLarge(const std::filesystem::path& path, std::string_view size, std::size_t maxBytes,
                           std::string_view what) {
  throw InputError(SourceLoc{path.string(), 1, 1},
                   fmt::format("file is too large: {}; faceanim reads at most {} bytes ({}) of {}", size,
                               maxBytes, sizeText(maxBytes), what));
}

struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

void removeQuietly(const std::filesystem::path& p) {
  std::error_code ignored;
  std::filesystem::remove(p, ignored);
}

}  // namespace

std::string readFile(const std::filesystem::path& path) {
  return readUpTo(path, std::string().max_size());
}

std::string readFile(const std::filesystem::path& path, std::size_t maxBytes) {
  return readUpTo(path, maxBytes + 1);
}

std::string readDataFile(const std::filesystem::path& path, std::size_t maxBytes, std::string_view what) {
  // Look before opening: opening some devices has effects of its own.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail("read", path, errno);
  if (!S_ISREG(st.st_mode)) refuseKind(path, st.st_mode);
  // O_NONBLOCK: should the path have become a FIFO since, the open does not wait.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) fail("read", path, errno);
  const FdCloser closer{fd};
  if (::fstat(fd, &st) != 0) fail("read", path, errno);
  if (!S_ISREG(st.st_mode)) refuseKind(path, st.st_mode);
  if (static_cast<std::uintmax_t>(st.st_size) > maxBytes) {
    tooLarge(path, fmt::format("{} bytes", st.st_size), maxBytes, what);
  }
  // A file that grows while it is read stops one byte past the limit.
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[65536];
  while (bytes.size() <= maxBytes) {
    const std::size_t want = std::min(sizeof chunk, maxBytes + 1 - bytes.size());
    const ssize_t got = ::read(fd, chunk, want);
    if (got < 0) {
      if (errno == EINTR) continue;
      fail("read", path, errno);
    }
    if (got == 0) break;
    bytes.append(chunk, static_cast<std::size_t>(got));
  }
  if (bytes.size() > maxBytes) tooLarge(path, fmt::format("more than {} bytes", maxBytes), maxBytes, what);
  return bytes;
}

std::string sizeText(std::size_t bytes) {
  constexpr std::size_t kKiB = 1024, kMiB = kKiB * 1024;
  if (bytes >= kMiB && bytes % kMiB == 0) return fmt::format("{} MiB", bytes / kMiB);
  if (bytes >= kKiB && bytes % kKiB == 0) return fmt::format("{} KiB", bytes / kKiB);
  return fmt::format("{} bytes", bytes);
}

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
  return path.parent_path() /
         fmt::format(".{}.{}.tmp", path.filename().string(), static_cast<long>(::getpid()));
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  writeFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) fail("write", path, errno);
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    int error = written ? 0 : errno;
    if (std::fflush(f) != 0 && error == 0) error = errno;
    if (std::fclose(f) != 0 && error == 0) error = errno;
    if (!written && error == 0) error = EIO;
    if (error != 0) fail("write", path, error);
  });
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write,
                         const std::filesystem::path& temporary) {
  const std::filesystem::path tmp = temporary.empty() ? temporaryPathFor(path) : temporary;
  try {
    write(tmp);
  } catch (...) {
    removeQuietly(tmp);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    removeQuietly(tmp);
    throw IoError(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()),
                  path, ec.message());
  }
}

}  // namespace faceanim::core
