// facegen: writes the project's default face (data/face/face.obj and rig.toml) and,
// optionally, preview images of it.
//
//   faceanim_facegen [--out DIR] [--preview DIR] [--jaw DEG] [--width PIXELS]

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "core/error.h"
#include "core/paths.h"
#include "face/face_io.h"
#include "facegen.h"

int main(int argc, char** argv) {
  using namespace faceanim;
  CLI::App app{"Generates faceanim's default face (data/face/)."};
  std::string out = (core::sourceDir() / "data" / "face").string();
  std::string preview;
  float jawDeg = 0.0f;
  int width = 480;
  bool noWrite = false;
  app.add_option("--out", out, "folder for face.obj and rig.toml")->capture_default_str();
  app.add_flag("--no-write", noWrite, "do not write the face, only previews");
  app.add_option("--preview", preview, "also render front/three-quarter/profile PNGs here");
  app.add_option("--jaw", jawDeg, "open the jaw this many degrees in the previews");
  app.add_option("--width", width, "preview width in pixels")->check(CLI::Range(32, 4096));
  CLI11_PARSE(app, argc, argv);
  try {
    const face::Face f = facegen::buildFace();
    std::size_t skinTris = 0;
    for (face::Material m : f.skin.materials)
      if (m != face::Material::kCavity && m != face::Material::kTongue) ++skinTris;
    std::cout << fmt::format(
        "skin: {} vertices, {} triangles ({} outside the mouth cavity and tongue); upper teeth {}, "
        "lower teeth {}, eyeball {} triangles; {} muscles\n",
        f.skin.positions.size(), f.skin.triangles.size(), skinTris, f.upperTeeth.triangles.size(),
        f.lowerTeeth.triangles.size(), f.eyeball.triangles.size(), f.muscles.size());
    if (!noWrite) {
      face::writeFace(f, out);
      // Read it back through the loader so that a face that does not validate is never left.
      face::loadFace(std::filesystem::path(out) / "rig.toml");
      std::cout << "wrote " << out << "\n";
    }
    if (!preview.empty()) {
      facegen::writePreviews(f, preview, width, jawDeg);
      std::cout << "previews in " << preview << "\n";
    }
  } catch (const core::Error& e) {
    std::cerr << "faceanim_facegen: " << e.what() << "\n";
    if (auto* ie = dynamic_cast<const core::InputError*>(&e)) ie->diagnostics().print(std::cerr);
    return static_cast<int>(e.exitCode());
  }
  return 0;
}
