#pragma once
// `say --export-obj DIR`: one OBJ per frame, one shared material library and the face
// state of every frame (docs/mesh_sequence.md).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "anim/speech_track.h"
#include "deform/pose.h"
#include "face/face.h"
#include "output/frame_dir.h"
#include "output/sidecar.h"

namespace faceanim::output {

/// The material library every OBJ of a sequence references (`mtllib face.mtl`).
inline constexpr std::string_view kSequenceMtlName = "face.mtl";
/// The per-frame face states beside the OBJs.
inline constexpr std::string_view kStatesName = "states.json";
/// The schema version written into states.json ("version").
inline constexpr int kStatesVersion = 1;

/// True for a sequence's OBJ names: "frame_" + at least 5 digits + ".obj".
bool isMeshFrameFileName(std::string_view name);

/// Gets `dir` ready for a mesh sequence, before anything is written into it: creates it
/// if needed; when it holds OBJ frames or states.json of an earlier run, kRefuse throws
/// core::InputError (use --overwrite or --resume), kOverwrite deletes them (nothing
/// else), kResume keeps them. Call it before output::prepareOutputDir, so that a refusal
/// leaves nothing behind.
void prepareMeshDir(const std::filesystem::path& dir, ExistingOutput policy);

/// Writes DIR/face.mtl (output::mtlText), atomically.
void writeSequenceMtl(const std::filesystem::path& dir);

/// Writes DIR/frame_NNNNN.obj (numbered as output::frameFileName numbers the images)
/// for `pose`: output::objText with `mtllib face.mtl`, atomically (temporary + rename).
/// Every frame has the same vertices and faces in the same order.
void writeMeshFrame(const std::filesystem::path& dir, int index1Based, int frameCount, const face::Face& face,
                    const deform::Pose& pose);

/// The states.json document: version, fps, frame_count, face, muscles (the face's muscle
/// names in rig order) and one entry per frame: index, file (its OBJ), time_s, muscles
/// (NAME → contraction), jaw_deg, gaze {yaw_deg, pitch_deg}, lids {right, left} each
/// {upper, lower}, head {yaw_deg, pitch_deg, roll_deg}, tongue {tip, back}, lip_seal.
/// The numbers are those deform::deform applies (deform::clampState of the frame's
/// state), as floats converted exactly: `faceanim pose` given them deforms the same mesh.
nlohmann::json statesJson(const face::Face& face, const anim::SpeechTrack& track);

/// Writes dir/states.json: the bytes of statesJson for the `count` frames `frameAt`
/// gives (at `fps`), streamed one frame at a time (writeJsonStreamed).
void writeStates(const std::filesystem::path& dir, const face::Face& face, int count, double fps,
                 const FrameAt& frameAt);

}  // namespace faceanim::output
