#include "core/file_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <system_error>
#include <utility>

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

/// An owned file descriptor.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  /// Closes it; the close's errno, or 0.
  int reset() {
    if (fd_ < 0) return 0;
    const int r = ::close(std::exchange(fd_, -1));
    return r == 0 ? 0 : errno;
  }

 private:
  int fd_ = -1;
};

std::uint64_t randomBits() {
  // One seed per process from the system's entropy, then a counter through splitmix64:
  // unique per call within the process, unpredictable across processes and hosts.
  static const std::uint64_t seed = [] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }();
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (counter.fetch_add(1) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Free bytes of the simulated disk (simulateFreeSpaceForTesting), or -1.
std::atomic<long long> gFreeSpace{-1};

/// True when `path` (not followed) is the file `st` describes.
bool sameFile(const std::filesystem::path& path, const struct stat& st) {
  struct stat now {};
  return ::lstat(path.c_str(), &now) == 0 && now.st_dev == st.st_dev && now.st_ino == st.st_ino;
}

/// Writes all of `bytes`; the errno of the first failure, or 0.
int writeAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    std::size_t want = bytes.size();
    const long long free = gFreeSpace.load();
    if (free >= 0) {
      if (free == 0) return ENOSPC;
      want = std::min(want, static_cast<std::size_t>(free));
    }
    const ssize_t n = ::write(fd, bytes.data(), want);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    if (free >= 0) gFreeSpace.fetch_sub(n);
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

/// A new temporary file beside `target`, locked while this lives: `fd` to write,
/// `lock` (a second descriptor of the same open file) keeps the lock after `fd` closes.
struct Temporary {
  std::filesystem::path path;
  Fd fd;
  Fd lock;
  std::filesystem::path target;

  /// Closes the writing descriptor: the close's errno (NFS reports write errors here), or 0.
  int closeWriter() { return fd.reset(); }

  void renameTo(const std::filesystem::path& to) {
    std::error_code ec;
    std::filesystem::rename(path, to, ec);
    if (ec) {
      removeQuietly(path);
      throw IoError(
          fmt::format("cannot rename {} to {}: {}", path.string(), to.string(), ec.message()), to,
          ec.message());
    }
  }
};

Temporary createTemporary(const std::filesystem::path& target) {
  for (int attempt = 0;; ++attempt) {
    Temporary t;
    t.target = target;
    t.path = temporaryPathFor(target);
    t.fd = Fd(::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666));
    if (!t.fd) {
      if (errno == EEXIST && attempt < 8) continue;
      fail("write", target, errno);
    }
    t.lock = Fd(::dup(t.fd.get()));
    if (!t.lock) {
      const int e = errno;
      removeQuietly(t.path);
      fail("write", target, e);
    }
    // The lock tells other runs (removeStaleTemporary) that this file is being written. Where
    // the file system has no locks the file is written all the same, only not protected.
    if (::flock(t.fd.get(), LOCK_EX) != 0 && errno != ENOLCK && errno != EOPNOTSUPP) {
      const int e = errno;
      removeQuietly(t.path);
      fail("write", target, e);
    }
    struct stat st {};
    // Removed as stale between our open and our lock: start again under a new name.
    if (::fstat(t.fd.get(), &st) == 0 && sameFile(t.path, st)) return t;
    if (attempt >= 8) fail("write", target, EIO);
  }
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
  return path.parent_path() / fmt::format(".{}.{}-{:016x}.tmp", path.filename().string(),
                                          static_cast<long>(::getpid()), randomBits());
}

void simulateFreeSpaceForTesting(std::optional<std::size_t> bytes) {
  gFreeSpace.store(bytes ? static_cast<long long>(*bytes) : -1);
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  Temporary tmp = createTemporary(path);
  int error = writeAll(tmp.fd.get(), bytes);
  if (error == 0) error = tmp.closeWriter();
  if (error == 0) {
    struct stat st {};
    if (::fstat(tmp.lock.get(), &st) != 0) {
      error = errno;
    } else if (static_cast<std::size_t>(st.st_size) != bytes.size()) {
      error = EIO;  // a short file that no call reported
    }
  }
  if (error != 0) {
    removeQuietly(tmp.path);
    fail("write", path, error);
  }
  tmp.renameTo(path);
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write) {
  Temporary tmp = createTemporary(path);
  const int error = tmp.closeWriter();
  if (error != 0) {
    removeQuietly(tmp.path);
    fail("write", path, error);
  }
  try {
    write(tmp.path);
  } catch (...) {
    removeQuietly(tmp.path);
    throw;
  }
  tmp.renameTo(path);
}

bool removeStaleTemporary(const std::filesystem::path& path) noexcept {
  // Read-write: NFS emulates flock with POSIX locks, whose exclusive kind needs it.
  Fd fd(::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (!fd) return false;
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0)
    return false;  // a live writer holds it (or no locks here)
  // Still the file we locked under that name? Then nobody writes it: remove it.
  if (!sameFile(path, st)) return false;
  return ::unlink(path.c_str()) == 0;
}

}  // namespace faceanim::core
