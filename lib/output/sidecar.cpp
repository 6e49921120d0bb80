#include "output/sidecar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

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
    frames.push_back(std::move(j));
  }
  doc["frames"] = std::move(frames);
  return doc;
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc) {
  const std::filesystem::path tmp =
      path.parent_path() / fmt::format(".{}.{}.tmp", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw core::IoError(fmt::format("cannot create {}: {}", tmp.string(), std::strerror(errno)));
    }
    out << doc.dump(1, '\t') << '\n';
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw core::IoError(fmt::format("cannot write {}: {}", tmp.string(), std::strerror(errno)));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw core::IoError(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
  }
}

void writeSidecar(const std::filesystem::path& path, const anim::SpeechTrack& track,
                  const Sidecar& sidecar) {
  writeJsonAtomically(path, toJson(track, sidecar));
}

std::optional<nlohmann::json> readJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return std::nullopt;
  return doc;
}

}  // namespace faceanim::output
