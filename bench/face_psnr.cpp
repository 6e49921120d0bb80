// The look against a converged reference: renders one frame at the scene's samples
// (or --spp) and at --ref-spp (default 64), and prints the PSNR over the face region
// with the CPU time of each render (docs/performance.md, "Samples and look").
//
//   faceanim_face_psnr [--scene FILE] [--size WxH] [--spp N] [--ref-spp N]
//                      [--text FILE --frame N] [--threads N] [--preview]
//                      [--adaptive | --uniform] [--diff OUT.png]
//
// The frame: the rest pose, or frame N (1-based) of `say FILE` with say's defaults.
// The face region: the pixels the reference's face covers at all (both images are
// rendered over a transparent background, so a pixel's colour is its premultiplied
// light; the silhouette's coverage counts). PSNR is of the sRGB values in [0, 1] (as a
// PNG stores them, before 8-bit rounding): 10·log10(1 / mean squared error) over the
// region's pixels and three channels. --diff writes |test − reference| × 8 as a PNG.
// The test image samples as the scene says ([image] adaptive) unless --adaptive or
// --uniform says otherwise; the reference always has the full pattern everywhere.

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <string>

#include "anim/life.h"
#include "anim/speech_track.h"
#include "app/speech_common.h"
#include "core/diagnostics.h"
#include "deform/deform.h"
#include "deform/normals.h"
#include "output/image_writer.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "text/script.h"
#include "text/source.h"

namespace {

using namespace faceanim;

struct Options {
  std::string scene;
  std::string size;
  std::string text;
  std::string diff;
  int frame = 0;
  int spp = 0;
  int refSpp = 64;
  int threads = 0;
  bool preview = false;
  bool adaptive = false;  ///< the test frame with adaptive sampling, whatever the scene says
  bool uniform = false;   ///< or without
};

/// The options, parsed by CLI11; a bad command line prints CLI11's message and exits 1.
Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"One frame's PSNR over the face region against a converged reference",
               "faceanim_face_psnr"};
  app.add_option("--scene", o.scene, "the scene file (default: the portrait)");
  app.add_option("--size", o.size, "the image size WxH (default: the scene's)");
  app.add_option("--spp", o.spp, "samples per pixel of the test (default: the scene's)")
      ->check(CLI::Range(0, 1 << 16));
  app.add_option("--ref-spp", o.refSpp, "samples per pixel of the reference")
      ->check(CLI::Range(1, 1 << 16));
  auto* text =
      app.add_option("--text", o.text, "render frame --frame of say TEXT, not the rest pose");
  auto* frame = app.add_option("--frame", o.frame, "the frame of --text, from 1")
                    ->check(CLI::Range(1, 1 << 16));
  text->needs(frame);
  frame->needs(text);
  app.add_option("--threads", o.threads, "threads (default: all cores)")
      ->check(CLI::Range(0, 1 << 16));
  app.add_flag("--preview", o.preview, "render the test image with say's --preview");
  auto* adaptive = app.add_flag("--adaptive", o.adaptive,
                                "render the test image with adaptive sampling ([image] adaptive)");
  app.add_flag("--uniform", o.uniform, "render the test image without adaptive sampling")
      ->excludes(adaptive);
  app.add_option("--diff", o.diff, "write |test - reference| x 8 as this PNG");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the error with the usage
    std::exit(code == 0 ? 0 : 1);
  }
  return o;
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

float srgb(float linear) {
  return output::linearToSrgb(std::clamp(linear, 0.0f, 1.0f));
}

