#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anim/speech_track.h"
#include "output/image_writer.h"

namespace faceanim::output {

/// The sidecar schema version written into timing.json ("version"). 2: frames gain
/// blink, gaze and head.
inline constexpr int kSidecarVersion = 2;

/// What timing.json holds besides the speech track's frames.
struct Sidecar {
  /// The run's settings (input, face, scene, size, spp, format, and fingerprints of the
  /// inputs); `say --resume` compares them with the new run's.
  nlohmann::json settings = nlohmann::json::object();
  /// `say --audio`: file, voice, engine, sample_rate, offset_s, duration_s; null without.
  nlohmann::json audio;
  /// The frames' file type, for their names (output::frameFileName).
  ImageFormat format = ImageFormat::kPng;
};

/// The JSON document of a speech track's sidecar: version, fps, frame_count, duration_s,
/// settings, audio (only when there is some), and one entry per anim::SpeechFrame in
/// frames[]: index (1-based, the number in the file name), file (relative to the
/// sidecar's folder), time_s, letter, kind, shape, source, keyframe, fraction,
/// expressions (NAME → degree), jaw_deg, blink (0..1), gaze {yaw_deg, pitch_deg} (the eyes
/// in the head), head {yaw_deg, pitch_deg, roll_deg}, tongue {tip, back} (0..1).
nlohmann::json toJson(const anim::SpeechTrack& track, const Sidecar& sidecar);

/// Writes a JSON document to `path` through a temporary file in the same folder and a
/// rename, so a reader never sees half a file. core::IoError on failure.
void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc);

/// One frame's entry in frames[] (toJson's): `index` is 1-based, of `count` frames.
nlohmann::json frameJson(const anim::SpeechFrame& frame, int index, int count, ImageFormat format);

/// Gives frame `index` (0-based) of a track, for streaming writers.
using FrameAt = std::function<anim::SpeechFrame(int index)>;

/// Writes the bytes of `doc` with one array member, doc[arrayKey], given item by item:
/// exactly (doc with doc[arrayKey] = [item(0), …, item(count − 1)]).dump(1, '\t') + '\n',
/// but only one item is in memory at a time, and the text goes to `sink` in pieces of
/// about 1 MiB (so the document is never held whole). `doc` must be an object; its
/// member arrayKey, if any, is replaced.
void streamJson(const nlohmann::json& doc, std::string_view arrayKey, int count,
                const std::function<nlohmann::json(int index)>& item,
                const std::function<void(std::string_view bytes)>& sink);

/// streamJson into `path` through a temporary file and a rename (writeJsonAtomically's
/// bytes and guarantees, every write, the flush and the close checked; core::IoError
/// on failure, the temporary removed).
void writeJsonStreamed(const std::filesystem::path& path, const nlohmann::json& doc,
                       std::string_view arrayKey, int count,
                       const std::function<nlohmann::json(int index)>& item);

/// Streams a track's sidecar: the bytes of toJson (and writeJsonAtomically) for `count`
/// frames given by `frameAt`, of a track at `fps` lasting `durationSec`, written to
/// `sink` piece by piece (streamJson).
void streamSidecar(int count, double fps, double durationSec, const FrameAt& frameAt,
                   const Sidecar& sidecar, const std::function<void(std::string_view bytes)>& sink);

/// Writes the sidecar to `path` through a temporary file and a rename, streamed
/// (streamSidecar): the same bytes as writeJsonAtomically(path, toJson(…)) in memory
/// that does not grow with the number of frames. core::IoError on failure (every
/// write, the flush and the close are checked; the temporary is removed).
void writeSidecar(const std::filesystem::path& path, int count, double fps, double durationSec,
                  const FrameAt& frameAt, const Sidecar& sidecar);

/// writeSidecar for a track held in memory.
void writeSidecar(const std::filesystem::path& path, const anim::SpeechTrack& track,
                  const Sidecar& sidecar);

/// Reads a JSON file; std::nullopt when it does not exist or is not valid JSON (a
/// damaged sidecar from an interrupted run is treated as absent).
std::optional<nlohmann::json> readJson(const std::filesystem::path& path);

/// The top-level "settings" object of a run record or a sidecar, read as a stream that
/// keeps nothing else: a long text's timing.json holds hundreds of megabytes of frames,
/// which `--resume` does not need. std::nullopt when the file does not exist, is not a
/// regular file (a symlink, FIFO or device is never opened), is not valid JSON or holds
/// no "settings" object.
std::optional<nlohmann::json> readRunSettings(const std::filesystem::path& path);

}  // namespace faceanim::output
