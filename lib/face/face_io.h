#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "face/face.h"

namespace faceanim::face {

/// The largest rig file (rig.toml) faceanim reads: 32 MiB, about a hundred times the
/// bundled one (290 KB for 3,992 skin vertices).
inline constexpr std::size_t kMaxRigBytes = std::size_t{32} << 20;
/// The largest OBJ geometry faceanim reads: 256 MiB, a few million vertices (the
/// bundled face.obj is 0.94 MiB).
inline constexpr std::size_t kMaxObjBytes = std::size_t{256} << 20;

/// The bundled default face: core::dataDir()/"face" (rig.toml and face.obj, made by
/// tools/facegen).
std::filesystem::path defaultFacePath();

/// Loads a face: `path` is a rig file (rig.toml, which names its OBJ geometry), a
/// folder holding rig.toml, or a folder holding Waters' classic faceline.dat (then
/// loadWatersFace). Every key, value, index and pairing is checked (docs/face.md,
/// "The face format"); all problems found are thrown together as core::InputError diagnostics in
/// "file:line:column: error: ..." form. The rig is checked before its geometry is read:
/// a TOML syntax error, a missing `geometry` or one naming a folder or a device is one
/// located error. A file over kMaxRigBytes or kMaxObjBytes is a located "file is too
/// large" error; a file that cannot be read, or a --face path that is a FIFO or a
/// device, is core::IoError.
Face loadFace(const std::filesystem::path& path);

/// Checks a rig file's text and its geometry's OBJ text; used by loadFace and by the
/// tests on in-memory snippets. `rigName` and `objName` are the names used in messages.
Face parseFace(std::string_view rigText, const std::string& rigName, std::string_view objText,
               const std::string& objName);

/// The rig file text of `face` (format in data/face/README.md), naming `geometryFile`.
std::string rigText(const Face& face, const std::string& geometryFile);
/// The OBJ text of `face`: objects skin, upper_teeth, lower_teeth, eyeball.
std::string objText(const Face& face);

/// Writes `folder`/rig.toml and `folder`/face.obj (each to a temporary name, then
/// renamed). Throws core::IoError.
void writeFace(const Face& face, const std::filesystem::path& folder);

}  // namespace faceanim::face
