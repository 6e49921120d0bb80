#pragma once
// Mouth cues in Rhubarb Lip Sync's formats (docs/cues.md): the mouth shapes A–H and X of
// a spoken text over time, for the 2D lip-sync pipelines that read Rhubarb's output.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anim/letters.h"
#include "anim/timeline.h"

namespace faceanim::output {

/// One mouth shape from startSec to endSec; value is one of A B C D E F G H X.
struct MouthCue {
  double startSec = 0.0;
  double endSec = 0.0;
  char value = 'X';
  bool operator==(const MouthCue&) const = default;
};

/// The file formats: Rhubarb's TSV (`start<TAB>shape` lines), JSON (`metadata`,
/// `mouthCues`) and DAT (Moho's switch-layer data: `MohoSwitch1`, then `frame shape` lines).
enum class CueFormat { kTsv, kJson, kDat };

/// The format of a cue file by its extension (".tsv", ".json" or ".dat", any case);
/// std::nullopt for anything else.
std::optional<CueFormat> cueFormatOf(const std::filesystem::path& path);

/// The Rhubarb shape of one of our letter database's shapes (data/letters.toml), by name:
/// A closed (m b p); B slightly open, clenched (most consonants: s z k g h y); C open
/// (e ı i); D wide open (a); E slightly rounded (o ö); F puckered (u ü, ş ç c j); G teeth
/// on the lower lip (f v); H tongue up (t d n l r); X idle (rest and both pause shapes).
/// std::nullopt for a name the bundled database does not have.
std::optional<char> rhubarbShapeOf(std::string_view letterShape);

/// Times in Rhubarb's precision: rounded to the centisecond.
double roundToCentiseconds(double sec);

/// The cues of a timeline: each keyframe shows its shape (rhubarbShapeOf of the letter's
/// database shape; a ğ keeps the shape before; a letter whose shape is not in the table
/// B; rest and pauses X) from its time to the next keyframe's, the last one to the end of
/// the timeline. Times are rounded to the centisecond, spans that round to nothing are
/// dropped and neighbours with the same shape merged, so the cues are sorted, contiguous
/// (each end is the next start), change shape at every cue and cover 0 to
/// roundToCentiseconds(timeline.durationSec()).
std::vector<MouthCue> mouthCues(const anim::Timeline& timeline, const anim::LetterDatabase& letters);

/// Rhubarb's TSV: one `start<TAB>value` line per cue (two decimals), then the end time
/// with X.
std::string cuesTsv(const std::vector<MouthCue>& cues);

/// Rhubarb's JSON: {"metadata": {"soundFile", "duration"}, "mouthCues": [{"start", "end",
/// "value"}, …]}, times with two decimals. `soundFile` is "" when there is no audio.
std::string cuesJson(const std::vector<MouthCue>& cues, double durationSec, const std::string& soundFile);

/// The 1-based frame at `fps` that shows time `sec` (a centisecond time, as the cues'):
/// 1 + floor(fps · sec), as Rhubarb's DAT exporter numbers them.
int datFrameOf(double sec, double fps);

/// Rhubarb's DAT for Moho (its `--datUsePrestonBlair` off): "MohoSwitch1", then one
/// `frame shape` line per cue at its start's frame (datFrameOf; a cue that starts in a
/// frame already given a shape is left out, as Rhubarb does), shapes by
/// their letters A–H and X, then X at the end's frame (one past the last line's when they
/// coincide).
std::string cuesDat(const std::vector<MouthCue>& cues, double fps);

/// Writes the cues to `path` in the format of its extension (cueFormatOf), atomically
/// (core::writeFileAtomically); `fps` numbers the frames of a DAT file. core::InputError
/// for another extension, core::IoError when the file cannot be written.
void writeCues(const std::filesystem::path& path, const std::vector<MouthCue>& cues,
               double durationSec, const std::string& soundFile = {}, double fps = 25.0);

}  // namespace faceanim::output
