#include "core/paths.h"

#include <cstdlib>
#include <system_error>

namespace faceanim::core {
namespace {

std::filesystem::path exeDir() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : exe.parent_path();
}

std::filesystem::path find(const char* envVar, const char* installed, const char* source) {
  if (const char* env = std::getenv(envVar); env && *env) return env;
  auto dir = exeDir();
  if (!dir.empty()) {
    auto candidate = dir / ".." / "share" / "faceanim" / installed;
    std::error_code ec;
    if (std::filesystem::is_directory(candidate, ec)) return candidate.lexically_normal();
  }
  return source;
}

}  // namespace

std::filesystem::path dataDir() { return find("FACEANIM_DATA_DIR", "data", FACEANIM_SOURCE_DATA_DIR); }

std::filesystem::path scenesDir() {
  return find("FACEANIM_SCENES_DIR", "scenes", FACEANIM_SOURCE_SCENES_DIR);
}

std::filesystem::path sourceDir() { return FACEANIM_SOURCE_ROOT; }

}  // namespace faceanim::core
