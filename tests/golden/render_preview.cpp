// A development tool: renders the test face (or, with --face, the real one) with a scene file.
//   faceanim_render_preview <scene.toml> <out.png|out.exr> [WxH] [spp] [--face]
// `faceanim pose` is the user's way to do this; this needs nothing but lib/render.

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "deform/normals.h"
#include "face/face_io.h"
#include "output/image_writer.h"
#include "render/renderer.h"
#include "tests/fixtures/test_face.h"

int main(int argc, char** argv) {
  using namespace faceanim;
  if (argc < 3) {
    std::cerr << "usage: faceanim_render_preview <scene.toml> <out.png> [WxH] [spp] [--face]\n";
    return 1;
  }
  try {
    render::Scene scene = render::loadScene(argv[1]);
    render::Overrides o;
    bool realFace = false;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--face") {
        realFace = true;
      } else if (a.find_first_of("xX") != std::string::npos) {
        const render::Size s = render::parseSize(a);
        o.width = s.width;
        o.height = s.height;
      } else {
        o.spp = std::stoi(a);
      }
    }
    render::applyOverrides(scene, o);
    const face::Face face = realFace ? face::loadFace(face::defaultFacePath()) : fixtures::makeTestFace();
    render::Renderer renderer(face, scene);
    const core::Image img = renderer.render(deform::restPose(face));
    output::WriteOptions w;
    w.alpha = scene.background.transparent;
    w.pngCompression = scene.output.pngCompression;
    output::writeImage(argv[2], img, w);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
