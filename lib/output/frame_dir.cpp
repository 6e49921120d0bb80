#include "output/frame_dir.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <system_error>

#include "core/error.h"
#include "core/file_io.h"
#include "output/sidecar.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string differences(const nlohmann::json& was, const nlohmann::json& now) {
  std::string out;
  for (auto it = now.begin(); it != now.end(); ++it) {
    const auto old = was.find(it.key());
    if (old == was.end() || *old != it.value()) {
      out += fmt::format("\n  {}: was {}, now {}", it.key(), old == was.end() ? "(absent)" : old->dump(),
                         it.value().dump());
    }
  }
  for (auto it = was.begin(); it != was.end(); ++it) {
    if (!now.contains(it.key())) out += fmt::format("\n  {}: was {}, now (absent)", it.key(), it.value().dump());
  }
  return out;
}

}  // namespace

int frameIndexOf(std::string_view name) {
  constexpr std::string_view kPrefix = "frame_";
  if (name.substr(0, kPrefix.size()) != kPrefix) return -1;
  if (!endsWith(name, ".png") && !endsWith(name, ".exr")) return -1;
  const std::string_view digits = name.substr(kPrefix.size(), name.size() - kPrefix.size() - 4);
  if (digits.size() < 5 || digits.size() > 9) return -1;
  int value = 0;
  for (char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
    value = value * 10 + (c - '0');
  }
  return value;
}

bool isFrameFileName(std::string_view name) { return frameIndexOf(name) >= 0; }

bool isOurTempFileName(std::string_view name) {
  if (!endsWith(name, ".tmp")) return false;
  // Earlier versions' frame temporary: "frame_00001.png.tmp".
  if (isFrameFileName(name.substr(0, name.size() - 4))) return true;
  if (name.size() < 6 || name[0] != '.') return false;
  // core::temporaryPathFor's: ".frame_00001.png.<pid>-<random>.tmp", ".timing.json.….tmp",
  // "..faceanim-run.json.….tmp" (the record's name starts with a dot itself), ".speech.wav.….tmp".
  const std::string_view inner = name.substr(1);
  auto startsWith = [&](std::string_view prefix) {
    return inner.size() > prefix.size() && inner.substr(0, prefix.size()) == prefix &&
           inner[prefix.size()] == '.';
  };
  // (".frame_" also covers --export-obj's ".frame_00001.obj.….tmp".)
  return inner.substr(0, 6) == "frame_" || startsWith(kSidecarName) || startsWith(kAudioName) ||
         startsWith(kRunRecordName);
}

OutputDirContents scanOutputDir(const fs::path& dir) {
  OutputDirContents c;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (ec || !fs::exists(st)) return c;
  if (!fs::is_directory(st)) throw core::IoError(fmt::format("{} exists and is not a folder", dir.string()));
  c.exists = true;
  fs::directory_iterator it(dir, ec);
  if (ec) throw core::IoError(fmt::format("cannot read the folder {}: {}", dir.string(), ec.message()));
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    std::error_code fec;
    // Not followed: a symlink is never ours, even to a regular file.
    const bool regular = e.is_regular_file(fec) && !e.is_symlink(fec);
    if (!regular) {
      // Folders and links of the user's are never touched; under a name `say` writes
      // they are in the way (prepareOutputDir refuses them).
      if (isFrameFileName(name) || name == kSidecarName || name == kRunRecordName ||
          name == kAudioName) {
        c.inTheWay.push_back(e.path());
      }
      continue;
    }
    if (isFrameFileName(name)) {
      c.frames.push_back(e.path());
    } else if (isOurTempFileName(name)) {
      c.temps.push_back(e.path());
    } else if (name == kSidecarName) {
      c.hasSidecar = true;
    } else if (name == kRunRecordName) {
      c.hasRunRecord = true;
    } else if (name == kAudioName) {
      c.hasAudio = true;
    }
  }
  std::sort(c.frames.begin(), c.frames.end());
  std::sort(c.temps.begin(), c.temps.end());
  std::sort(c.inTheWay.begin(), c.inTheWay.end());
  return c;
}

void removeOurTempFiles(const fs::path& dir) noexcept {
  try {
    for (const fs::path& p : scanOutputDir(dir).temps) core::removeStaleTemporary(p);
  } catch (...) {
  }
}

