// `faceanim say --export-obj DIR` end to end: ten frames of the paper's example as an
// OBJ sequence that parses back with one topology, frames equal to `faceanim pose`'s
// OBJ for the same state, and states.json naming every muscle (docs/mesh_sequence.md).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "face/face_io.h"
#include "run.h"

namespace {

namespace fs = std::filesystem;
namespace face = faceanim::face;

using e2e::kBin;
using e2e::kSource;

int run(const std::string& args) {
  const std::string cmd = kBin + " " + args + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

using e2e::readBytes;

/// The OBJ text without its `mtllib` line (the only line naming the material file).
std::string withoutMtllib(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (l.rfind("mtllib ", 0) != 0) out += l + "\n";
  return out;
}

struct ParsedObj {
  size_t vertices = 0, normals = 0, faces = 0;
  std::string mtllib;
  bool indicesInRange = true;
};

/// A small OBJ reader, as a mesh-sequence importer reads our files: counts `v`, `vn`
/// and `f` and checks every `f a//a b//b c//c` index against the vertex count.
ParsedObj parseObj(const std::string& text) {
  ParsedObj o;
  std::vector<std::array<long, 3>> faces;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    std::istringstream ls(l);
    std::string tag;
    ls >> tag;
    if (tag == "v") ++o.vertices;
    if (tag == "vn") ++o.normals;
    if (tag == "mtllib") ls >> o.mtllib;
    if (tag == "f") {
      std::array<long, 3> f{};
      for (long& i : f) {
        std::string corner;
        ls >> corner;
        const size_t slash = corner.find("//");
        i = std::stol(corner.substr(0, slash));
        if (slash == std::string::npos || corner.substr(slash + 2) != corner.substr(0, slash))
          o.indicesInRange = false;  // position and normal index differ: not ours
      }
      faces.push_back(f);
    }
  }
  o.faces = faces.size();
  for (const auto& f : faces)
    for (long i : f) o.indicesInRange = o.indicesInRange && i >= 1 && static_cast<size_t>(i) <= o.vertices;
  return o;
}

class MeshSequence : public ::testing::Test {
 protected:
  static fs::path tmp(const std::string& name) {
    return fs::temp_directory_path() / ("faceanim_meshseq_" + std::to_string(::getpid()) + "_" + name);
  }
  /// Ten frames of the paper's example with their meshes (shared by the tests).
  static const fs::path& meshes() {
    static const fs::path dir = [] {
      fs::remove_all(tmp("frames"));
      fs::remove_all(tmp("meshes"));
      const int code = run("say " + (kSource / "examples/paper.txt").string() + " -o " + tmp("frames").string() +
                           " --frames 1-10 --still --size 64x48 --spp 1 --quiet --export-obj " +
                           tmp("meshes").string());
      EXPECT_EQ(code, 0);
      return tmp("meshes");
    }();
    return dir;
  }
  static nlohmann::json states() { return nlohmann::json::parse(readBytes(meshes() / "states.json")); }
};

TEST_F(MeshSequence, TenFramesLoadWithOneTopology) {
  const fs::path dir = meshes();
  ASSERT_TRUE(fs::exists(dir / "face.mtl"));
  EXPECT_NE(readBytes(dir / "face.mtl").find("newmtl lips"), std::string::npos);
  const ParsedObj first = parseObj(readBytes(dir / "frame_00001.obj"));
  EXPECT_GT(first.vertices, 1000u);
  EXPECT_GT(first.faces, 1000u);
  size_t objs = 0;
  for (const auto& e : fs::directory_iterator(dir)) objs += e.path().extension() == ".obj";
  EXPECT_EQ(objs, 10u);  // the --frames range, nothing else; no temporaries either
  for (int i = 1; i <= 10; ++i) {
    const std::string number = (i < 10 ? "0000" : "000") + std::to_string(i);
    SCOPED_TRACE(number);
    EXPECT_TRUE(fs::exists(tmp("frames") / ("frame_" + number + ".png")));  // numbered like the images
    const ParsedObj o = parseObj(readBytes(dir / ("frame_" + number + ".obj")));
    EXPECT_EQ(o.mtllib, "face.mtl");
    EXPECT_EQ(o.vertices, first.vertices);
    EXPECT_EQ(o.normals, first.vertices);
    EXPECT_EQ(o.faces, first.faces);
    EXPECT_TRUE(o.indicesInRange);
  }
  // The face-index lines are the same in every frame: the same topology, in the same order.
  auto faceLines = [](const std::string& text) {
    std::istringstream in(text);
    std::string out;
    for (std::string l; std::getline(in, l);)
      if (l[0] != 'v') out += l + "\n";
    return out;
  };
  EXPECT_EQ(faceLines(readBytes(dir / "frame_00001.obj")), faceLines(readBytes(dir / "frame_00010.obj")));
  EXPECT_NE(readBytes(dir / "frame_00001.obj"), readBytes(dir / "frame_00010.obj"));  // the face moved
}

TEST_F(MeshSequence, StatesNameEveryMuscle) {
  const nlohmann::json s = states();
  const face::Face face = face::loadFace(face::defaultFacePath());
  EXPECT_EQ(s["version"], 1);
  EXPECT_EQ(s["muscles"].get<std::vector<std::string>>(), face.muscleNames());
  const nlohmann::json timing = nlohmann::json::parse(readBytes(tmp("frames") / "timing.json"));
  ASSERT_EQ(s["frame_count"], timing["frame_count"]);
  ASSERT_EQ(s["frames"].size(), timing["frames"].size());  // every frame of the text, as timing.json
  for (const nlohmann::json& f : s["frames"]) {
    ASSERT_EQ(f["muscles"].size(), face.muscles.size());
    for (const std::string& name : face.muscleNames()) EXPECT_TRUE(f["muscles"].contains(name)) << name;
    for (const char* key : {"jaw_deg", "lip_seal"}) EXPECT_TRUE(f[key].is_number()) << key;
    EXPECT_TRUE(f["gaze"]["yaw_deg"].is_number());
    EXPECT_TRUE(f["lids"]["right"]["upper"].is_number());
    EXPECT_TRUE(f["lids"]["left"]["lower"].is_number());
    EXPECT_TRUE(f["head"]["roll_deg"].is_number());
    EXPECT_TRUE(f["tongue"]["back"].is_number());
  }
  EXPECT_EQ(s["frames"][0]["file"], "frame_00001.obj");
  EXPECT_EQ(s["frames"][9]["time_s"], timing["frames"][9]["time_s"]);
}

/// Frame N's OBJ is `faceanim pose --export-obj` of frame N's state as states.json gives it.
TEST_F(MeshSequence, FramesEqualPoseOfTheirState) {
  const nlohmann::json s = states();
  auto num = [](const nlohmann::json& v) { return v.dump(); };  // exact: a float's value as a double
  int compared = 0, moving = 0;
  for (int i = 1; i <= 10; ++i) {
    const nlohmann::json& f = s["frames"][static_cast<size_t>(i - 1)];
    // pose sets both eyes' lids alike (as they are with --still).
    if (f["lids"]["right"] != f["lids"]["left"]) continue;
    std::string args = "pose";
    for (const auto& [name, c] : f["muscles"].items()) args += " --muscle=" + name + "=" + num(c);
    args += " --jaw=" + num(f["jaw_deg"]);
    args += " --gaze=" + num(f["gaze"]["yaw_deg"]) + "," + num(f["gaze"]["pitch_deg"]);
    args += " --lids=" + num(f["lids"]["right"]["upper"]) + "," + num(f["lids"]["right"]["lower"]);
    args += " --head=" + num(f["head"]["yaw_deg"]) + "," + num(f["head"]["pitch_deg"]) + "," +
            num(f["head"]["roll_deg"]);
    args += " --tongue=" + num(f["tongue"]["tip"]) + "," + num(f["tongue"]["back"]);
    args += " --lip-seal=" + num(f["lip_seal"]);
    const fs::path obj = tmp("pose.obj");
    ASSERT_EQ(run(args + " --export-obj " + obj.string()), 0) << args;
    EXPECT_EQ(withoutMtllib(readBytes(obj)), withoutMtllib(readBytes(meshes() / f["file"].get<std::string>())))
        << "frame " << i;
    ++compared;
    moving += f["jaw_deg"] != 0.0;
    fs::remove(obj);
    fs::remove(tmp("pose.mtl"));
  }
  EXPECT_EQ(compared, 10);
  EXPECT_NE(run("pose --lip-seal 1.5 --export-obj " + tmp("bad.obj").string()), 0);  // outside 0..1
  EXPECT_GE(moving, 1);  // not only the rest face
}

TEST_F(MeshSequence, EarlierMeshesAreKeptUnlessOverwriteIsGiven) {
  meshes();
  const std::string again = "say " + (kSource / "examples/paper.txt").string() + " -o " + tmp("frames2").string() +
                            " --frames 1-2 --still --size 32x24 --spp 1 --quiet --export-obj " +
                            meshes().string();
  fs::remove_all(tmp("frames2"));
  EXPECT_NE(run(again), 0);
  EXPECT_FALSE(fs::exists(tmp("frames2") / ".faceanim-run.json"));  // refused before anything was written
  EXPECT_TRUE(fs::exists(meshes() / "frame_00010.obj"));
}

}  // namespace
