#include "output/cues.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {

std::optional<CueFormat> cueFormatOf(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".tsv") return CueFormat::kTsv;
  if (ext == ".json") return CueFormat::kJson;
  if (ext == ".dat") return CueFormat::kDat;
  return std::nullopt;
}

std::optional<char> rhubarbShapeOf(std::string_view letterShape) {
  // data/letters.toml's shapes → Rhubarb's (docs/cues.md, "Shapes").
  static constexpr std::pair<std::string_view, char> kTable[] = {
      {"rest", 'X'},         {"relaxed", 'X'},     {"neutral", 'X'},      {"closed", 'A'},
      {"sibilant", 'B'},     {"velar", 'B'},       {"glottal", 'B'},      {"palatal", 'B'},
      {"e", 'C'},            {"ı", 'C'},           {"i", 'C'},            {"a", 'D'},
      {"o", 'E'},            {"ö", 'E'},           {"u", 'F'},            {"ü", 'F'},
      {"postalveolar", 'F'}, {"labiodental", 'G'}, {"alveolar", 'H'},
  };
  for (const auto& [name, value] : kTable) {
    if (name == letterShape) return value;
  }
  return std::nullopt;
}

double roundToCentiseconds(double sec) { return std::round(sec * 100.0) / 100.0; }

std::vector<MouthCue> mouthCues(const anim::Timeline& timeline, const anim::LetterDatabase& letters) {
  const double endSec = roundToCentiseconds(timeline.durationSec());
  std::vector<MouthCue> cues;
  // Appends [startSec, next key) with `value`, merging it into the cue before when the
  // shape is the same; a cue that rounds to nothing is overwritten by the next.
  auto add = [&](double startSec, char value) {
    const double t = std::clamp(roundToCentiseconds(startSec), 0.0, endSec);
    if (!cues.empty() && cues.back().startSec >= t) cues.pop_back();  // rounded to nothing
    if (!cues.empty() && cues.back().value == value) return;
    cues.push_back({t, endSec, value});
  };
  add(0.0, 'X');  // before the first keyframe (the rest face at 0)
  char previous = 'X';
  for (const anim::Keyframe& k : timeline.keyframes()) {
    char value = 'X';
    if (k.kind == anim::KeyKind::kLetter) {
      value = 'B';
      if (const anim::LetterEntry* e = letters.letter(k.letter)) {
        value = e->shape < 0 ? previous : rhubarbShapeOf(letters.shape(e->shape).name).value_or('B');
      }
    }
    previous = value;
    add(k.timeSec, value);
  }
  if (!cues.empty() && cues.back().startSec >= endSec) cues.pop_back();
  for (std::size_t i = 0; i + 1 < cues.size(); ++i) cues[i].endSec = cues[i + 1].startSec;
  if (!cues.empty()) cues.back().endSec = endSec;
  if (cues.empty()) cues.push_back({0.0, endSec, 'X'});
  return cues;
}

std::string cuesTsv(const std::vector<MouthCue>& cues) {
  std::string s;
  for (const MouthCue& c : cues) s += fmt::format("{:.2f}\t{}\n", c.startSec, c.value);
  s += fmt::format("{:.2f}\tX\n", cues.empty() ? 0.0 : cues.back().endSec);
  return s;
}

std::string cuesJson(const std::vector<MouthCue>& cues, double durationSec, const std::string& soundFile) {
  // Written by hand, as Rhubarb does, for its layout: one cue a line, two decimals.
  std::string s = "{\n  \"metadata\": {\n";
  s += fmt::format("    \"soundFile\": {},\n", nlohmann::json(soundFile).dump());
  s += fmt::format("    \"duration\": {:.2f}\n  }},\n  \"mouthCues\": [\n", roundToCentiseconds(durationSec));
  for (std::size_t i = 0; i < cues.size(); ++i) {
    s += fmt::format("    {{ \"start\": {:.2f}, \"end\": {:.2f}, \"value\": \"{}\" }}{}\n", cues[i].startSec,
                     cues[i].endSec, cues[i].value, i + 1 < cues.size() ? "," : "");
  }
  s += "  ]\n}\n";
  return s;
}

int datFrameOf(double sec, double fps) {
  // In whole centiseconds first, so 0.29 s at 100 fps is frame 30, not 29.99… → 29.
  const double centiseconds = std::round(sec * 100.0);
  return 1 + static_cast<int>(std::floor(fps * centiseconds / 100.0 + 1e-9));
}

std::string cuesDat(const std::vector<MouthCue>& cues, double fps) {
  std::string s = "MohoSwitch1\n";
  int lastFrame = 0;
  for (const MouthCue& c : cues) {
    const int frame = datFrameOf(c.startSec, fps);
    if (frame == lastFrame) continue;  // the frame already shows the cue before
    s += fmt::format("{} {}\n", frame, c.value);
    lastFrame = frame;
  }
  int endFrame = datFrameOf(cues.empty() ? 0.0 : cues.back().endSec, fps);
  if (endFrame == lastFrame) ++endFrame;
  s += fmt::format("{} X\n", endFrame);
  return s;
}

void writeCues(const std::filesystem::path& path, const std::vector<MouthCue>& cues,
               double durationSec, const std::string& soundFile, double fps) {
  const std::optional<CueFormat> format = cueFormatOf(path);
  if (!format) {
    throw core::InputError(
        fmt::format("--cues {}: error: the cue file's extension must be .tsv, .json or .dat "
                    "(Rhubarb's formats)",
                    path.string()));
  }
  std::string text;
  switch (*format) {
    case CueFormat::kTsv:
      text = cuesTsv(cues);
      break;
    case CueFormat::kJson:
      text = cuesJson(cues, durationSec, soundFile);
      break;
    case CueFormat::kDat:
      text = cuesDat(cues, fps);
      break;
  }
  core::writeFileAtomically(path, text);
}

}  // namespace faceanim::output
