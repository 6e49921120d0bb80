// faceanim plan: the keyframe schedule of an input text, as a table or as JSON.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "anim/expressions.h"
#include "anim/letters.h"
#include "anim/timeline.h"
#include "anim/timing.h"
#include "app/commands.h"
#include "app/number_option.h"
#include "app/script_input.h"
#include "audio/speech_audio.h"
#include "audio/voice_file.h"
#include "core/error.h"
#include "core/utf8.h"
#include "output/cues.h"
#include "text/script.h"

namespace faceanim::app {
namespace {

struct PlanOptions {
  std::string input;
  std::string expressions;
  std::string letters;
  bool json = false;
  bool frames = false;
  double fps = 25.0;
  double rate = 1.0;
  bool audio = false;
  std::string voice = "tr";
  std::string voiceFile;  ///< --voice-file REC: the timing say --voice-file would use
  std::string interpolation = "smooth";
  std::string cues;  ///< --cues FILE: Rhubarb mouth cues (.tsv, .json or .dat)
};

anim::Interpolation interpolationOf(const PlanOptions& o) {
  return anim::parseInterpolation(o.interpolation).value_or(anim::Interpolation::kSmooth);
}

/// Times rounded to the microsecond, so the JSON reads 0.265, not 0.26500000000000001.
double us(double sec) { return std::round(sec * 1e6) / 1e6; }

std::string sourceOf(const core::SourceLoc& loc) {
  return loc.line > 0 ? fmt::format("{}:{}", loc.line, loc.column) : std::string("-");
}

const char* kindName(anim::KeyKind k) {
  switch (k) {
    case anim::KeyKind::kRest: return "rest";
    case anim::KeyKind::kLetter: return "letter";
    case anim::KeyKind::kPause: return "pause";
  }
  return "rest";
}

nlohmann::ordered_json degreesJson(const std::vector<anim::ExpressionDegree>& list, bool round) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const anim::ExpressionDegree& d : list) {
    j[d.name] = round ? std::round(d.degree * 1e4) / 1e4 : d.degree;
  }
  return j;
}

std::string degreesText(const std::vector<anim::ExpressionDegree>& list) {
  std::string s;
  for (const anim::ExpressionDegree& d : list) {
    s += fmt::format("{}{} {:g}", s.empty() ? "" : ", ", d.name, std::round(d.degree * 100) / 100);
  }
  return s;
}

void printJson(const anim::Timeline& tl, const PlanOptions& o) {
  nlohmann::ordered_json j;
  j["version"] = 1;
  j["input"] = o.input;
  j["fps"] = o.fps;
  j["rate"] = o.rate;
  j["interpolation"] = std::string(anim::interpolationName(interpolationOf(o)));
  j["duration_s"] = us(tl.durationSec());
  j["frame_count"] = anim::frameCount(tl, o.fps);
  nlohmann::ordered_json keys = nlohmann::ordered_json::array();
  const auto& kf = tl.keyframes();
  for (std::size_t i = 0; i < kf.size(); ++i) {
    const anim::Keyframe& k = kf[i];
    nlohmann::ordered_json e;
    e["index"] = i;
    e["time_s"] = us(k.timeSec);
    e["duration_s"] = us(k.durationSec);
    e["kind"] = kindName(k.kind);
    e["label"] = k.label;
    if (k.kind == anim::KeyKind::kLetter) e["letter"] = k.label;
    if (k.kind == anim::KeyKind::kLetter && k.hold) e["hold"] = true;  // a closure's release
    if (k.kind == anim::KeyKind::kPause) {
      e["pause"] = k.pause == text::PauseKind::kLong ? "long" : "short";
      e["hold"] = k.hold;
    }
    if (k.wordEnd) e["word_end"] = true;
    e["text"] = k.sourceText;
    if (k.loc.line > 0) {
      e["source"] = sourceOf(k.loc);
      e["line"] = k.loc.line;
      e["column"] = k.loc.column;
    } else {
      e["source"] = nullptr;
    }
    e["expressions"] = degreesJson(k.expressions, false);
    keys.push_back(std::move(e));
  }
  j["keyframes"] = std::move(keys);
  nlohmann::ordered_json ramps = nlohmann::ordered_json::array();
  for (const anim::ExpressionRamp& r : tl.ramps()) {
    ramps.push_back({{"name", r.name},
                     {"start_s", us(r.startSec)},
                     {"end_s", us(r.endSec)},
                     {"from", std::round(r.fromDegree * 1e4) / 1e4},
                     {"to", r.toDegree},
                     {"keyframe", r.keyframe},
                     {"source", sourceOf(r.loc)}});
  }
  j["expression_changes"] = std::move(ramps);
  if (o.frames) {
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (const anim::FrameSample& f : anim::sampleFrames(tl, o.fps, interpolationOf(o))) {
      frames.push_back({{"index", f.index},
                        {"time_s", us(f.timeSec)},
                        {"from", f.fromKey},
                        {"to", f.toKey},
                        {"s", std::round(f.s * 1e6) / 1e6},
                        {"owner", f.ownerKey},
                        {"label", kf[static_cast<std::size_t>(f.ownerKey)].label},
                        {"keyframe", f.isKeyframe},
                        {"expressions", degreesJson(f.expressions, true)}});
    }
    j["frames"] = std::move(frames);
  }
  std::cout << j.dump(2) << '\n';
}

