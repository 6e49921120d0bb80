#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "core/source_loc.h"
#include "text/parser.h"

namespace faceanim::anim {

/// The key of an expression table that sets the jaw opening in degrees instead of a
/// muscle ("jaw_deg = 12" in [SURPRISE.max]: the dropped jaw of surprise). It follows
/// the same degree interpolation as a contraction; the frame rule (speech.h) decides
/// when it may open the mouth.
inline constexpr std::string_view kExpressionJawKey = "jaw_deg";
/// The largest jaw opening an expression table may ask for, degrees.
inline constexpr float kMaxExpressionJawDeg = 30.0f;

/// The largest expression database faceanim reads: 1 MiB (data/expressions.toml is
/// 11 KB). A larger one is a located "file is too large" error.
inline constexpr std::size_t kMaxExpressionsBytes = std::size_t{1} << 20;
/// The keys of an expression table that set the eyelids of both eyes instead of a
/// muscle, −1..1 as core::FaceState::Lids ("upper_lid = 0.8": the raised lids of
/// SURPRISE, AU5; "lower_lid = 0.6": the narrowed eyes of HAPPINESS, AU6/AU7;
/// upper_lid −1 shuts the eyes, AU43). Interpolated over the degrees like a
/// contraction; the frame rule adds them to the letter's and clamps.
inline constexpr std::string_view kExpressionUpperLidKey = "upper_lid";
inline constexpr std::string_view kExpressionLowerLidKey = "lower_lid";

/// Whether a key of an expression table names a rig parameter (jaw, lids) rather than
/// a muscle.
bool isRigParameterKey(std::string_view key);

/// One muscle's contraction in an expression table, with where the file sets it.
struct MuscleValue {
  std::string muscle;        ///< a face muscle name, e.g. "zygomatic_major_l"
  float contraction = 0.0f;  ///< 0..1
  core::SourceLoc loc;
};

/// A facial expression of the database (paper section 6): muscle vectors at its
/// minimum (degree 1) and maximum (degree `degrees`) intensity.
struct Expression {
  std::string name;         ///< upper case, e.g. "SMILE"
  std::string description;
  int degrees = 1;          ///< number of degrees; tags use levels 1..degrees
  std::vector<MuscleValue> atMin;  ///< contractions at degree 1
  std::vector<MuscleValue> atMax;  ///< contractions at degree `degrees`
  core::SourceLoc loc;      ///< the [NAME] table

  /// The contraction of one muscle at a fractional degree (paper section 6: "linearly
  /// interpolate between these two values for the intermediate intensity levels"):
  ///   degree ≤ 0:            0 (off)
  ///   0 < degree < 1:        degree · min      (fading in from nothing to degree 1)
  ///   1 ≤ degree ≤ degrees:  min + (degree − 1)/(degrees − 1) · (max − min)
  ///   degree > degrees:      max
  /// With degrees == 1 the only degree is the maximum. Muscles missing from a table
  /// count as 0 there.
  float contraction(std::string_view muscle, double degree) const;

  /// Every muscle the expression moves, with its contraction at `degree` (without the
  /// jaw_deg and lid entries).
  std::map<std::string, float> musclesAt(double degree) const;

  /// The jaw opening the expression asks for at `degree` (its jaw_deg entries
  /// interpolated like a contraction), 0 when it sets none.
  float jawDegAt(double degree) const { return contraction(kExpressionJawKey, degree); }
  /// The upper / lower lid values the expression asks for at `degree` (−1..1), 0 when
  /// it sets none.
  float upperLidAt(double degree) const { return contraction(kExpressionUpperLidKey, degree); }
  float lowerLidAt(double degree) const { return contraction(kExpressionLowerLidKey, degree); }
};

/// The expression database, `data/expressions.toml` (documented in that file).
class ExpressionDatabase {
 public:
  /// Parses the TOML text of a database. Every problem goes to `diags` as
  /// "file:line:column: error: ..." (TOML syntax, unknown keys, wrong types, values out
  /// of range, missing keys, bad or duplicate names); the result is unusable when
  /// diags.hasErrors().
  static ExpressionDatabase parse(std::string_view tomlText, const std::string& fileName,
                                  core::Diagnostics& diags);

  /// Reads and parses a file: core::IoError when it cannot be read or is not a regular
  /// file, core::InputError carrying all the diagnostics when it is invalid or larger
  /// than kMaxExpressionsBytes.
  static ExpressionDatabase load(const std::filesystem::path& path);

  /// core::dataDir() / "expressions.toml".
  static std::filesystem::path defaultPath();

  const std::vector<Expression>& expressions() const { return expressions_; }
  const std::string& fileName() const { return fileName_; }

  /// The expression with this name (case-insensitive), or nullptr.
  const Expression* find(std::string_view name) const;

  /// Names and numbers of degrees, for the text parser.
  text::ExpressionCatalogue catalogue() const;

  /// Reports, as errors with their file location, every muscle name the database uses
  /// that the face does not have (with a "did you mean" when one is close).
  void validateMuscles(const std::vector<std::string>& faceMuscleNames,
                       core::Diagnostics& diags) const;

  /// Contractions of an expression at a fractional degree (Expression::musclesAt);
  /// empty for an unknown name.
  std::map<std::string, float> musclesAt(std::string_view name, double degree) const;

 private:
  std::string fileName_;
  std::string text_;  ///< the file's text, for caret lines in later messages
  std::vector<Expression> expressions_;
};

}  // namespace faceanim::anim
