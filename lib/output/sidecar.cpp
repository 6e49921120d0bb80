#include "output/sidecar.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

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

nlohmann::json frameJson(const anim::SpeechFrame& f, int index, int count, ImageFormat format) {
  nlohmann::json j;
  j["index"] = index;
  j["file"] = frameFileName(index, count, extension(format));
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
  j["gaze"] = {{"yaw_deg", rounded(f.state.gazeDeg.x, 3)},
               {"pitch_deg", rounded(f.state.gazeDeg.y, 3)}};
  j["head"] = {{"yaw_deg", rounded(f.state.headDeg.x, 3)},
               {"pitch_deg", rounded(f.state.headDeg.y, 3)},
               {"roll_deg", rounded(f.state.headDeg.z, 3)}};
  j["tongue"] = {{"tip", rounded(f.state.tongue.tip, 3)},
                 {"back", rounded(f.state.tongue.back, 3)}};
  return j;
}

namespace {

/// Everything of timing.json but its frames.
nlohmann::json sidecarHead(int count, double fps, double durationSec, const Sidecar& s) {
  nlohmann::json doc;
  doc["version"] = kSidecarVersion;
  doc["fps"] = fps;
  doc["frame_count"] = count;
  doc["duration_s"] = rounded(durationSec, 6);
  doc["settings"] = s.settings;
  if (!s.audio.is_null()) doc["audio"] = s.audio;
  return doc;
}

/// About how much text streamJson gathers before handing it to its sink.
constexpr std::size_t kStreamChunkBytes = std::size_t{1} << 20;

/// Appends value.dump(1, '\t') as it reads `depth` levels down in a document: each line
/// after the first `depth` tabs further in. JSON text has no raw newline inside a
/// string, so every '\n' of the dump is a line break.
void appendIndented(std::string& out, const nlohmann::json& value, int depth) {
  const std::string text = value.dump(1, '\t');
  for (const char c : text) {
    out += c;
    if (c == '\n') out.append(static_cast<std::size_t>(depth), '\t');
  }
}

}  // namespace

nlohmann::json toJson(const anim::SpeechTrack& track, const Sidecar& s) {
  const int count = static_cast<int>(track.frames.size());
  nlohmann::json doc = sidecarHead(count, track.fps, track.durationSec, s);
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 1; i <= count; ++i)
    frames.push_back(frameJson(track.frames[static_cast<size_t>(i - 1)], i, count, s.format));
  doc["frames"] = std::move(frames);
  return doc;
}

void streamJson(const nlohmann::json& doc, std::string_view arrayKey, int count,
                const std::function<nlohmann::json(int index)>& item,
                const std::function<void(std::string_view bytes)>& sink) {
  if (!doc.is_object()) throw core::InternalError("streamJson: the document is not an object");
  // The array's place among the members: nlohmann::json keeps an object's keys sorted
  // and dumps them in that order.
  nlohmann::json head = doc;
  head[std::string(arrayKey)] = nullptr;
  std::string buf;
  buf.reserve(kStreamChunkBytes + kStreamChunkBytes / 4);
  auto pass = [&](bool all) {
    if (buf.size() >= kStreamChunkBytes || (all && !buf.empty())) {
      sink(buf);
      buf.clear();
    }
  };
  // The layout of nlohmann's serializer with indent 1 and '\t' (serializer::dump).
  buf += "{\n";
  std::size_t member = 0;
  for (const auto& el : head.items()) {
    buf += '\t';
    buf += nlohmann::json(el.key()).dump();  // the key, escaped as dump escapes it
    buf += ": ";
    if (el.key() == arrayKey) {
      if (count == 0) {
        buf += "[]";
      } else {
        buf += "[\n";
        for (int i = 0; i < count; ++i) {
          buf += "\t\t";
          appendIndented(buf, item(i), 2);
          if (i + 1 < count) buf += ',';
          buf += '\n';
          pass(false);
        }
        buf += "\t]";
      }
    } else {
      appendIndented(buf, el.value(), 1);
    }
    if (++member < head.size()) buf += ',';
    buf += '\n';
  }
  buf += "}\n";
  pass(true);
}

void streamSidecar(int count, double fps, double durationSec, const FrameAt& frameAt,
                   const Sidecar& s, const std::function<void(std::string_view bytes)>& sink) {
  streamJson(
      sidecarHead(count, fps, durationSec, s), "frames", count,
      [&](int i) { return frameJson(frameAt(i), i + 1, count, s.format); }, sink);
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc) {
  core::writeFileAtomically(path, doc.dump(1, '\t') + '\n');
}

void writeJsonStreamed(const std::filesystem::path& path, const nlohmann::json& doc,
                       std::string_view arrayKey, int count,
                       const std::function<nlohmann::json(int index)>& item) {
  core::writeFileAtomically(path, [&](const std::filesystem::path& tmp) {
    auto fail = [&](int error) {
      throw core::IoError(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)),
                          path, std::strerror(error));
    };
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) fail(errno);
    try {
      streamJson(doc, arrayKey, count, item, [&](std::string_view bytes) {
        if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
          fail(errno != 0 ? errno : EIO);
      });
    } catch (...) {
      std::fclose(f);
      throw;
    }
    int error = 0;
    if (std::fflush(f) != 0) error = errno;
    if (std::fclose(f) != 0 && error == 0) error = errno;
    if (error != 0) fail(error);
  });
}

void writeSidecar(const std::filesystem::path& path, int count, double fps, double durationSec,
                  const FrameAt& frameAt, const Sidecar& s) {
  writeJsonStreamed(path, sidecarHead(count, fps, durationSec, s), "frames", count,
                    [&](int i) { return frameJson(frameAt(i), i + 1, count, s.format); });
}

void writeSidecar(const std::filesystem::path& path, const anim::SpeechTrack& track,
                  const Sidecar& sidecar) {
  writeSidecar(
      path, static_cast<int>(track.frames.size()), track.fps, track.durationSec,
      [&](int i) { return track.frames[static_cast<size_t>(i)]; }, sidecar);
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

std::optional<nlohmann::json> readRunSettings(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(path, ec)))
    return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  // Every top-level key but "settings" is discarded as it is read, its value with it.
  const nlohmann::json::parser_callback_t onlySettings =
      [](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        return !(event == nlohmann::json::parse_event_t::key && depth == 1 && parsed != "settings");
      };
  nlohmann::json doc = nlohmann::json::parse(in, onlySettings, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  const auto it = doc.find("settings");
  if (it == doc.end() || !it->is_object()) return std::nullopt;
  return *it;
}

}  // namespace faceanim::output
