#pragma once
// What the end-to-end tests share: running the faceanim binary and reading what it wrote.
// FACEANIM_BIN and FACEANIM_SOURCE_ROOT come from faceanim_add_e2e_test (CMakeLists.txt).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace e2e {

namespace fs = std::filesystem;

inline const std::string kBin = FACEANIM_BIN;
inline const fs::path kSource = FACEANIM_SOURCE_ROOT;

/// A run's exit code (128 + the signal if one killed it), stdout and stderr.
struct Run {
  int code = -1;
  std::string out;
  std::string err;
};

/// The whole file as bytes ("" if it cannot be read).
inline std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A folder of the running test's own, `PREFIX_PID_TEST`, created: ctest runs every test
/// as its own process, in parallel, so no two tests share one.
inline fs::path testDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" +
                                   (info != nullptr ? info->name() : "setup"));
  fs::create_directories(dir);
  return dir;
}

/// The exit code of a std::system status.
inline int exitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs `faceanim ARGS` (ARGS already shell-quoted) from the source root, so that
/// relative paths such as examples/paper.txt work; stdout and stderr are captured through
/// files named `tag` in `dir`, which keeps the captures of concurrent runs apart.
inline Run faceanim(const std::string& args, const fs::path& dir, const std::string& tag = "run") {
  const fs::path out = dir / (tag + ".stdout");
  const fs::path err = dir / (tag + ".stderr");
  const std::string cmd = "cd '" + kSource.string() + "' && " + kBin + " " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  Run r;
  r.code = exitCode(std::system(cmd.c_str()));
  r.out = readBytes(out);
  r.err = readBytes(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

}  // namespace e2e