void removeRunRecord(const fs::path& dir) noexcept {
  std::error_code ec;
  fs::remove(dir / kRunRecordName, ec);
}

std::set<int> prepareOutputDir(const fs::path& dir, ExistingOutput policy,
                               const nlohmann::json& settings, int frameCount,
                               const std::function<bool(const fs::path&)>& isComplete) {
  const OutputDirContents c = scanOutputDir(dir);
  std::set<int> skip;
  const std::string where = dir.string();
  // Everything is checked before anything is deleted or written.
  for (const fs::path& p : c.inTheWay) {
    const std::string name = p.filename().string();
    const int index = frameIndexOf(name);
    if (isFrameFileName(name) && (index < 1 || index > frameCount))
      continue;  // not a name this run writes
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    const char* what = fs::is_symlink(st)     ? "a symbolic link"
                       : fs::is_directory(st) ? "a folder"
                                              : "not a regular file";
    throw core::InputError(fmt::format(
        "{}: error: {} is {}, not faceanim's, in the way of a file this run writes; move it away "
        "(nothing was changed)",
        where, name, what));
  }
  if (!c.exists) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw core::IoError(fmt::format("cannot create the output folder {}: {}", where, ec.message()));
  }

  if (c.hasEarlierRun()) {
    switch (policy) {
      case ExistingOutput::kRefuse: {
        std::string what = c.frames.empty()
                               ? std::string("the output of an earlier run")
                               : fmt::format("{} frame{} of an earlier run ({}{})", c.frames.size(),
                                             c.frames.size() == 1 ? "" : "s", c.frames.front().filename().string(),
                                             c.frames.size() > 1 ? " …" : "");
        throw core::InputError(fmt::format(
            "{}: error: the output folder holds {}; use --overwrite to replace it, or --resume to "
            "complete an interrupted run (files that are not faceanim's are never touched)",
            where, what));
      }
      case ExistingOutput::kOverwrite: {
        std::vector<fs::path> remove = c.frames;
        if (c.hasSidecar) remove.push_back(dir / kSidecarName);
        if (c.hasRunRecord) remove.push_back(dir / kRunRecordName);
        if (c.hasAudio) remove.push_back(dir / kAudioName);
        for (const fs::path& p : remove) {
          std::error_code ec;
          fs::remove(p, ec);
          if (ec) throw core::IoError(fmt::format("cannot remove {}: {}", p.string(), ec.message()));
        }
        break;
      }
      case ExistingOutput::kResume: {
        std::optional<nlohmann::json> was;
        if (c.hasRunRecord) was = readRunSettings(dir / kRunRecordName);
        if (!was && c.hasSidecar) was = readRunSettings(dir / kSidecarName);
        if (!was) {
          throw core::InputError(fmt::format(
              "{}: error: cannot resume: the folder holds no readable record of the earlier run's settings "
              "({} or {}); use --overwrite to start again",
              where, kRunRecordName, kSidecarName));
        }
        if (*was != settings) {
          throw core::InputError(fmt::format(
              "{}: error: cannot resume: the earlier run used other settings; use --overwrite to start "
              "again, or repeat the earlier options:{}",
              where, differences(*was, settings)));
        }
        for (const fs::path& p : c.frames) {
          const int index = frameIndexOf(p.filename().string());
          if (index < 1 || index > frameCount) {
            throw core::InputError(fmt::format(
                "{}: error: cannot resume: {} is not a frame of this run (it has {} frames); use --overwrite",
                where, p.filename().string(), frameCount));
          }
          // A frame cut short (an older version on a full disk) or damaged is rendered again.
          if (!isComplete || isComplete(p)) skip.insert(index);
        }
        break;
      }
    }
  }
  // Only stale temporaries: another run sharing the folder holds its own locked.
  for (const fs::path& p : c.temps) core::removeStaleTemporary(p);

  nlohmann::json rec;
  rec["settings"] = settings;
  rec["note"] = "faceanim's record of a run in progress; `faceanim say --resume` reads it";
  writeJsonAtomically(dir / kRunRecordName, rec);
  return skip;
}

}  // namespace faceanim::output
