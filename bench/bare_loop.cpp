// The bare Embree loop: the reference `faceanim say` is measured against
// (scripts/bench-ratio, docs/performance.md). It plans the same text as `say` with the
// same defaults, deforms the same face for every frame into the renderer's own Embree
// scene (render::FaceGeometry), traces the same camera rays (the same sub-pixel
// patterns, spp per pixel, 16×16 tiles as coherent ray streams), one shadow ray per
// sample towards the first shadowing light's centre, and writes the same PNGs (size,
// PNG level) on a writer thread. No shading: a sample is white when lit, grey when
// shadowed, and the pixels box-filter them. What `say` does beyond this loop is its cost
// of shading, sampling lights, occlusion and bookkeeping.
//
//   faceanim_bare_loop INPUT -o DIR [--scene FILE] [--size WxH] [--spp N] [--threads N]
//
// DIR is emptied of frames first. Exit 1 on bad usage, 2 on a failed run.

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "anim/life.h"
#include "anim/speech_track.h"
#include "app/speech_common.h"
#include "core/diagnostics.h"
#include "deform/deform.h"
#include "deform/normals.h"
#include "output/frame_writer.h"
#include "output/image_writer.h"
#include "render/camera.h"
#include "render/device.h"
#include "render/geometry.h"
#include "render/sampling.h"
#include "render/scene.h"
#include "render/tiles.h"
#include "text/script.h"
#include "text/source.h"

namespace {

using namespace faceanim;
namespace fs = std::filesystem;

struct Options {
  std::string input;
  std::string outDir;
  std::string scene;
  std::string size;
  int spp = 0;  ///< 0: the scene's
  int threads = 0;
};

/// The options, parsed by CLI11; a bad command line prints CLI11's message and exits 1.
Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"The bare Embree loop that faceanim say is measured against", "faceanim_bare_loop"};
  app.add_option("input", o.input, "the input text")->required();
  app.add_option("-o,--output", o.outDir, "the folder for the frames")->required();
  app.add_option("--scene", o.scene, "the scene file (default: the portrait)");
  app.add_option("--size", o.size, "the image size WxH (default: the scene's)");
  app.add_option("--spp", o.spp, "samples per pixel (default: the scene's)")
      ->check(CLI::Range(0, 1 << 16));
  app.add_option("--threads", o.threads, "threads (default: all cores)")
      ->check(CLI::Range(0, 1 << 16));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the error with the usage
    std::exit(code == 0 ? 0 : 1);
  }
  return o;
}

/// What the loop keeps per thread: one tile's camera rays and shadow rays.
struct Scratch {
  std::vector<RTCRayHit> rays;
  std::vector<RTCRay> shadows;
  std::vector<std::uint32_t> shadowSample;
  std::vector<float> lit;
};

/// One frame: every tile traced and box-filtered into `out`.
void traceFrame(const render::Scene& scene, const render::FaceGeometry& geometry,
                const render::SamplePatterns& patterns, glm::vec3 toLight,
                tbb::enumerable_thread_specific<Scratch>& scratch, core::Image& out) {
  const render::CameraRays cam(scene.camera, scene.width, scene.height);
  const int tilesX = (scene.width + render::kTileSize - 1) / render::kTileSize;
  const int tilesY = (scene.height + render::kTileSize - 1) / render::kTileSize;
  const auto spp = static_cast<std::uint32_t>(scene.spp);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, tilesX * tilesY, 1), [&](const tbb::blocked_range<int>& r) {
        Scratch& s = scratch.local();
        for (int t = r.begin(); t != r.end(); ++t) {
          const int x0 = (t % tilesX) * render::kTileSize;
          const int y0 = (t / tilesX) * render::kTileSize;
          const int x1 = std::min(x0 + render::kTileSize, scene.width);
          const int y1 = std::min(y0 + render::kTileSize, scene.height);
          s.rays.resize(static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0) *
                        spp);
          std::size_t i = 0;
          for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
              const glm::vec2* pattern =
                  patterns.pixel(render::pixelSeed(x, y, render::kSceneSeed));
              for (std::uint32_t k = 0; k < spp; ++k, ++i) {
                const render::Ray ray = cam.ray(static_cast<float>(x) + pattern[k].x,
                                                static_cast<float>(y) + pattern[k].y);
                s.rays[i] = render::makeRayHit(ray.origin, ray.direction,
                                               std::numeric_limits<float>::infinity(),
                                               static_cast<unsigned>(i));
              }
            }
          }
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          rtcIntersect1M(geometry.scene(), &ctx, s.rays.data(),
                         static_cast<unsigned>(s.rays.size()), sizeof(RTCRayHit));

          // One shadow ray per sample that hit, from the hit towards the light.
          s.shadows.clear();
          s.shadowSample.clear();
          s.lit.assign(s.rays.size(), 0.0f);
          for (std::size_t k = 0; k < s.rays.size(); ++k) {
            const RTCRay& ray = s.rays[k].ray;
            if (s.rays[k].hit.geomID == render::kInvalidId) continue;
            const glm::vec3 p =
                glm::vec3(ray.org_x, ray.org_y, ray.org_z) + ray.tfar * render::rayDirection(ray);
            RTCRay sr = render::makeRay(p, toLight, std::numeric_limits<float>::infinity(),
                                        static_cast<unsigned>(k));
            sr.tnear = render::kShadowOffsetMm;
            s.shadows.push_back(sr);
            s.shadowSample.push_back(static_cast<std::uint32_t>(k));
          }
          RTCIntersectContext sctx;
          rtcInitIntersectContext(&sctx);
          rtcOccluded1M(geometry.scene(), &sctx, s.shadows.data(),
                        static_cast<unsigned>(s.shadows.size()), sizeof(RTCRay));
          for (std::size_t r2 = 0; r2 < s.shadows.size(); ++r2) {
            s.lit[s.shadowSample[r2]] = s.shadows[r2].tfar >= 0.0f ? 1.0f : 0.25f;
          }

          // Box filter over an opaque background.
          const float inv = 1.0f / static_cast<float>(spp);
          i = 0;
          for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
              float sum = 0.0f;
              for (std::uint32_t k = 0; k < spp; ++k, ++i) sum += s.lit[i];
              float* px = out.at(x, y);
              px[0] = px[1] = px[2] = sum * inv;
              px[3] = 1.0f;
            }
          }
        }
      });
}

