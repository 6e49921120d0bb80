// End-to-end tests of the data files given on the command line (--scene, --face,
// --letters, --expressions) and of the input text read from a pipe: sizes are bounded,
// devices and FIFOs refused with one message, a bad rig reports its own error first,
// every message has exactly one "error:" prefix, and a bad numeric option says which
// values it takes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using e2e::kBin;
using e2e::kSource;
using CliResult = e2e::Run;
const auto& slurp = e2e::readBytes;
const std::string kSmall = " --size 16x12 --spp 1 --quiet";

/// How often `needle` occurs in `haystack`.
int count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (std::size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + 1))
    ++n;
  return n;
}

/// The lines of `text` that carry a message ("...: error: ..."), not the echoed source
/// line or its caret.
int errorLines(const std::string& text) {
  return count(text, ": error: ");
}

class DataFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("faceanim_data_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  /// Runs faceanim with `args` (already shell-quoted) under bash (for <(...)), with a
  /// time limit so that a hang fails instead of stalling the suite.
  CliResult faceanim(const std::string& args) const {
    const fs::path err = dir_ / "stderr";
    const std::string cmd = "cd '" + dir_.string() + "' && timeout 60 bash -c \"" + kBin + " " +
                            args + "\" 2>'" + err.string() + "' >/dev/null";
    CliResult r;
    r.code = e2e::exitCode(std::system(cmd.c_str()));
    r.err = slurp(err);
    return r;
  }

  /// The bundled rig with its `geometry` line replaced by `line` (or removed when empty),
  /// in a folder of its own.
  fs::path rigWithGeometry(const std::string& line) const {
    std::string rig = slurp(kSource / "data/face/rig.toml");
    const std::size_t at = rig.find("\ngeometry = ");
    EXPECT_NE(at, std::string::npos);
    const std::size_t end = rig.find('\n', at + 1);
    rig.replace(at + 1, end - at, line.empty() ? std::string() : line + "\n");
    const fs::path p = write("face/rig.toml", rig);
    fs::copy_file(kSource / "data/face/face.obj", dir_ / "face/face.obj");
    return p;
  }

  fs::path dir_;
};

TEST_F(DataFiles, DevZeroAsAnyDataFileIsRefusedWithOneMessage) {
  write("in.txt", "merhaba\n");
  for (const char* option : {"--scene", "--letters", "--expressions", "--face"}) {
    const CliResult r =
        faceanim(std::string("say in.txt -o out ") + option + " /dev/zero" + kSmall);
    EXPECT_EQ(r.code, 2) << option << ": " << r.err;
    EXPECT_EQ(
        r.err,
        "faceanim: error: cannot read /dev/zero: it is a character device (a data file must be a "
        "regular file)\n")
        << option;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << option;
  }
}

TEST_F(DataFiles, AFifoAsADataFileIsRefusedWithoutWaitingForAWriter) {
  write("in.txt", "merhaba\n");
  const fs::path fifo = dir_ / "scene.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliResult r = faceanim("say in.txt -o out --scene scene.fifo" + kSmall);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(
      r.err,
      "faceanim: error: cannot read scene.fifo: it is a FIFO (named pipe) (a data file must be a "
      "regular file)\n");
}

TEST_F(DataFiles, AnOversizedSceneIsALocatedError) {
  write("in.txt", "merhaba\n");
  // A valid scene padded with a comment past the 1 MiB limit.
  write("big.toml",
        slurp(kSource / "scenes/portrait.toml") + "#" + std::string(1 << 20, 'x') + "\n");
  const CliResult r = faceanim("say in.txt -o out --scene big.toml" + kSmall);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("big.toml:1:1: error: file is too large: "));
  EXPECT_THAT(r.err, HasSubstr("faceanim reads at most 1048576 bytes (1 MiB) of a scene file"));
  EXPECT_EQ(errorLines(r.err), 1) << r.err;
}

TEST_F(DataFiles, TheInputTextCanBeAPipeAndIsReadOnce) {
  // Before, say read the input again for its fingerprint, and the second read of a pipe
  // waited for ever.
  const CliResult r = faceanim("say <(printf 'ab') -o out --frames 1-1" + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "out/timing.json"));
  // The fingerprint is that of the bytes read: the same as for a file holding them.
  write("ab.txt", "ab");
  ASSERT_EQ(faceanim("say ab.txt -o file --frames 1-1" + kSmall).code, 0);
  const auto settings = [](const fs::path& p) {
    return nlohmann::json::parse(slurp(p))["settings"];
  };
  EXPECT_EQ(settings(dir_ / "out/timing.json")["input_fnv1a"],
            settings(dir_ / "file/timing.json")["input_fnv1a"]);
}

