#pragma once
// Whole-file reads and atomic writes, with errors that name the path and the reason.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace faceanim::core {

/// The whole of a file. core::IoError "cannot read PATH: REASON" when it cannot be
/// opened or read; REASON is "no such file", "it is a directory" or the system's words.
std::string readFile(const std::filesystem::path& path);

/// At most `maxBytes` + 1 bytes of a file, so that a caller can tell a file that is too
/// large without reading all of an endless pipe or device. Errors as readFile.
std::string readFile(const std::filesystem::path& path, std::size_t maxBytes);

/// The whole of a data file (a scene, a database, a rig, an OBJ), read once. Only a
/// regular file is read, so that /dev/zero or a pipe nobody writes to can neither
/// exhaust memory nor hang: a directory is core::IoError "cannot read PATH: it is a
/// directory", a FIFO, device or socket "cannot read PATH: it is a character device (a
/// data file must be a regular file)" and so on, the FIFO never opened for reading in a
/// way that waits. A file of more than `maxBytes` is core::InputError
/// "PATH:1:1: error: file is too large: N bytes; faceanim reads at most M bytes (LIMIT)
/// of WHAT" (`what`: "a scene file", ...), found from its size before it is read.
std::string readDataFile(const std::filesystem::path& path, std::size_t maxBytes, std::string_view what);

/// A size as the limits are documented: "1 MiB", "256 MiB", "512 KiB" or "1000 bytes".
std::string sizeText(std::size_t bytes);

/// ".NAME.PID-RANDOM.tmp" in the folder of `path`: the temporary writeFileAtomically
/// writes. The pid and 64 random bits make it unique per call, across runs on this host
/// and on others that share the folder.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

/// Writes `bytes` to `path` so that `path` is only ever absent, the old file or the
/// whole new one: to a new temporaryPathFor(path), created with O_CREAT|O_EXCL|O_NOFOLLOW
/// (never through a symlink, never over another file) and locked (flock, exclusive) while
/// it is written, every write, the close and the size on disk checked, then renamed over
/// `path`. On failure the temporary is removed and core::IoError "cannot write PATH:
/// REASON" (or "cannot rename ...") is thrown.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// The same for a writer that needs a file name (libsndfile): `write` writes the file it
/// is given (created empty and locked as above) and throws when it cannot; then it is
/// renamed over `path`. The file is removed when `write` throws or the rename fails.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write);

/// Removes the temporary file `path` if it is stale: a regular file (not a symlink) that
/// no live writer holds locked, i.e. left by a run that died. True when it was removed.
/// Never throws; a file it cannot open or lock is left alone.
bool removeStaleTemporary(const std::filesystem::path& path) noexcept;

/// For tests: simulates a disk with `bytes` free for writeFileAtomically(path, bytes)'s
/// writes (a write past them fails with ENOSPC, as on a full disk); std::nullopt ends it.
void simulateFreeSpaceForTesting(std::optional<std::size_t> bytes);

}  // namespace faceanim::core
