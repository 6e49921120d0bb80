// faceanim pose: one face state → an OBJ file and/or a rendered image.
//
// The state is built in this order, each step overriding the previous for the muscles
// it names:
//   1. --expression NAME=DEGREE...: the expressions' contractions at their degrees
//      (anim::ExpressionDatabase), summed muscle by muscle like the frames of `say`;
//   1b. --letter L: the letter's mouth shape of data/letters.toml (without it, the
//      neutral shape: every muscle at 0), combined with the expressions of step 1 by
//      say's frame rule (anim::combineKey: expressions add, the shape's held muscles win,
//      clamped; the jaw from the shape's and the expressions'); a sum of expressions
//      beyond a muscle's clamp is reported with a warning;
//   2. --muscle NAME=VALUE...: explicit contractions, which replace the value from
//      step 1 for that muscle; a value outside the muscle's clamp is an error;
//   3. --lids UPPER,LOWER (both eyes, -1..1 each, else an error), replacing the lids of
//      steps 1-2; --jaw DEGREES (0..jaw.maxOpenDeg, else an error), --gaze X,Y (degrees, within
//      deform::kMaxGazeYawDeg / kMaxGazePitchDeg, else an error) and --head YAW,PITCH,ROLL
//      (degrees, each within ±deform::kMaxHeadDeg, else an error); --tongue TIP,BACK (0..1
//      each, else an error), replacing the letter's tongue; --lip-seal SEAL (0..1, else an
//      error), replacing the letter's (a frame of `say --export-obj`'s states.json is
//      reproduced by these options).
// A new source of muscle values slots in as another step in buildState() below.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "anim/expressions.h"
#include "anim/speech.h"
#include "app/commands.h"
#include "app/number_option.h"
#include "app/speech_common.h"
#include "core/diagnostics.h"
#include "core/error.h"
#include "core/face_state.h"
#include "core/suggest.h"
#include "deform/deform.h"
#include "face/face_io.h"
#include "output/image_writer.h"
#include "output/obj.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "text/parser.h"

namespace faceanim::app {

namespace {

struct PoseOptions {
  std::string facePath;
  std::vector<std::string> muscles;      ///< NAME=VALUE
  std::vector<std::string> expressions;  ///< NAME=DEGREE
  std::string letter;                    ///< --letter L (a Turkish letter or a shape name)
  std::optional<float> jawDeg;
  std::string gaze;                      ///< X,Y
  std::string lids;                      ///< UPPER,LOWER
  std::string head;                      ///< YAW,PITCH,ROLL
  std::string tongue;                    ///< TIP,BACK
  std::optional<float> lipSeal;          ///< --lip-seal 0..1
  std::string exportObj;
  std::string image;
  std::string scene;
  std::string size;
  std::optional<int> spp;
  std::optional<int> threads;
  bool alpha = false;
  bool preview = false;
};

std::optional<float> parseFloat(std::string_view s) {
  float v = 0.0f;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The `N` comma-separated finite numbers of an option's value ("X,Y", "YAW,PITCH,ROLL"),
/// or nothing when it is not exactly that.
template <std::size_t N>
std::optional<std::array<float, N>> parseNumbers(std::string_view s) {
  std::array<float, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t comma = i + 1 < N ? s.find(',') : std::string_view::npos;
    if (i + 1 < N && comma == std::string_view::npos) return std::nullopt;
    const auto v = parseFloat(s.substr(0, comma));
    if (!v) return std::nullopt;
    out[i] = *v;
    if (comma != std::string_view::npos) s.remove_prefix(comma + 1);
  }
  return out;
}

/// Splits "NAME=VALUE" for option `option`.
std::pair<std::string, float> nameValue(const std::string& arg, std::string_view option,
                                        std::string_view valueWhat) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw core::InputError(fmt::format("{}: error: expected NAME={}, got '{}'", option, valueWhat, arg));
  }
  const auto v = parseFloat(std::string_view(arg).substr(eq + 1));
  if (!v) {
    throw core::InputError(fmt::format("{}: error: '{}' in '{}' is not a number", option,
                                       arg.substr(eq + 1), arg));
  }
  return {arg.substr(0, eq), *v};
}