int run(const Options& o) {
  anim::ExpressionDatabase expressions = anim::ExpressionDatabase::load(app::expressionsPathOr(""));
  std::optional<text::Script> script;
  if (!o.text.empty()) {
    core::Diagnostics diags;
    const std::string bytes = text::readInputFile(o.text, diags);
    if (!diags.hasErrors())
      script = text::parseScript(o.text, bytes, expressions.catalogue(), diags);
    if (diags.hasErrors()) throw core::InputError(std::move(diags));
  }
  const app::SpeechInputs in = app::loadSpeechInputs("", "", "", std::move(expressions));
  deform::Pose pose = deform::restPose(in.face);
  if (script) {
    const anim::SpeechFrames track(*script, in.letters, in.expressions, in.rig, 25.0, 1.0, {},
                                   anim::LifeOptions{true, anim::kDefaultLifeSeed},
                                   anim::Interpolation::kSmooth);
    if (o.frame > track.count()) {
      std::fprintf(stderr, "faceanim_face_psnr: error: --frame %d is beyond the text's %d frames\n",
                   o.frame, track.count());
      return 1;
    }
    const deform::Deformer deformer(in.face);
    deformer.deform(track.frame(o.frame - 1).state, pose);
  }

  render::Scene scene = app::loadSceneOrDefault(o.scene, "portrait");
  render::Overrides ov;
  if (!o.size.empty()) {
    const render::Size sz = render::parseSize(o.size, "--size");
    ov.width = sz.width;
    ov.height = sz.height;
  }
  if (o.spp > 0) ov.spp = o.spp;
  ov.threads = o.threads;
  ov.transparentBackground = true;
  ov.preview = o.preview;
  if (o.adaptive) scene.adaptive = true;
  if (o.uniform) scene.adaptive = false;
  render::Scene refScene = scene;
  refScene.adaptive = false;  // the reference: the full pattern everywhere
  render::applyOverrides(scene, ov);
  ov.spp = o.refSpp;
  ov.preview = false;
  render::applyOverrides(refScene, ov);

  render::Renderer renderer(in.face, scene);
  renderer.setPose(pose);
  core::Image test, ref;
  renderer.render(test);  // warm: the first render builds tables and occlusion
  const double t0 = cpuSeconds();
  renderer.render(test);
  const double testCpu = cpuSeconds() - t0;
  const double oneSample = renderer.oneSampleShare();
  renderer.setScene(refScene);
  const double t1 = cpuSeconds();
  renderer.render(ref);
  const double refCpu = cpuSeconds() - t1;

  double sum = 0.0;
  long long n = 0;
  core::Image diff;
  diff.resize(ref.width, ref.height);
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      const float* r = ref.at(x, y);
      const float* t = test.at(x, y);
      float* d = diff.at(x, y);
      d[3] = 1.0f;
      if (r[3] <= 0.0f) continue;
      for (int c = 0; c < 3; ++c) {
        const double e = static_cast<double>(srgb(t[c])) - static_cast<double>(srgb(r[c]));
        sum += e * e;
        d[c] = static_cast<float>(std::min(1.0, 8.0 * std::abs(e)));
      }
      n += 3;
    }
  }
  const double mse = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const double psnr =
      mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  std::printf("scene %s  %dx%d  frame %s\n",
              scene.source.empty() ? "(default)" : scene.source.c_str(), scene.width, scene.height,
              script ? (o.text + " #" + std::to_string(o.frame)).c_str() : "rest pose");
  const bool adaptiveTest = scene.adaptive && scene.spp > 1;
  std::printf("test %d spp%s%s: %.1f ms CPU   reference %d spp: %.1f ms CPU\n", scene.spp,
              o.preview ? " (preview)" : "", adaptiveTest ? " adaptive" : "", 1000.0 * testCpu,
              refScene.spp, 1000.0 * refCpu);
  if (adaptiveTest) std::printf("pixels with one sample: %.1f %%\n", 100.0 * oneSample);
  std::printf("face region %lld pixels   PSNR %.2f dB\n", n / 3, psnr);
  if (!o.diff.empty()) output::writeImage(o.diff, diff, output::WriteOptions{});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faceanim_face_psnr: %s\n", e.what());
    return 2;
  }
}
