#pragma once

#include <filesystem>

namespace faceanim::core {

/// The folder holding the bundled data (letters, expressions, the default face):
/// $FACEANIM_DATA_DIR if set, else <exe>/../share/faceanim/data if it exists, else the
/// source tree's data/ folder compiled in at build time.
std::filesystem::path dataDir();

/// The folder holding the bundled scenes, found the same way ($FACEANIM_SCENES_DIR,
/// <exe>/../share/faceanim/scenes, the source tree's scenes/).
std::filesystem::path scenesDir();

/// The source tree's root, for tests that read tests/golden and the like.
std::filesystem::path sourceDir();

}  // namespace faceanim::core
