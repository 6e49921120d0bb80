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
