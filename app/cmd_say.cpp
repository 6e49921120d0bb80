// faceanim say: text → timeline → face states → deformed meshes → ray-traced frames in
// a folder, then the timing sidecar (README.md, "Outputs"; docs/anim.md, "The frame rule").

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/life.h"
#include "anim/speech_track.h"
#include "app/commands.h"
#include "app/number_option.h"
#include "audio/speech_audio.h"
#include "audio/voice_file.h"
#include "cli/interrupt.h"
#include "cli/progress.h"
#include "output/audio_writer.h"
#include "output/cues.h"
#include "app/speech_common.h"
#include "core/error.h"
#include "core/paths.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "output/frame_dir.h"
#include "output/frame_writer.h"
#include "output/image_writer.h"
#include "output/mesh_sequence.h"
#include "output/sidecar.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "text/script.h"
#include "text/source.h"

namespace faceanim::app {
namespace {

namespace fs = std::filesystem;

struct SayOptions {
  std::string input;
  std::string outDir;
  std::string scene;
  std::string face;
  std::string letters;
  std::string expressions;
  double fps = 25.0;
  std::string size;
  std::optional<int> spp;
  std::string format = "png";
  std::optional<std::string> frames;  ///< --frames A-B; given but empty is an error
  std::optional<int> threads;
  bool quiet = false;
  bool overwrite = false;
  bool resume = false;
  bool alpha = false;
  bool preview = false;  ///< --preview: 1 spp (unless --spp), no ambient occlusion
  bool audio = false;
  std::string voice = "tr";
  std::string voiceFile;  ///< --voice-file REC: a recording of the text times the mouth
  double rate = 1.0;
  std::uint64_t seed = anim::kDefaultLifeSeed;
  bool still = false;
  std::string interpolation = "smooth";
  std::string exportObj;  ///< --export-obj DIR: an OBJ per frame and states.json
  std::string cues;  ///< --cues FILE: Rhubarb mouth cues (.tsv, .json or .dat)
};

/// "A-B" (1-based, inclusive) or "N", within 1..count.
std::pair<int, int> parseFrameRange(const std::string& text, int count) {
  auto number = [&](std::string_view s) {
    int v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty())
      throw core::InputError(fmt::format(
          "faceanim say: error: --frames \"{}\": expected A-B (1-based frame numbers, e.g. 1-100)", text));
    return v;
  };
  const size_t dash = text.find('-');
  const int a = number(std::string_view(text).substr(0, dash));
  const int b = dash == std::string::npos ? a : number(std::string_view(text).substr(dash + 1));
  if (a < 1 || b < a || b > count)
    throw core::InputError(fmt::format(
        "faceanim say: error: --frames {}: the range must lie within 1-{} (this text has {} frames) "
        "and A ≤ B",
        text, count, count));
  return {a, b};
}

void runSay(const SayOptions& o) {
  cli::Progress progress(cli::Progress::detect(stderr, o.quiet));
  if (o.resume && o.overwrite)
    throw core::InputError("faceanim say: error: --resume and --overwrite exclude each other");
  if (o.audio && !o.voiceFile.empty())
    throw core::InputError(
        "faceanim say: error: --voice-file and --audio exclude each other: the recording is the voice "
        "(--audio would say the text with espeak-ng instead)");
  if (!o.cues.empty() && !output::cueFormatOf(o.cues))
    throw core::InputError(fmt::format("faceanim say: error: --cues {}: expected a .tsv, .json or .dat file", o.cues));
  const output::ImageFormat format = o.format == "exr" ? output::ImageFormat::kExr : output::ImageFormat::kPng;

  // Everything that can be wrong with the input is found before anything is written.
  progress.stage(fmt::format("reading {}", o.input));
  // The text first (its errors are the likeliest), then the face and the databases.
  const fs::path expressionsPath = expressionsPathOr(o.expressions);
  anim::ExpressionDatabase expressions = anim::ExpressionDatabase::load(expressionsPath);
  core::Diagnostics diags;
  // Read once, then parsed and fingerprinted: a pipe (say <(echo hi)) cannot be reread.
  const std::string inputBytes = text::readInputFile(o.input, diags);
  const text::Script script =
      diags.hasErrors() ? text::Script{}
                        : text::parseScript(o.input, inputBytes, expressions.catalogue(), diags);
  if (diags.hasErrors()) throw core::InputError(std::move(diags));
  if (!o.quiet) diags.print(std::cerr);  // warnings
  const SpeechInputs in = loadSpeechInputs(o.face, o.letters, o.expressions, std::move(expressions));

  render::Scene scene =
      loadSceneWith(o.scene, "portrait", o.size, o.spp, o.threads, o.alpha, o.preview);

  anim::TimingModel timing = in.letters.timing();
  timing.rate = o.rate;
  timing.validate();
  // With --audio the voice times the mouth: the letters land where espeak-ng says them.
  std::optional<audio::Speech> speech;
  if (o.audio) {
    progress.stage(fmt::format("saying the text with espeak-ng (voice {})", o.voice));
    speech = audio::synthesize(script, timing, {o.voice, o.rate});
    core::Diagnostics warnings;  // words whose letters share their span
    audio::warnUnmatched(*speech, warnings);
    if (!o.quiet) warnings.print(std::cerr);
  } else if (!o.voiceFile.empty()) {
    // A recording of the text: aligned with espeak-ng's rendition, whose letter times are known.
    progress.stage(fmt::format("aligning {} with the text", o.voiceFile));
    core::Diagnostics warnings;  // unmatched words, a recording that does not fit the text
    speech = audio::speechFromRecording(script, timing, o.voiceFile, warnings);
    if (!o.quiet) warnings.print(std::cerr);
  }
  progress.stage("planning the timeline");
  // Frames on demand: only the rendered ones and, one at a time, the sidecar's.
  const anim::SpeechFrames track(
      script, in.letters, in.expressions, in.rig, o.fps, o.rate,
      speech ? speech->letters : std::vector<anim::SoundSpan>{},
      anim::LifeOptions{!o.still, o.seed},
      anim::parseInterpolation(o.interpolation).value_or(anim::Interpolation::kSmooth));
  const int frameCount = track.count();
  if (frameCount == 0) throw core::InputError(fmt::format("{}: error: nothing to say", o.input));
  const auto [first, last] =
      o.frames ? parseFrameRange(*o.frames, frameCount) : std::pair{1, frameCount};

  const std::string ext(output::extension(format));
  nlohmann::json settings;
  settings["input"] = fs::path(o.input).filename().string();
  settings["input_fnv1a"] = fnv1a(inputBytes);
  settings["face"] = in.face.source;
  settings["face_fingerprint"] = in.faceFingerprint;
  settings["letters_fnv1a"] = fileFingerprint(in.lettersPath);
  settings["expressions_fnv1a"] = fileFingerprint(in.expressionsPath);
  settings["scene"] = scene.source;
  settings["scene_fnv1a"] = scene.source.empty() ? std::string("default") : fileFingerprint(scene.source);
  settings["width"] = scene.width;
  settings["height"] = scene.height;
  settings["spp"] = scene.spp;
  settings["format"] = ext;
  settings["alpha"] = o.alpha;
  if (o.preview) settings["preview"] = true;  // absent without: timing.json as before
  settings["fps"] = o.fps;
  settings["frame_count"] = frameCount;
  // The voice and espeak-ng's version: an upgrade times the letters differently.
  settings["audio"] = !speech ? nlohmann::json(false)
                     : o.voiceFile.empty()
                         ? nlohmann::json(o.voice + " (" + speech->engine + ")")
                         : nlohmann::json(fmt::format("recording {} (fnv1a {}; {})", speech->voice,
                                                      fileFingerprint(o.voiceFile), speech->engine));
  settings["rate"] = o.rate;
  // The blinks, gaze and head motion (anim/life.h): shards must agree on them.
  settings["seed"] = o.seed;
  settings["still"] = o.still;
  settings["interpolation"] = std::string(anim::interpolationName(track.interpolation()));
  if (!o.exportObj.empty()) settings["export_obj"] = true;  // absent without: timing.json as before

  const fs::path dir = o.outDir;
  const output::ExistingOutput policy = o.resume      ? output::ExistingOutput::kResume
                                        : o.overwrite ? output::ExistingOutput::kOverwrite
                                                      : output::ExistingOutput::kRefuse;
  const fs::path meshDir = o.exportObj;
  if (!o.exportObj.empty()) output::prepareMeshDir(meshDir, policy);  // refuses before anything is written
  const output::FrameShape shape{scene.width, scene.height, o.alpha ? 4 : 3};
  const std::set<int> existing = output::prepareOutputDir(
      dir, policy, settings, frameCount,
      [&](const fs::path& p) { return output::isCompleteFrame(p, shape); });
  if (!o.exportObj.empty()) output::writeSequenceMtl(meshDir);

  std::vector<int> todo;
  for (int i = first; i <= last; ++i) {
    const fs::path p = dir / output::frameFileName(i, frameCount, ext);
    std::error_code ec;
    if (existing.count(i) && fs::exists(p, ec)) continue;
    todo.push_back(i);
  }
  {
    // From here on Ctrl-C stops between tiles (a second one at once: cli/interrupt.h).
    cli::InterruptGuard guard;
    progress.stage(
        fmt::format("rendering {} of {} frames ({}x{}, {} spp, {:.2f} s at {} fps) into {}",
                    todo.size(), frameCount, scene.width, scene.height, scene.spp,
                    track.durationSec(), o.fps, dir.string()));
    const deform::Deformer deformer(in.face);
    render::Renderer renderer(in.face, scene);
    output::WriteOptions wo;
    wo.alpha = o.alpha;
    wo.pngCompression = scene.output.pngCompression;
    output::FrameWriter writer(wo);
    deform::Pose pose;
    progress.begin(static_cast<int>(todo.size()));
    bool interrupted = false;
    try {
      for (int i : todo) {
        if (cli::InterruptGuard::requested()) {
          interrupted = true;
          break;
        }
        deformer.deform(track.frame(i - 1).state, pose);
        if (!o.exportObj.empty()) output::writeMeshFrame(meshDir, i, frameCount, in.face, pose);
        renderer.setPose(pose);
        core::Image image = writer.takeSpare();  // a written frame's buffer, when one is free
        if (!renderer.render(image, [] { return cli::InterruptGuard::requested(); })) {
          interrupted = true;  // an incomplete frame: never written
          break;
        }
        writer.submit(dir / output::frameFileName(i, frameCount, ext), std::move(image));
        progress.frameDone();
      }
      writer.finish();
    } catch (...) {
      output::removeOurTempFiles(dir);
      if (!o.exportObj.empty()) output::removeOurTempFiles(meshDir);
      throw;
    }
    if (interrupted || cli::InterruptGuard::requested()) {
      output::removeOurTempFiles(dir);
      if (!o.exportObj.empty()) output::removeOurTempFiles(meshDir);
      progress.stage("interrupted");
      throw core::Error(core::ExitCode::kInterrupted,
                        fmt::format("interrupted: {} holds only complete frames; run the same command "
                                    "with --resume to finish",
                                    dir.string()));
    }
    progress.end();
  }

  output::Sidecar sidecar;
  if (speech) {
    // The audio starts after the lead-in, as the timeline's letters do (anim::buildTimeline).
    // It lasts exactly as long as the frames: frame_count / fps, padded with silence.
    const double offsetSec = timing.leadInSec;
    const std::size_t lengthSamples = output::samplesForFrames(frameCount, o.fps, speech->sampleRate);
    output::writeWav(dir / output::kAudioName, speech->samples, speech->sampleRate, offsetSec, lengthSamples,
                     speech->channels);
    sidecar.audio = {{"file", std::string(output::kAudioName)},
                     {"voice", speech->voice},
                     {"engine", speech->engine},
                     {"sample_rate", speech->sampleRate},
                     {"channels", speech->channels},
                     {"offset_s", offsetSec},
                     {"duration_s", static_cast<double>(lengthSamples) / speech->sampleRate}};
  }
  sidecar.settings = settings;
  sidecar.format = format;
  const output::FrameAt frameAt = [&](int i) { return track.frame(i); };
  if (!o.exportObj.empty()) output::writeStates(meshDir, in.face, frameCount, o.fps, frameAt);
  output::writeSidecar(dir / output::kSidecarName, frameCount, o.fps, track.durationSec(), frameAt,
                       sidecar);
  if (!o.cues.empty()) {
    // From the timeline, so a --frames run's cues still cover the whole text.
    const anim::Timeline timeline =
        anim::buildTimeline(script, timing, speech ? speech->letters : std::vector<anim::SoundSpan>{});
    output::writeCues(o.cues, output::mouthCues(timeline, in.letters), timeline.durationSec(),
                      speech ? fs::absolute(dir / output::kAudioName).string() : std::string(), o.fps);
  }
  output::removeRunRecord(dir);
  // The frames this run rendered (a --frames or --resume run renders only some).
  progress.stage(fmt::format("wrote {} and {} frames ({}{})", (dir / output::kSidecarName).string(),
                             todo.size(), output::framePattern(frameCount, ext),
                             static_cast<int>(todo.size()) == frameCount
                                 ? std::string()
                                 : fmt::format("; the text has {}", frameCount)));
}

}  // namespace

void addSayCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<SayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "say", "Make the face say a text: numbered frames and DIR/timing.json (README.md, \"Outputs\")");
  cmd->add_option("INPUT", opts->input, "the text to say (UTF-8, with \\b{NAME n} / \\e{NAME n} tags)")
      ->required();
  cmd->add_option("-o,--output", opts->outDir, "output folder for frame_00001.png … and timing.json")
      ->required();
  cmd->add_option("--scene", opts->scene, "scene file (default: scenes/portrait.toml)");
  cmd->add_option("--face", opts->face, "face rig file or folder (default: the bundled face)");
  cmd->add_option("--letters", opts->letters, "letter database (default: data/letters.toml)");
  cmd->add_option("--expressions", opts->expressions, "expression database (default: data/expressions.toml)");
  addNumberOption(cmd, "--fps", opts->fps, "frames per second (default 25)", kMinFps, kMaxFps);
  cmd->add_option("--size", opts->size, "image size WxH, overrides the scene");
  addNumberOption(cmd, "--spp", opts->spp, "samples per pixel, overrides the scene", 1,
                  render::kMaxSpp);
  cmd->add_option("--format", opts->format, "png (8-bit sRGB) or exr (linear half float)")
      ->check(CLI::IsMember({"png", "exr"}));
  cmd->add_flag("--alpha", opts->alpha,
                "transparent background whatever the scene: RGBA, alpha = the face's coverage "
                "(PNG straight, EXR premultiplied)");
  cmd->add_flag(
      "--preview", opts->preview,
      "fast iteration: 1 sample per pixel (unless --spp is given) and no ambient occlusion");
  cmd->add_option("--frames", opts->frames,
                  "render only frames A-B (1-based, inclusive), same names and pixels as a full run");
  addNumberOption(cmd, "--threads", opts->threads, "render threads (default: all cores)", 0,
                  render::kMaxThreads);
  addNumberOption(cmd, "--rate", opts->rate,
                  "speaking rate: 1.5 speaks 1.5 times as fast (0.1 to 10; default 1)",
                  anim::kMinRate, anim::kMaxRate);
  cmd->add_option("--interpolation", opts->interpolation,
                  "in-betweens: smooth (default; no velocity jump at a keyframe) or cosine (the paper's scheme)")
      ->check(CLI::IsMember({"smooth", "cosine"}));
  cmd->add_flag("--audio", opts->audio,
                "also say the text with espeak-ng into DIR/speech.wav and time the mouth by that voice");
  cmd->add_option("--voice", opts->voice, "espeak-ng voice for --audio (default tr; e.g. tr+f3, tr+m3)")
      ->needs("--audio");
  cmd->add_option("--voice-file", opts->voiceFile,
                  "time the mouth by a recording of the text (any rate and channels libsndfile reads), "
                  "copied to DIR/speech.wav; excludes --audio");
  addNumberOption(
      cmd, "--seed", opts->seed,
      "seed of the blinks, gaze and head motion: the same seed gives the same motion (default 1)",
      std::uint64_t{0}, std::numeric_limits<std::uint64_t>::max());
  cmd->add_flag("--still", opts->still, "no blinks, gaze or head motion: only the text's own motion");
  cmd->add_option("--export-obj", opts->exportObj,
                  "also write DIR/frame_00001.obj … (the frames' numbers and --frames range, one DIR/face.mtl) "
                  "and DIR/states.json, the face state of every frame");
  cmd->add_option("--cues", opts->cues,
                  "also write the mouth cues to FILE in Rhubarb Lip Sync's format: .tsv, .json or .dat (Moho; frames at --fps) (docs/cues.md)");
  cmd->add_flag("--quiet", opts->quiet, "no progress output");
  cmd->add_flag("--overwrite", opts->overwrite, "replace the frames of an earlier run in the folder");
  cmd->add_flag("--resume", opts->resume,
                "complete an interrupted run: render only the missing frames (same settings)");
  cmd->callback([opts, &status] {
    runSay(*opts);
    status = 0;
  });
}

}  // namespace faceanim::app