core::FaceState buildState(const face::Face& face, const PoseOptions& o) {
  const std::vector<std::string> muscleNames = face.muscleNames();
  const anim::RigLimits rig = rigLimitsOf(face);

  // 1. Expressions, summed.
  anim::ExpressionSum expressions;
  if (!o.expressions.empty()) {
    const anim::ExpressionDatabase db =
        anim::ExpressionDatabase::load(anim::ExpressionDatabase::defaultPath());
    std::vector<std::string> exprNames;
    for (const auto& e : db.expressions()) exprNames.push_back(e.name);
    std::vector<std::pair<std::string, double>> degrees;
    for (const std::string& arg : o.expressions) {
      const auto [name, degree] = nameValue(arg, "--expression", "DEGREE");
      const anim::Expression* e = db.find(name);
      if (e == nullptr) {
        throw core::InputError(fmt::format("--expression: error: unknown expression \"{}\"{}", name,
                                           core::didYouMean(name, exprNames)));
      }
      if (degree < 0.0f || degree > static_cast<float>(e->degrees)) {
        throw core::InputError(fmt::format("--expression: error: degree {} of {} is outside [0, {}]",
                                           degree, e->name, e->degrees));
      }
      for (const auto& entry : e->musclesAt(degree)) {
        if (face.findMuscle(entry.first) < 0) {
          std::cerr << fmt::format("faceanim: warning: face '{}' has no muscle '{}' (used by {}); ignored\n",
                                   face.name, entry.first, e->name);
        }
      }
      degrees.emplace_back(e->name, degree);
    }
    expressions = anim::sumExpressions(db, degrees, rig);
    for (size_t m = 0; m < rig.muscles.size(); ++m) {
      const anim::MuscleLimit& limit = rig.muscles[m];
      const float c = expressions.contractions[m];
      if (c < limit.minValue || c > limit.maxValue) {
        std::cerr << fmt::format("faceanim: warning: the expressions contract {} to {}, clamped to {}\n",
                                 limit.name, c, std::clamp(c, limit.minValue, limit.maxValue));
      }
    }
  }

  // 1b. A letter's mouth shape (or none), combined with the expressions by the frame rule.
  std::optional<anim::LetterDatabase> letters;
  if (!o.letter.empty()) letters = anim::LetterDatabase::load(anim::defaultLettersPath(), rig);
  const anim::MouthShape shape = letters ? letterShapeFor(*letters, o.letter) : anim::neutralShape(rig);
  core::FaceState state = anim::combineKey(shape, expressions, rig);

  // 2. Explicit muscles.
  for (const std::string& arg : o.muscles) {
    const auto [name, value] = nameValue(arg, "--muscle", "VALUE");
    const int m = face.findMuscle(name);
    if (m < 0) {
      throw core::InputError(fmt::format("--muscle: error: face '{}' has no muscle \"{}\"{}", face.name,
                                         name, core::didYouMean(name, muscleNames)));
    }
    const face::Muscle& mu = face.muscles[static_cast<size_t>(m)];
    if (value < mu.clampMin || value > mu.clampMax) {
      throw core::InputError(fmt::format("--muscle: error: {}={} is outside the muscle's range [{}, {}]",
                                         name, value, mu.clampMin, mu.clampMax));
    }
    state.contractions[static_cast<size_t>(m)] = value;
  }

  // 3. Jaw and gaze.
  if (o.jawDeg) {
    if (!std::isfinite(*o.jawDeg) || *o.jawDeg < 0.0f || *o.jawDeg > face.jaw.maxOpenDeg) {
      throw core::InputError(fmt::format("--jaw: error: {} degrees is outside [0, {}]", *o.jawDeg,
                                         face.jaw.maxOpenDeg));
    }
    state.jawDeg = *o.jawDeg;
  }
  if (!o.gaze.empty()) {
    const auto xy = parseNumbers<2>(o.gaze);
    if (!xy) throw core::InputError(fmt::format("--gaze: error: expected X,Y in degrees, got '{}'", o.gaze));
    const auto [x, y] = *xy;
    if (std::abs(x) > deform::kMaxGazeYawDeg || std::abs(y) > deform::kMaxGazePitchDeg) {
      throw core::InputError(fmt::format("--gaze: error: {},{} is outside ±{},±{} degrees", x, y,
                                         deform::kMaxGazeYawDeg, deform::kMaxGazePitchDeg));
    }
    state.gazeDeg = {x, y};
  }
  if (!o.head.empty()) {
    const auto ypr = parseNumbers<3>(o.head);
    if (!ypr) throw core::InputError(fmt::format("--head: error: expected YAW,PITCH,ROLL in degrees, got '{}'", o.head));
    const auto [yaw, pitch, roll] = *ypr;
    if (std::abs(yaw) > deform::kMaxHeadDeg || std::abs(pitch) > deform::kMaxHeadDeg ||
        std::abs(roll) > deform::kMaxHeadDeg) {
      throw core::InputError(fmt::format("--head: error: {},{},{} is outside ±{} degrees", yaw, pitch, roll,
                                         deform::kMaxHeadDeg));
    }
    state.headDeg = {yaw, pitch, roll};
  }
  if (!o.lids.empty()) {
    const auto ul = parseNumbers<2>(o.lids);
    if (!ul) throw core::InputError(fmt::format("--lids: error: expected UPPER,LOWER, got '{}'", o.lids));
    const auto [u, l] = *ul;
    if (std::abs(u) > 1.0f || std::abs(l) > 1.0f)
      throw core::InputError(fmt::format("--lids: error: {},{} is outside -1..1", u, l));
    for (core::FaceState::Lids& lid : state.lids) lid = {u, l};
  }
  if (!o.tongue.empty()) {
    const auto tb = parseNumbers<2>(o.tongue);
    if (!tb) throw core::InputError(fmt::format("--tongue: error: expected TIP,BACK, got '{}'", o.tongue));
    const auto [t, b] = *tb;
    if (t < 0.0f || t > 1.0f || b < 0.0f || b > 1.0f)
      throw core::InputError(fmt::format("--tongue: error: {},{} is outside 0..1", t, b));
    state.tongue = {t, b};
  }
  if (o.lipSeal) {
    if (!(*o.lipSeal >= 0.0f && *o.lipSeal <= 1.0f))
      throw core::InputError(fmt::format("--lip-seal: error: {} is outside 0..1", *o.lipSeal));
    state.lipSeal = *o.lipSeal;
  }
  return state;
}

