#pragma once
// What `say`, `sheet` and `pose` share: loading the face and the two databases
// checked against it, the scene, and file fingerprints for --resume.

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/paths.h"
#include "core/utf8.h"
#include "face/face.h"
#include "face/face_io.h"
#include "render/scene.h"
#include "text/turkish.h"

namespace faceanim::app {

/// The face with its rig limits and the letter and expression databases, all checked
/// against the face's muscles.
struct SpeechInputs {
  face::Face face;
  anim::RigLimits rig;
  std::filesystem::path lettersPath;
  std::filesystem::path expressionsPath;
  anim::LetterDatabase letters;
  anim::ExpressionDatabase expressions;
  std::string faceFingerprint;
};

/// FNV-1a (64 bit) of bytes, as 16 hex digits.
inline std::string fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

/// FNV-1a of a data file's contents ("unreadable" when it cannot be read: the run then
/// fails on the real read with a proper message). Only for the data files, which the
/// run has already read as regular files within their limits (the largest is
/// face::kMaxObjBytes); the input text may be a pipe and is fingerprinted from the bytes
/// read once.
inline std::string fileFingerprint(const std::filesystem::path& path) {
  try {
    return fnv1a(core::readDataFile(path, face::kMaxObjBytes, "a data file"));
  } catch (const core::Error&) {
    return "unreadable";
  }
}

/// `path`, or the bundled expression database when it is empty.
inline std::filesystem::path expressionsPathOr(const std::string& path) {
  return path.empty() ? anim::ExpressionDatabase::defaultPath() : std::filesystem::path(path);
}

/// The muscles' clamps and the jaw's range of a face, for the databases.
inline anim::RigLimits rigLimitsOf(const face::Face& face) {
  anim::RigLimits rig;
  for (const face::Muscle& m : face.muscles) rig.muscles.push_back({m.name, m.clampMin, m.clampMax});
  rig.maxJawDeg = face.jaw.maxOpenDeg;
  return rig;
}

/// Loads the face (default when `facePath` is empty), the letter database and the
/// expression database (defaults when empty), checking every muscle name of the
/// databases against the face. `expressions`: the database already read from
/// `expressionsPath` (say reads it first, for the text's tags); without it, it is read
/// here after the face and the letters.
inline SpeechInputs loadSpeechInputs(const std::string& facePath, const std::string& lettersPath,
                                     const std::string& expressionsPath,
                                     std::optional<anim::ExpressionDatabase> expressions = std::nullopt) {
  SpeechInputs in;
  in.face = face::loadFace(facePath.empty() ? face::defaultFacePath() : std::filesystem::path(facePath));
  in.rig = rigLimitsOf(in.face);
  in.lettersPath = lettersPath.empty() ? anim::defaultLettersPath() : std::filesystem::path(lettersPath);
  in.expressionsPath = expressionsPathOr(expressionsPath);
  in.letters = anim::LetterDatabase::load(in.lettersPath, in.rig);
  in.expressions = expressions ? std::move(*expressions) : anim::ExpressionDatabase::load(in.expressionsPath);
  core::Diagnostics diags;
  in.expressions.validateMuscles(in.face.muscleNames(), diags);
  if (diags.hasErrors()) throw core::InputError(std::move(diags));
  std::string geometry;
  geometry.append(reinterpret_cast<const char*>(in.face.skin.positions.data()),
                  in.face.skin.positions.size() * sizeof(glm::vec3));
  in.faceFingerprint = fnv1a(face::rigText(in.face, "face.obj") + geometry);
  return in;
}

/// The mouth shape of a letter given on the command line (`pose --letter L`): one
/// Turkish letter in either case (I is the capital of ı, İ of i), or a shape name of the
/// database ("closed", "rest", ...). core::InputError otherwise, and for ğ, which has no
/// shape of its own.
inline const anim::MouthShape& letterShapeFor(const anim::LetterDatabase& letters, const std::string& arg,
                                              std::string_view option = "--letter") {
  if (const int s = letters.findShape(arg); s >= 0) return letters.shape(s);
  const std::u32string cps = core::decodeLossy(arg);
  if (cps.size() == 1) {
    if (const anim::LetterEntry* e = letters.letter(text::turkishLower(cps[0]))) {
      if (e->shape < 0) {
        throw core::InputError(fmt::format(
            "{}: error: \"{}\" has no mouth shape of its own (it lengthens the vowel before it)", option, arg));
      }
      return letters.shape(e->shape);
    }
  }
  throw core::InputError(fmt::format(
      "{}: error: \"{}\" is neither a Turkish letter nor a shape of {}", option, arg, letters.source()));
}

/// The scene file `path`, or scenes/<fallback>.toml when `path` is empty, or the
/// default scene (scenes/portrait.toml, render::defaultScene()) when that file does not
/// exist either.
inline render::Scene loadSceneOrDefault(const std::string& path, const std::string& fallback) {
  if (!path.empty()) return render::loadScene(path);
  const std::filesystem::path p = core::scenesDir() / (fallback + ".toml");
  std::error_code ec;
  if (std::filesystem::exists(p, ec)) return render::loadScene(p);
  return render::defaultScene();
}

/// The scene `path` (or scenes/<fallback>.toml, loadSceneOrDefault) with the command
/// line's render options over it, as say and pose take them: --size (empty: the
/// scene's), --spp, --threads, --alpha and --preview.
inline render::Scene loadSceneWith(const std::string& path, const std::string& fallback,
                                   const std::string& size, std::optional<int> spp,
                                   std::optional<int> threads, bool alpha, bool preview) {
  render::Scene scene = loadSceneOrDefault(path, fallback);
  render::Overrides ov;
  if (!size.empty()) {
    const render::Size s = render::parseSize(size, "--size");
    ov.width = s.width;
    ov.height = s.height;
  }
  ov.spp = spp;
  ov.threads = threads;
  ov.transparentBackground = alpha;
  ov.preview = preview;
  render::applyOverrides(scene, ov);
  return scene;
}

}  // namespace faceanim::app
