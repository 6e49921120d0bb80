#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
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

/// writeJsonAtomically(path, toJson(track, sidecar)).
void writeSidecar(const std::filesystem::path& path, const anim::SpeechTrack& track,
                  const Sidecar& sidecar);

/// Reads a JSON file; std::nullopt when it does not exist or is not valid JSON (a
/// damaged sidecar from an interrupted run is treated as absent).
std::optional<nlohmann::json> readJson(const std::filesystem::path& path);

}  // namespace faceanim::output