int run(const Options& o) {
  // The text, face, databases and scene as `say` loads them, with say's defaults.
  anim::ExpressionDatabase expressions = anim::ExpressionDatabase::load(app::expressionsPathOr(""));
  core::Diagnostics diags;
  const std::string bytes = text::readInputFile(o.input, diags);
  const text::Script script =
      diags.hasErrors() ? text::Script{}
                        : text::parseScript(o.input, bytes, expressions.catalogue(), diags);
  if (diags.hasErrors()) throw core::InputError(std::move(diags));
  const app::SpeechInputs in = app::loadSpeechInputs("", "", "", std::move(expressions));
  render::Scene scene = app::loadSceneOrDefault(o.scene, "portrait");
  render::Overrides ov;
  if (!o.size.empty()) {
    const render::Size sz = render::parseSize(o.size, "--size");
    ov.width = sz.width;
    ov.height = sz.height;
  }
  if (o.spp > 0) ov.spp = o.spp;
  ov.threads = o.threads;
  render::applyOverrides(scene, ov);

  glm::vec3 toLight(0.0f, 0.0f, 1.0f);
  for (const render::Light& l : scene.lights) {
    if (!l.shadows) continue;
    toLight = l.kind == render::LightKind::kDirectional ? l.direction : glm::normalize(l.position);
    break;
  }

  const double fps = 25.0;
  const anim::SpeechFrames track(script, in.letters, in.expressions, in.rig, fps, 1.0, {},
                                 anim::LifeOptions{true, anim::kDefaultLifeSeed},
                                 anim::Interpolation::kSmooth);
  const int frameCount = track.count();
  const fs::path dir = o.outDir;
  fs::create_directories(dir);

  const int automatic = tbb::task_arena::automatic;
  tbb::task_arena arena(scene.threads > 0 ? scene.threads : automatic);
  std::unique_ptr<render::FaceGeometry> geometry;
  arena.execute([&] {
    geometry = std::make_unique<render::FaceGeometry>(in.face);
    geometry->setPose(deform::restPose(in.face));
    geometry->commit();
  });
  render::SamplePatterns patterns;
  patterns.prepare(scene.spp);
  tbb::enumerable_thread_specific<Scratch> scratch;
  const deform::Deformer deformer(in.face);
  output::WriteOptions wo;
  wo.pngCompression = scene.output.pngCompression;
  output::FrameWriter writer(wo);
  deform::Pose pose;
  for (int i = 1; i <= frameCount; ++i) {
    deformer.deform(track.frame(i - 1).state, pose);
    core::Image image = writer.takeSpare();
    if (image.width != scene.width || image.height != scene.height)
      image.resize(scene.width, scene.height);
    arena.execute([&] {
      geometry->setPose(pose);
      geometry->commit();
      traceFrame(scene, *geometry, patterns, toLight, scratch, image);
    });
    render::Device::get().check("tracing rays");
    writer.submit(dir / output::frameFileName(i, frameCount, "png"), std::move(image));
  }
  writer.finish();
  std::printf("%d frames %dx%d %d spp\n", frameCount, scene.width, scene.height, scene.spp);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faceanim_bare_loop: %s\n", e.what());
    return 2;
  }
}