void printTable(const anim::Timeline& tl, const PlanOptions& o) {
  const auto& kf = tl.keyframes();
  std::cout << fmt::format("{}: {} keyframes, {:.3f} s, {} frames at {:g} fps, rate {:g}\n\n",
                           o.input, kf.size(), tl.durationSec(), anim::frameCount(tl, o.fps), o.fps,
                           o.rate);
  std::cout << fmt::format("{:>4}  {:>7}  {:>6}  {:<18} {:<8} {}\n", "#", "time_s", "dur_s", "key",
                           "source", "expressions");
  for (std::size_t i = 0; i < kf.size(); ++i) {
    const anim::Keyframe& k = kf[i];
    std::string key = k.label;
    if (k.hold) key += " (hold)";
    if (k.kind == anim::KeyKind::kLetter && k.sourceText != k.label) key += " (" + k.sourceText + ")";
    if (k.kind == anim::KeyKind::kPause && !k.hold) key += " " + k.sourceText;
    if (k.wordEnd) key += " |";
    // fmt pads by code points, so Turkish letters line up.
    std::cout << fmt::format("{:>4}  {:>7.3f}  {:>6.3f}  {:<18} {:<8} {}\n", i, k.timeSec,
                             k.durationSec, key, sourceOf(k.loc), degreesText(k.expressions));
  }
  if (!tl.ramps().empty()) {
    std::cout << "\nexpression changes (smooth ramps):\n";
    for (const anim::ExpressionRamp& r : tl.ramps()) {
      std::cout << fmt::format("  {:>7.3f} - {:>7.3f} s  {:<10} {:g} -> {:g}   (tag at {}, effect at #{} {})\n",
                               r.startSec, r.endSec, r.name, std::round(r.fromDegree * 100) / 100,
                               r.toDegree, sourceOf(r.loc), r.keyframe,
                               kf[static_cast<std::size_t>(r.keyframe)].label);
    }
  }
  if (o.frames) {
    std::cout << fmt::format("\n{:>5}  {:>7}  {:>5} {:>5} {:>6}  {:<12} {}\n", "frame", "time_s",
                             "from", "to", "s", "shows", "expressions");
    for (const anim::FrameSample& f : anim::sampleFrames(tl, o.fps, interpolationOf(o))) {
      std::cout << fmt::format("{:>5}  {:>7.3f}  {:>5} {:>5} {:>6.3f}  {:<12} {}\n", f.index,
                               f.timeSec, f.fromKey, f.toKey, f.s,
                               kf[static_cast<std::size_t>(f.ownerKey)].label +
                                   (f.isKeyframe ? " (key)" : ""),
                               degreesText(f.expressions));
    }
  }
}

void runPlan(const PlanOptions& o, int& status) {
  if (o.audio && !o.voiceFile.empty())
    throw core::InputError(
        "faceanim plan: error: --voice-file and --audio exclude each other: the recording is the voice "
        "(--audio would say the text with espeak-ng instead)");
  if (!o.cues.empty() && !output::cueFormatOf(o.cues))
    throw core::InputError(fmt::format("faceanim plan: error: --cues {}: expected a .tsv, .json or .dat file", o.cues));
  core::Diagnostics diags;
  const text::Script script = loadInputScript(o.input, o.expressions, diags);
  if (diags.hasErrors()) {
    std::cerr << fmt::format("{}: {} error{}; no plan\n", o.input, diags.errorCount(),
                             diags.errorCount() == 1 ? "" : "s");
    status = static_cast<int>(core::ExitCode::kInvalidInput);
    return;
  }
  // The letter database's timing, with its closure letters (checked against the paper's
  // rig; plan loads no face).
  const anim::LetterDatabase letters = anim::LetterDatabase::load(
      o.letters.empty() ? anim::defaultLettersPath() : std::filesystem::path(o.letters), anim::standardRig());
  anim::TimingModel timing = letters.timing();
  timing.rate = o.rate;
  // --audio: the schedule `say --audio` renders, timed by espeak-ng's voice.
  std::vector<anim::SoundSpan> alignment;
  if (o.audio) {
    audio::Speech speech = audio::synthesize(script, timing, {o.voice, o.rate});
    core::Diagnostics warnings;  // words whose letters share their span
    audio::warnUnmatched(speech, warnings);
    warnings.print(std::cerr);
    alignment = std::move(speech.letters);
  } else if (!o.voiceFile.empty()) {
    core::Diagnostics warnings;  // unmatched words, a recording that does not fit the text
    audio::Speech speech = audio::speechFromRecording(script, timing, o.voiceFile, warnings);
    warnings.print(std::cerr);
    alignment = std::move(speech.letters);
  }
  const anim::Timeline tl = anim::buildTimeline(script, timing, alignment);
  if (!o.cues.empty()) output::writeCues(o.cues, output::mouthCues(tl, letters), tl.durationSec(), {}, o.fps);
  if (o.json) {
    printJson(tl, o);
  } else {
    printTable(tl, o);
  }
  status = static_cast<int>(core::ExitCode::kOk);
}

