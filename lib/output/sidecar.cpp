#include "output/sidecar.h"

#include <cmath>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {
namespace {

/// Rounds to a fixed number of decimals so the file reads well and does not depend on
/// the last bits of a float.
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

}  // namespace

nlohmann::json toJson(const anim::SpeechTrack& track, const Sidecar& s) {
  nlohmann::json doc;
  doc["version"] = kSidecarVersion;
  doc["fps"] = track.fps;
  doc["frame_count"] = track.frames.size();
  doc["duration_s"] = rounded(track.durationSec, 6);
  doc["settings"] = s.settings;
  if (!s.audio.is_null()) doc["audio"] = s.audio;
  const int count = static_cast<int>(track.frames.size());
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 1; i <= count; ++i) {
    const anim::SpeechFrame& f = track.frames[static_cast<size_t>(i - 1)];
    nlohmann::json j;
    j["index"] = i;
    j["file"] = frameFileName(i, count, extension(s.format));
    j["time_s"] = rounded(f.timeSec, 6);
    j["letter"] = f.letter;
    j["kind"] = f.kind;
    j["shape"] = f.shape;
    j["source"] = f.source;
    j["keyframe"] = f.keyframe;
    j["fraction"] = rounded(f.fraction, 4);
    nlohmann::json ex = nlohmann::json::object();
    for (const auto& [name, degree] : f.expressions) ex[name] = rounded(degree, 3);
    j["expressions"] = std::move(ex);
    j["jaw_deg"] = rounded(f.state.jawDeg, 3);
    // The face's life (anim/life.h): 0 and straight ahead with `say --still`.
    j["blink"] = rounded(f.blink, 3);
    j["gaze"] = {{"yaw_deg", rounded(f.state.gazeDeg.x, 3)}, {"pitch_deg", rounded(f.state.gazeDeg.y, 3)}};
    j["head"] = {{"yaw_deg", rounded(f.state.headDeg.x, 3)},
                 {"pitch_deg", rounded(f.state.headDeg.y, 3)},
                 {"roll_deg", rounded(f.state.headDeg.z, 3)}};
    j["tongue"] = {{"tip", rounded(f.state.tongue.tip, 3)}, {"back", rounded(f.state.tongue.back, 3)}};
    frames.push_back(std::move(j));
  }
  doc["frames"] = std::move(frames);
  return doc;
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc) {
  core::writeFileAtomically(path, doc.dump(1, '\t') + '\n');
}

void writeSidecar(const std::filesystem::path& path, const anim::SpeechTrack& track,
                  const Sidecar& sidecar) {
  writeJsonAtomically(path, toJson(track, sidecar));
}

std::optional<nlohmann::json> readJson(const std::filesystem::path& path) {
  std::string text;
  try {
    text = core::readFile(path);
  } catch (const core::IoError&) {
    return std::nullopt;
  }
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return std::nullopt;
  return doc;
}

}  // namespace faceanim::output
