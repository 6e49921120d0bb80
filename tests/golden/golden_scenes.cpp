#include "tests/golden/golden_scenes.h"

#include "anim/expressions.h"
#include "core/paths.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "deform/normals.h"
#include "render/renderer.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::golden {

std::vector<GoldenCase> goldenCases() {
  std::vector<GoldenCase> cases = {
      {"test_face_portrait", "portrait.toml", false, false},
      {"test_face_three_quarter", "three_quarter.toml", false, false},
      {"test_face_mouth", "mouth.toml", false, false},
      {"test_face_portrait_alpha", "portrait.toml", false, true},
  };
  // The bundled face, posed by lib/deform (helper "deform").
  const auto posed = [&](std::string name, std::string scene, float jawDeg, std::string expression,
                         int degree) {
    GoldenCase c;
    c.name = std::move(name);
    c.sceneFile = std::move(scene);
    c.realFace = true;
    c.jawDeg = jawDeg;
    c.expression = std::move(expression);
    c.expressionDegree = degree;
    cases.push_back(std::move(c));
  };
  posed("face_neutral", "portrait.toml", 0.0f, "", 0);
  posed("face_jaw_open", "mouth.toml", 20.0f, "", 0);
  posed("face_smile", "mouth.toml", 0.0f, "SMILE", 5);
  return cases;
}

core::Image renderCase(const GoldenCase& c) {
  render::Scene scene = render::loadScene(core::scenesDir() / c.sceneFile);
  render::Overrides o;
  o.width = 96;
  o.height = 72;
  o.spp = 4;
  o.threads = 2;
  render::applyOverrides(scene, o);
  if (c.transparent) scene.background.transparent = true;
  if (c.realFace) {
    const face::Face face = face::loadFace(face::defaultFacePath());
    core::FaceState state;
    state.jawDeg = c.jawDeg;
    state.contractions.assign(face.muscles.size(), 0.0f);
    if (!c.expression.empty()) {
      const anim::ExpressionDatabase db =
          anim::ExpressionDatabase::load(anim::ExpressionDatabase::defaultPath());
      for (const auto& [muscle, value] : db.musclesAt(c.expression, c.expressionDegree)) {
        const int m = face.findMuscle(muscle);
        if (m >= 0) state.contractions[static_cast<size_t>(m)] += value;
      }
    }
    render::Renderer renderer(face, scene);
    return renderer.render(deform::deform(face, state));
  }
  const face::Face face = fixtures::makeTestFace();
  render::Renderer renderer(face, scene);
  return renderer.render(deform::restPose(face));
}

}  // namespace faceanim::golden
