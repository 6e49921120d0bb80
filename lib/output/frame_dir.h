#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace faceanim::output {

/// The sidecar's file name in an output folder.
inline constexpr std::string_view kSidecarName = "timing.json";
/// Our record of a run in progress (its settings), written before the first frame and
/// removed once timing.json is in place; `--resume` reads it after an interruption.
inline constexpr std::string_view kRunRecordName = ".faceanim-run.json";

/// The speech audio `say --audio` writes beside the frames (before the sidecar).
inline constexpr std::string_view kAudioName = "speech.wav";

/// True for the names `say` writes frames under: "frame_" + at least 5 digits +
/// ".png" or ".exr" (output::frameFileName's pattern).
bool isFrameFileName(std::string_view name);
/// The number in a frame file name, or -1 when it is not one.
int frameIndexOf(std::string_view name);
/// True for our temporary files (core::temporaryPathFor's names): a hidden one ending in
/// ".tmp" of a frame (".frame_00001.png.<pid>-<random>.tmp"), the sidecar
/// (".timing.json.….tmp"), the run record ("..faceanim-run.json.….tmp") or the audio
/// (".speech.wav.….tmp"); also an earlier version's "frame_00001.png.tmp".
bool isOurTempFileName(std::string_view name);

/// What an output folder holds of ours. Nothing else in it is ever touched.
struct OutputDirContents {
  bool exists = false;
  std::vector<std::filesystem::path> frames;  ///< frame files, sorted by name
  std::vector<std::filesystem::path> temps;   ///< our temporary files
  bool hasSidecar = false;
  bool hasRunRecord = false;
  bool hasAudio = false;  ///< kAudioName
  /// Folders, symlinks and other non-regular entries under a frame name or one of our
  /// file names: never ours, never touched, but in the way of the files a run writes.
  std::vector<std::filesystem::path> inTheWay;
  /// True when the folder holds output of an earlier run (frames, sidecar, audio or
  /// record): a speech.wav alone may be the user's, so it is never overwritten unasked.
  bool hasEarlierRun() const { return !frames.empty() || hasSidecar || hasRunRecord || hasAudio; }
};

/// Lists our files in `dir` (which need not exist). core::IoError when it cannot be read
/// or is not a folder.
OutputDirContents scanOutputDir(const std::filesystem::path& dir);

/// What to do with the output of an earlier run.
enum class ExistingOutput { kRefuse, kOverwrite, kResume };

/// Gets `dir` ready for a run, before any frame is written. First it checks, changing
/// nothing: a folder, symlink or other non-regular entry under a name the run writes
/// (a frame up to `frameCount`, timing.json, speech.wav, the run record) throws
/// core::InputError naming it. Then:
///  - creates `dir` if needed;
///  - kRefuse: when it holds an earlier run's output, throws core::InputError saying so
///    (use --overwrite or --resume);
///  - kOverwrite: deletes our frames, sidecar, audio and run record (nothing else);
///  - kResume: compares `settings` with the earlier run's (timing.json's or the run
///    record's "settings"); throws core::InputError naming the settings that differ,
///    or when there is no record of the earlier run. Frames numbered beyond `frameCount`
///    are an error. Returns the indices (1-based) of the frames already there that
///    `isComplete` accepts (output::isCompleteFrame; every regular frame file when it is
///    empty), which the caller skips; the others it renders again.
///  - removes stale temporary files of ours (core::removeStaleTemporary): those of a
///    live run sharing the folder are locked and stay.
/// Finally writes the run record with `settings`. Returns the frames to skip (empty
/// unless resuming).
std::set<int> prepareOutputDir(
    const std::filesystem::path& dir, ExistingOutput policy, const nlohmann::json& settings,
    int frameCount, const std::function<bool(const std::filesystem::path&)>& isComplete = {});

/// Removes our stale temporary files from `dir` (after an interruption or an error):
/// those no live writer holds locked, so another run's in-flight frames stay; never throws.
void removeOurTempFiles(const std::filesystem::path& dir) noexcept;

/// Removes the run record once the sidecar is in place; never throws.
void removeRunRecord(const std::filesystem::path& dir) noexcept;

}  // namespace faceanim::output