/// What plan's help says of the durations: the bundled letter database's [timing].
std::string durationsHelp() {
  const std::filesystem::path path = anim::defaultLettersPath();
  try {
    const anim::TimingModel t = anim::LetterDatabase::load(path, anim::standardRig()).timing();
    auto ms = [](double sec) { return fmt::format("{:g} ms", sec * 1000.0); };
    std::string closures;
    for (char32_t c : t.closureLetters) closures += (closures.empty() ? "" : " ") + core::toUtf8(c);
    return fmt::format(
        "Letters last {} (vowels)\n"
        "or {} (consonants; {} {}, of which the first {:g} hold the closure:\n"
        "a second \"(hold)\" keyframe), pauses {} (, ; :) or {} (. ? !), all divided\n"
        "by --rate; with --audio the voice places them instead. The durations are the\n"
        "[timing] table of {} (or of the --letters file).",
        ms(t.vowelSec), ms(t.consonantSec), closures, ms(t.closureSec), t.closureHoldSec * 1000.0,
        ms(t.shortPauseSec), ms(t.longPauseSec), path.string());
  } catch (const core::Error& e) {
    return fmt::format(
        "Letters and pauses last what the\n[timing] table of {} (or of the --letters file) says,\n"
        "divided by --rate ({}); with --audio the voice places them instead.",
        path.string(), e.what());
  }
}

}  // namespace

void addPlanCommand(CLI::App& app, int& status) {
  auto opts = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Print the keyframe schedule of an input text: times, letters, pauses, expressions.");
  cmd->add_option("INPUT", opts->input, "the text file to plan")->required();
  cmd->add_flag("--json", opts->json, "print JSON instead of a table");
  cmd->add_flag("--frames", opts->frames,
                "also list every frame: its keyframes, shape fraction s and expression degrees");
  cmd->add_option("--interpolation", opts->interpolation,
                  "in-betweens for --frames' s: smooth (default; s is the normalised time) or cosine")
      ->check(CLI::IsMember({"smooth", "cosine"}));
  addNumberOption(cmd, "--fps", opts->fps, "frames per second (default 25)", kMinFps, kMaxFps);
  addNumberOption(cmd, "--rate", opts->rate,
                  "speaking-rate multiplier: 2 speaks twice as fast (default 1, range 0.1 to 10)",
                  anim::kMinRate, anim::kMaxRate);
  cmd->add_option("--expressions", opts->expressions,
                  "expression database (default: data/expressions.toml in the data folder)");
  cmd->add_option("--letters", opts->letters,
                  "letter database, for its durations and closure letters (default: data/letters.toml)");
  cmd->add_flag("--audio", opts->audio, "time the letters by espeak-ng's voice, as say --audio does");
  cmd->add_option("--voice", opts->voice, "espeak-ng voice for --audio (default tr)")->needs("--audio");
  cmd->add_option("--voice-file", opts->voiceFile,
                  "time the letters by a recording of the text, as say --voice-file does; excludes --audio");
  cmd->add_option("--cues", opts->cues,
                  "also write the mouth cues to FILE in Rhubarb Lip Sync's format: .tsv, .json or .dat (Moho; frames at --fps) (docs/cues.md)");
  // main() sets the exit-code table as the footer string; this text comes before it.
  cmd->footer([] {
    return "Parse an input text like 'faceanim check' and print its keyframe schedule: one\n"
           "keyframe per letter and per pause (plus the rest face at the start and the end),\n"
           "with its time, duration, source line:column and the expression degrees the tags\n"
           "ask for, then the expression changes (smooth ramps). " +
           durationsHelp() +
           " Frames\nbetween keyframes follow a smooth monotone spline through the keys (or, with\n"
           "--interpolation cosine, the paper's cosine scheme).\n\n"
           "Diagnostics go to stderr; the schedule to stdout. Exits 1 (and prints no plan)\n"
           "when the text has errors, 2 when a file cannot be read.";
  });
  cmd->callback([opts, &status] { runPlan(*opts, status); });
}

}  // namespace faceanim::app