TEST_F(DataFiles, ARigSyntaxErrorIsTheOneMessage) {
  write("in.txt", "merhaba\n");
  write("face/rig.toml", "format = \"faceanim-face 1\"\ngeometry = [\n");
  const CliResult r = faceanim("say in.txt -o out --face face" + kSmall);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("face/rig.toml:"));
  EXPECT_THAT(r.err, Not(HasSubstr("no object")));
  EXPECT_EQ(errorLines(r.err), 1) << r.err;
}

TEST_F(DataFiles, ARigWithoutGeometrySaysSo) {
  write("in.txt", "merhaba\n");
  rigWithGeometry("");
  const CliResult r = faceanim("say in.txt -o out --face face" + kSmall);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("face/rig.toml:1:1: error: missing key \"geometry\""));
  EXPECT_EQ(errorLines(r.err), 1) << r.err;
}

TEST_F(DataFiles, ARigWhoseGeometryIsAFolderOrADeviceIsOneLocatedError) {
  write("in.txt", "merhaba\n");
  for (const char* geometry : {".", "/dev/zero"}) {
    rigWithGeometry(std::string("geometry = \"") + geometry + "\"");
    const CliResult r = faceanim("say in.txt -o out --face face" + kSmall);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("face/rig.toml:"));
    EXPECT_THAT(r.err, HasSubstr(std::string(": error: geometry = \"") + geometry + "\" is "));
    EXPECT_EQ(errorLines(r.err), 1) << r.err;
    fs::remove_all(dir_ / "face");
  }
}

TEST_F(DataFiles, ATomlSyntaxErrorSaysErrorOnce) {
  write("in.txt", "merhaba\n");
  write("bad.toml", "[image\nwidth = 10\n");
  const CliResult r = faceanim("say in.txt -o out --scene bad.toml" + kSmall);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("bad.toml:1:7: error: "));
  EXPECT_EQ(count(r.err, "rror"), 1)
      << r.err;  // neither "error: Error while ..." nor a second message
}

TEST_F(DataFiles, EveryNumericOptionNamesItsValuesInOurWords) {
  write("in.txt", "merhaba\n");
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"say in.txt -o out --spp 1.5",
       "faceanim say: error: --spp must be an integer from 1 to 1024, not \"1.5\""},
      {"say in.txt -o out --spp 0",
       "faceanim say: error: --spp must be an integer from 1 to 1024, not \"0\""},
      {"say in.txt -o out --threads x",
       "faceanim say: error: --threads must be an integer from 0 to 1024, not \"x\""},
      {"say in.txt -o out --fps abc",
       "faceanim say: error: --fps must be a number from 1 to 240, not \"abc\""},
      {"say in.txt -o out --fps nan",
       "faceanim say: error: --fps must be a number from 1 to 240, not \"nan\""},
      {"say in.txt -o out --rate 20",
       "faceanim say: error: --rate must be a number from 0.1 to 10, not \"20\""},
      {"say in.txt -o out --seed -1",
       "faceanim say: error: --seed must be an integer from 0 to 18446744073709551615, not \"-1\""},
      {"plan in.txt --fps 0",
       "faceanim plan: error: --fps must be a number from 1 to 240, not \"0\""},
      {"plan in.txt --rate fast",
       "faceanim plan: error: --rate must be a number from 0.1 to 10, not \"fast\""},
      {"pose --jaw wide",
       "faceanim pose: error: --jaw must be a number from 0 to 90, not \"wide\""},
      {"pose --lip-seal 2",
       "faceanim pose: error: --lip-seal must be a number from 0 to 1, not \"2\""},
      {"pose -o p.png --spp 2k",
       "faceanim pose: error: --spp must be an integer from 1 to 1024, not \"2k\""},
      {"pose -o p.png --threads -1",
       "faceanim pose: error: --threads must be an integer from 0 to 1024, not \"-1\""},
      {"sheet -o s.png --columns 65",
       "faceanim sheet: error: --columns must be an integer from 1 to 64, not \"65\""},
      {"sheet -o s.png --spp 1e3",
       "faceanim sheet: error: --spp must be an integer from 1 to 1024, not \"1e3\""},
      {"sheet -o s.png --threads 2000",
       "faceanim sheet: error: --threads must be an integer from 0 to 1024, not \"2000\""},
  };
  for (const Case& c : cases) {
    const CliResult r = faceanim(c.args);
    EXPECT_EQ(r.code, 1) << c.args;
    EXPECT_EQ(r.err, c.message + "\n")
        << c.args;  // nothing else: no "Could not convert", no progress
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // Good values still work: a fraction where a number is allowed, a leading '+'.
  EXPECT_EQ(faceanim("plan in.txt --fps 12.5 --rate +1.5").code, 0);
}

}  // namespace
