#pragma once
// Whole-file reads and atomic writes, with errors that name the path and the reason.

#include <cstddef>
#include <filesystem>
#include <functional>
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

/// ".NAME.PID.tmp" in the folder of `path`: the temporary writeFileAtomically writes.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

/// Writes `bytes` to `path` so that `path` is only ever absent, the old file or the
/// whole new one: to temporaryPathFor(path), every write, the flush and the close
/// checked, then renamed over `path`. On failure the temporary is removed and
/// core::IoError "cannot write PATH: REASON" (or "cannot rename ...") is thrown.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// The same for a writer that needs a file name (libsndfile, OpenImageIO): `write`
/// writes the file it is given and throws when it cannot; then it is renamed over
/// `path`. The file is `temporary`, or temporaryPathFor(path) when that is empty; it is
/// removed when `write` throws or the rename fails.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write,
                         const std::filesystem::path& temporary = {});

}  // namespace faceanim::core
