#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "anim/timing.h"
#include "core/source_loc.h"

namespace faceanim::anim {

/// What a data file may ask of one muscle: its name and the contraction range the rig
/// allows (face::Muscle::clampMin/clampMax). The list's order is the face's muscle
/// order, so an index into it is an index into core::FaceState::contractions.
struct MuscleLimit {
  std::string name;
  float minValue = 0.0f;
  float maxValue = 1.0f;
};

/// The rig as the animation databases see it: muscles and the jaw's range.
struct RigLimits {
  std::vector<MuscleLimit> muscles;
  float maxJawDeg = 30.0f;

  /// Index of a muscle by name, or -1.
  int find(std::string_view name) const;
};

/// The 34 muscle names of the paper's rig (4 orbicularis oris parts + 15 pairs), in the
/// order the default face lists them, each with the range 0..1 except the lower
/// orbicularis oris, -0.9..1 (it also pushes the lower lip back: f, v). For tests and for
/// checking a data file without loading a face.
RigLimits standardRig();

/// One mouth shape of the letter database (paper section 5.1: muscle contractions and a
/// jaw rotation angle), shared by the letters that look alike.
struct MouthShape {
  std::string name;
  std::string note;                 ///< the file's free-text description
  std::vector<float> contractions;  ///< one per RigLimits::muscles entry; unset ones are 0
  /// Per muscle: true when the shape marks it articulation-critical ("hold"): the
  /// shape's value wins over the expressions' (see speech.h for the rule).
  std::vector<bool> held;
  float jawDeg = 0.0f;
  /// 0..1: how much of the neighbouring sounds' shapes this one takes on
  /// (coarticulation: t d n l r k g h show the vowels around them; see speech_track.h).
  float coarticulation = 0.0f;
  /// 0..1 (key expression_jaw, default 1): the share of the expressions' jaw opening
  /// (SURPRISE's dropped jaw) this shape lets through; speech.h has the rule.
  float expressionJawShare = 1.0f;
  /// Key closure (default false): the lips close (b m p) or the lower lip rests on the
  /// upper teeth (f v). The timeline holds such a letter's shape for
  /// TimingModel::closureHoldSec, so that at 24 fps and up a frame always shows it.
  bool closure = false;
  /// Keys upper_lid / lower_lid (default 0): the eyelids the shape asks for, −1..1 as
  /// core::FaceState::Lids; the frame rule adds the expressions' and clamps.
  float upperLid = 0.0f;
  float lowerLid = 0.0f;
  /// Keys tongue_tip / tongue_back (default 0): the tongue the shape asks for, 0..1 as
  /// core::FaceState::Tongue (t d n l r tip 1, k g back 1, open vowels 0). The letter's
  /// own: expressions never move the tongue and coarticulation keeps it.
  float tongueTip = 0.0f;
  float tongueBack = 0.0f;
  /// Key lip_seal (default 0): the lips pressed together, 0..1 as core::FaceState::lipSeal
  /// (b m p 1, so they close with the jaw a few millimetres open). The letter's own, like
  /// the tongue.
  float lipSeal = 0.0f;
  core::SourceLoc loc;              ///< where the shape is defined
};

/// How fast the articulators move between two keyframes (the letter file's [speed]
/// table): the largest change of a channel per second of keyframe spacing, as a mean over
/// the move (the smooth in-between's peak is about twice that). A shape further from its
/// neighbour than the time between them allows is reached only partly — the undershoot
/// of fast speech (Lindblom 1963) — except on the channels the shape needs (see
/// keyframeShapes). 0 means no limit; a file without [speed] limits nothing.
struct ArticulatorSpeed {
  float jawDegPerSec = 0.0f;     ///< the jaw's turn
  float tonguePerSec = 0.0f;     ///< tongue tip and back, rig units (0..1) per second
  float lipSealPerSec = 0.0f;    ///< the lip seal, 0..1 per second
  float musclePerSec = 0.0f;     ///< each muscle's contraction per second
  bool operator==(const ArticulatorSpeed&) const = default;
};

/// What a letter shows on the face.
struct LetterEntry {
  /// Index into LetterDatabase::shapes(); -1 when the letter keeps the previous shape
  /// (Turkish ğ lengthens the vowel before it and has no shape of its own).
  int shape = -1;
  core::SourceLoc loc;
};

/// The largest letter database faceanim reads: 1 MiB (data/letters.toml is 17 KB).
inline constexpr std::size_t kMaxLettersBytes = std::size_t{1} << 20;

/// The letter database (data/letters.toml; its header documents the format).
class LetterDatabase {
 public:
  /// Reads and validates a letter file against a rig. Every problem (unknown key,
  /// unknown muscle, shape or letter, wrong type, value out of range, a missing letter
  /// or [timing] key) is collected and thrown together as core::InputError with
  /// file:line:column, as is a file over kMaxLettersBytes; a file that cannot be read
  /// or is not a regular file is a core::IoError.
  static LetterDatabase load(const std::filesystem::path& path, const RigLimits& rig);
  /// The same from text; `sourceName` names it in messages.
  static LetterDatabase parse(std::string_view text, const std::string& sourceName,
                              const RigLimits& rig);

  /// The shapes in the order of the file.
  const std::vector<MouthShape>& shapes() const { return shapes_; }
  /// Index of a shape by name, or -1.
  int findShape(std::string_view name) const;
  const MouthShape& shape(int index) const { return shapes_.at(static_cast<size_t>(index)); }

  /// The entry of a (lower-case Turkish) letter, or nullptr when the file has none.
  const LetterEntry* letter(char32_t c) const;
  /// Every letter of the file, in code point order.
  const std::map<char32_t, LetterEntry>& letters() const { return letters_; }

  /// The letters whose shape has closure = true, in code point order.
  std::u32string closureLetters() const;

  /// How long this database's sounds last at rate 1 (its [timing] table), with
  /// closureLetters() as TimingModel::closureLetters. Callers set only the rate.
  const TimingModel& timing() const { return timing_; }
  /// How fast its articulators move (its [speed] table; all 0 without one).
  const ArticulatorSpeed& speed() const { return speed_; }

  int restShape() const { return rest_; }        ///< the neutral mouth before and after speech
  int shortPauseShape() const { return shortPause_; }  ///< , ; : lips relaxing
  int longPauseShape() const { return longPause_; }    ///< . ? ! towards the neutral mouth

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<MouthShape> shapes_;
  std::map<char32_t, LetterEntry> letters_;
  TimingModel timing_;
  ArticulatorSpeed speed_;
  int rest_ = -1;
  int shortPause_ = -1;
  int longPause_ = -1;
};

/// dataDir()/letters.toml.
std::filesystem::path defaultLettersPath();

}  // namespace faceanim::anim
