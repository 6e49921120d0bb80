#include "output/mesh_sequence.h"

#include <fmt/format.h>

#include <cctype>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "deform/deform.h"
#include "output/image_writer.h"
#include "output/obj.h"
#include "output/sidecar.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

nlohmann::json lidsJson(const core::FaceState::Lids& l) { return {{"upper", l.upper}, {"lower", l.lower}}; }

}  // namespace

bool isMeshFrameFileName(std::string_view name) {
  constexpr std::string_view kPrefix = "frame_", kExt = ".obj";
  if (name.size() < kPrefix.size() + 5 + kExt.size() || name.substr(0, kPrefix.size()) != kPrefix ||
      name.substr(name.size() - kExt.size()) != kExt)
    return false;
  const std::string_view digits = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kExt.size());
  if (digits.size() > 9) return false;
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

void prepareMeshDir(const fs::path& dir, ExistingOutput policy) {
  const std::string where = dir.string();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!ec && fs::exists(st) && !fs::is_directory(st))
    throw core::IoError(fmt::format("{} exists and is not a folder", where));
  std::vector<fs::path> ours;
  if (!ec && fs::exists(st)) {
    fs::directory_iterator it(dir, ec);
    if (ec) throw core::IoError(fmt::format("cannot read the folder {}: {}", where, ec.message()));
    for (const fs::directory_entry& e : it) {
      const std::string name = e.path().filename().string();
      std::error_code fec;
      if (e.is_regular_file(fec) && (isMeshFrameFileName(name) || name == kStatesName)) ours.push_back(e.path());
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw core::IoError(fmt::format("cannot create the mesh folder {}: {}", where, ec.message()));
  }
  if (ours.empty() || policy == ExistingOutput::kResume) return;
  if (policy == ExistingOutput::kRefuse) {
    throw core::InputError(fmt::format(
        "{}: error: the --export-obj folder holds OBJ frames or {} of an earlier run; use --overwrite to "
        "replace them, or --resume to complete an interrupted run",
        where, kStatesName));
  }
  for (const fs::path& p : ours) {
    fs::remove(p, ec);
    if (ec) throw core::IoError(fmt::format("cannot remove {}: {}", p.string(), ec.message()));
  }
}

void writeSequenceMtl(const fs::path& dir) { core::writeFileAtomically(dir / kSequenceMtlName, mtlText()); }

void writeMeshFrame(const fs::path& dir, int index1Based, int frameCount, const face::Face& face,
                    const deform::Pose& pose) {
  core::writeFileAtomically(dir / frameFileName(index1Based, frameCount, "obj"),
                            objText(face, pose, std::string(kSequenceMtlName)));
}

namespace {

/// One frame's entry in states.json's frames[] (`index` 1-based, of `count`).
nlohmann::json stateJson(const face::Face& face, const std::vector<std::string>& names,
                         const anim::SpeechFrame& f, int index, int count) {
  const core::FaceState s = deform::clampState(face, f.state);
  nlohmann::json muscles = nlohmann::json::object();
  for (size_t m = 0; m < names.size(); ++m)
    muscles[names[m]] = m < s.contractions.size() ? s.contractions[m] : 0.0f;
  return {
      {"index", index},
      {"file", frameFileName(index, count, "obj")},
      {"time_s", f.timeSec},
      {"muscles", std::move(muscles)},
      {"jaw_deg", s.jawDeg},
      {"gaze", {{"yaw_deg", s.gazeDeg.x}, {"pitch_deg", s.gazeDeg.y}}},
      {"lids", {{"right", lidsJson(s.lids[0])}, {"left", lidsJson(s.lids[1])}}},
      {"head", {{"yaw_deg", s.headDeg.x}, {"pitch_deg", s.headDeg.y}, {"roll_deg", s.headDeg.z}}},
      {"tongue", {{"tip", s.tongue.tip}, {"back", s.tongue.back}}},
      {"lip_seal", s.lipSeal}};
}

/// Everything of states.json but its frames.
nlohmann::json statesHead(const face::Face& face, const std::vector<std::string>& names, int count,
                          double fps) {
  return {{"version", kStatesVersion},
          {"fps", fps},
          {"frame_count", count},
          {"face", face.name},
          {"muscles", names}};
}

}  // namespace

nlohmann::json statesJson(const face::Face& face, const anim::SpeechTrack& track) {
  const std::vector<std::string> names = face.muscleNames();
  const int count = static_cast<int>(track.frames.size());
  nlohmann::json doc = statesHead(face, names, count, track.fps);
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 1; i <= count; ++i)
    frames.push_back(stateJson(face, names, track.frames[static_cast<size_t>(i - 1)], i, count));
  doc["frames"] = std::move(frames);
  return doc;
}

void writeStates(const fs::path& dir, const face::Face& face, int count, double fps,
                 const FrameAt& frameAt) {
  const std::vector<std::string> names = face.muscleNames();
  writeJsonStreamed(dir / kStatesName, statesHead(face, names, count, fps), "frames", count,
                    [&](int i) { return stateJson(face, names, frameAt(i), i + 1, count); });
}

}  // namespace faceanim::output
