#include "core/file_io.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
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