void runPose(const PoseOptions& o) {
  if (o.exportObj.empty() && o.image.empty()) {
    throw core::InputError("pose: error: nothing to write: give --export-obj FILE and/or -o IMAGE");
  }
  if (!o.image.empty()) output::formatFromPath(o.image);  // a bad extension fails before work
  const face::Face face = face::loadFace(o.facePath.empty() ? face::defaultFacePath() : std::filesystem::path(o.facePath));
  const core::FaceState state = buildState(face, o);
  const deform::Pose pose = deform::deform(face, state);
  if (!o.exportObj.empty()) output::writeObj(o.exportObj, face, pose);
  if (!o.image.empty()) {
    // The portrait, as say films.
    const render::Scene scene =
        loadSceneWith(o.scene, "portrait", o.size, o.spp, o.threads, o.alpha, o.preview);
    render::Renderer renderer(face, scene);
    const core::Image image = renderer.render(pose);
    output::WriteOptions wo;
    wo.alpha = scene.background.transparent;
    wo.pngCompression = scene.output.pngCompression;
    output::writeImage(o.image, image, wo);
  }
}

}  // namespace

void addPoseCommand(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand(
      "pose", "Deform the face into one state; export it as OBJ and/or render it.");
  auto o = std::make_shared<PoseOptions>();
  cmd->add_option("--face", o->facePath,
                  "Face: a rig.toml, a folder holding one, or a folder with Waters' faceline.dat "
                  "(default: the bundled face)");
  cmd->add_option("--muscle", o->muscles, "NAME=VALUE: a muscle's contraction (within its clamp)")
      ->type_name("NAME=VALUE");
  // A rig's jaw opens at most 90 degrees; the face's own maximum is checked once it is loaded.
  addNumberOption(cmd, "--jaw", o->jawDeg, "Jaw opening in degrees (0 .. the face's maximum)", 0.0f,
                  90.0f);
  cmd->add_option("--expression", o->expressions,
                  "NAME=DEGREE: an expression of data/expressions.toml; several add up")
      ->type_name("NAME=DEGREE");
  cmd->add_option("--letter", o->letter,
                  "L: the mouth shape of a Turkish letter (or a shape name) of data/letters.toml, "
                  "combined with --expression as in `say`");
  cmd->add_option("--lids", o->lids,
                  "UPPER,LOWER: both eyes' lids, -1..1 each (upper -1 shut, +1 raised; lower +1 "
                  "raised and tightened, -1 dropped), replacing the expressions' and the letter's")
      ->type_name("UPPER,LOWER");
  cmd->add_option("--tongue", o->tongue,
                  "TIP,BACK: the tongue, 0..1 each (tip 1 on the alveolar ridge, back 1 against the "
                  "palate), replacing the letter's")
      ->type_name("TIP,BACK");
  addNumberOption(
      cmd, "--lip-seal", o->lipSeal,
      "SEAL: the lips pressed together, 0..1 (1 sealed however far the jaw opens, as on "
      "b m p), replacing the letter's",
      0.0f, 1.0f);
  cmd->add_option("--gaze", o->gaze, "X,Y: where both eyes look, degrees right and up")
      ->type_name("X,Y");
  cmd->add_option("--head", o->head,
                  fmt::format("YAW,PITCH,ROLL: the head's turn about the neck, degrees (face towards "
                              "the viewer's right, chin up, top towards the viewer's right), each "
                              "within ±{}",
                              deform::kMaxHeadDeg))
      ->type_name("YAW,PITCH,ROLL");
  cmd->add_option("--export-obj", o->exportObj, "Write the deformed face as OBJ (and a .mtl beside it)");
  cmd->add_option("-o,--output", o->image, "Render the pose to this image (.png or .exr)");
  cmd->add_option("--scene", o->scene, "Scene file for -o (default: scenes/portrait.toml)");
  cmd->add_option("--size", o->size, "Image size WxH, overriding the scene")->type_name("WxH");
  addNumberOption(cmd, "--spp", o->spp, "Samples per pixel, overriding the scene", 1,
                  render::kMaxSpp);
  addNumberOption(cmd, "--threads", o->threads, "Render threads (0: all cores)", 0,
                  render::kMaxThreads);
  cmd->add_flag("--alpha", o->alpha,
                "Transparent background whatever the scene: RGBA, alpha = the face's coverage "
                "(PNG straight, EXR premultiplied)");
  cmd->add_flag(
      "--preview", o->preview,
      "Fast iteration: 1 sample per pixel (unless --spp is given) and no ambient occlusion");
  cmd->callback([o, &status] {
    runPose(*o);
    status = 0;
  });
}

}  // namespace faceanim::app
