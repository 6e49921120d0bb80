// Benchmarks of the renderer's stages and of whole frames (figures in docs/performance.md).
//   build/release/bench/faceanim_render_bench [--benchmark_filter=...]
// Stages: the per-frame scene update (refit against rebuilds, measured on Embree
// directly with the test face's skin), ray tracing (single rays against ray streams),
// shading, image writing (PNG levels, EXR); then whole frames through Renderer at
// 640×480 and 1920×1080, 4 spp, on 1 and 2 threads, alone and with the PNG writer
// thread (the whole-run rate of `faceanim say`).

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/task_arena.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

#include "deform/normals.h"
#include "face/face_io.h"
#include "output/frame_writer.h"
#include "output/image_writer.h"
#include "render/brdf.h"
#include "render/camera.h"
#include "render/geometry.h"
#include "render/integrator.h"
#include "render/occlusion.h"
#include "render/renderer.h"
#include "render/tiles.h"
#include "tests/fixtures/test_face.h"

namespace {

using namespace faceanim;
namespace fs = std::filesystem;

const face::Face& testFace() {
  static const face::Face f = fixtures::makeTestFace();
  return f;
}

/// The bundled face (data/face), loaded once.
const face::Face& bundledFace() {
  static const face::Face f = face::loadFace(face::defaultFacePath());
  return f;
}

/// A deformed pose: the lower face drops up to 6 mm (a mouth opening), by frame.
void deformPose(const face::Face& f, int frame, deform::Pose& pose) {
  pose = deform::restPose(f);
  const float open = 0.5f + 0.5f * std::sin(0.3f * static_cast<float>(frame));
  for (glm::vec3& p : pose.skinPositions) {
    if (p.y < -75.0f) p.y -= 6.0f * open * std::exp(-(p.y + 75.0f) * (p.y + 75.0f) / 2000.0f);
  }
  deform::computeVertexNormals(pose.skinPositions, f.skin.triangles, pose.skinNormals);
}

/// `count` deformed poses of `f` (deformPose's frames 0 … count − 1).
std::vector<deform::Pose> deformedPoses(const face::Face& f, int count) {
  std::vector<deform::Pose> poses(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) deformPose(f, i, poses[static_cast<std::size_t>(i)]);
  return poses;
}

/// One frame per iteration: the next of `poses` (in turn) set and rendered.
void renderFrames(benchmark::State& state, const face::Face& f, const render::Scene& scene,
                  const std::vector<deform::Pose>& poses) {
  render::Renderer r(f, scene);
  core::Image img;
  std::size_t frame = 0;
  for (auto _ : state) {
    r.setPose(poses[frame++ % poses.size()]);
    r.render(img);
  }
}

render::Scene benchScene(int width, int height, int threads) {
  render::Scene s = render::defaultScene();
  s.width = width;
  s.height = height;
  s.spp = 4;
  s.threads = threads;
  return s;
}

fs::path benchDir() {
  const fs::path d = fs::temp_directory_path() / ("faceanim_bench_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// --- Scene update: refit (arg 0) against rebuilds at low (1) and medium (2) quality.

struct EmbreeSkin {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = nullptr;
  RTCGeometry geom = nullptr;
  float* vertices = nullptr;

  explicit EmbreeSkin(RTCBuildQuality quality) {
    const face::TriMesh& m = testFace().skin;
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(scene, quality == RTC_BUILD_QUALITY_MEDIUM ? quality : RTC_BUILD_QUALITY_LOW);
    geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 12, m.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                               RTC_FORMAT_UINT3, 12, m.triangles.size()));
    std::memcpy(vertices, m.positions.data(), m.positions.size() * 12);
    std::memcpy(idx, m.triangles.data(), m.triangles.size() * 12);
    rtcSetGeometryBuildQuality(geom, quality);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcCommitScene(scene);
  }
  ~EmbreeSkin() {
    rtcReleaseGeometry(geom);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  void update(const deform::Pose& pose) {
    std::memcpy(vertices, pose.skinPositions.data(), pose.skinPositions.size() * 12);
    rtcUpdateGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geom);
    rtcCommitScene(scene);
  }
};

RTCBuildQuality qualityArg(int64_t a) {
  return a == 0 ? RTC_BUILD_QUALITY_REFIT : a == 1 ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM;
}

void BM_SceneUpdate(benchmark::State& state) {
  EmbreeSkin skin(qualityArg(state.range(0)));
  deform::Pose a, b;
  deformPose(testFace(), 3, a);
  deformPose(testFace(), 9, b);
  int i = 0;
  for (auto _ : state) skin.update(++i % 2 ? a : b);
  state.SetLabel(state.range(0) == 0 ? "refit" : state.range(0) == 1 ? "rebuild low" : "rebuild medium");
}
BENCHMARK(BM_SceneUpdate)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

/// Primary rays of a 640×480 portrait, one per pixel.
std::vector<RTCRayHit> primaryRays() {
  const render::Scene s = benchScene(640, 480, 1);
  const render::CameraRays cam(s.camera, s.width, s.height);
  std::vector<RTCRayHit> rays(static_cast<std::size_t>(s.width * s.height));
  std::size_t i = 0;
  // Tile order (16×16), as the renderer traces them.
  for (int ty = 0; ty < s.height; ty += 16) {
    for (int tx = 0; tx < s.width; tx += 16) {
      for (int y = ty; y < ty + 16; ++y) {
        for (int x = tx; x < tx + 16; ++x, ++i) {
          const render::Ray r = cam.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
          RTCRayHit& h = rays[i];
          h.ray = {r.origin.x, r.origin.y, r.origin.z, 0.0f, r.direction.x, r.direction.y,
                   r.direction.z, 0.0f, std::numeric_limits<float>::infinity(), 0xffffffffU, 0, 0};
          h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        }
      }
    }
  }
  return rays;
}

// Tracing: single rtcIntersect1 calls (arg 0) against 256-ray streams (arg 1), and the
// BVH left by a refit (arg 2: stream after refit) against one rebuilt (arg 1).
void BM_TracePrimary(benchmark::State& state) {
  EmbreeSkin skin(state.range(0) == 2 ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_LOW);
  deform::Pose pose;
  deformPose(testFace(), 5, pose);
  skin.update(pose);
  const std::vector<RTCRayHit> rays0 = primaryRays();
  std::vector<RTCRayHit> rays = rays0;
  RTCIntersectContext ctx;
  for (auto _ : state) {
    state.PauseTiming();
    rays = rays0;
    state.ResumeTiming();
    rtcInitIntersectContext(&ctx);
    if (state.range(0) == 0) {
      for (RTCRayHit& r : rays) rtcIntersect1(skin.scene, &ctx, &r);
    } else {
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      for (std::size_t i = 0; i < rays.size(); i += 256) {
        rtcIntersect1M(skin.scene, &ctx, &rays[i], 256, sizeof(RTCRayHit));
      }
    }
    benchmark::DoNotOptimize(rays.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
  state.SetLabel(state.range(0) == 0 ? "rtcIntersect1" : state.range(0) == 1 ? "rtcIntersect1M" : "rtcIntersect1M, refit BVH");
}
BENCHMARK(BM_TracePrimary)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Shading: one light's shadeLight per call, over varied normals.
void BM_ShadeLight(benchmark::State& state) {
  const render::Scene s = render::defaultScene();
  const render::MaterialParams& m = s.material(face::Material::kSkin);
  std::vector<glm::vec3> normals(4096);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const float a = 0.0015f * static_cast<float>(i);
    normals[i] = glm::normalize(glm::vec3(std::sin(a), std::cos(3.0f * a), 1.0f));
  }
  const glm::vec3 eye(0.0f, 0.0f, 1.0f);
  glm::vec3 sum(0.0f);
  for (auto _ : state) {
    for (const glm::vec3& n : normals) {
      for (const render::Light& l : s.lights) sum += render::shadeLight(m, n, l.direction, eye, l.colour);
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(normals.size() * s.lights.size()));
}
BENCHMARK(BM_ShadeLight);

core::Image renderedImage(int w, int h) {
  render::Renderer r(testFace(), benchScene(w, h, 0));
  core::Image img;
  r.render(img);
  return img;
}

// Image writing: PNG at compression level = arg (0, 1, 6), and EXR (arg -1).
void BM_WriteImage(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  const int level = static_cast<int>(state.range(2));
  const core::Image img = renderedImage(w, h);
  const fs::path dir = benchDir();
  output::WriteOptions o;
  o.pngCompression = level < 0 ? 1 : level;
  const fs::path file = dir / (level < 0 ? "frame.exr" : "frame.png");
  for (auto _ : state) output::writeImage(file, img, o);
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
  state.SetLabel(level < 0 ? "EXR half" : "PNG level " + std::to_string(level));
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteImage)
    ->Args({640, 480, 0})->Args({640, 480, 1})->Args({640, 480, 6})->Args({640, 480, -1})
    ->Args({1920, 1080, 1})->Args({1920, 1080, 6})->Args({1920, 1080, -1})
    ->Unit(benchmark::kMillisecond);

// Whole frames: pose update + render, at width × height, 4 spp, on `threads` threads.
void BM_Frame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  renderFrames(state, testFace(), benchScene(w, h, static_cast<int>(state.range(2))),
               deformedPoses(testFace(), 8));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Frame)
    ->Args({640, 480, 1})->Args({640, 480, 2})->Args({1920, 1080, 1})->Args({1920, 1080, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

/// One frame per iteration, as renderFrames, handed to a FrameWriter (PNG level 1) that
/// compresses on its own thread while the next frame traces.
void writeFrames(benchmark::State& state, const face::Face& f, const render::Scene& scene,
                 const std::vector<deform::Pose>& poses) {
  render::Renderer r(f, scene);
  const fs::path dir = benchDir();
  output::WriteOptions o;
  o.pngCompression = 1;
  {
    output::FrameWriter writer(o, 2);
    int frame = 0;
    for (auto _ : state) {
      r.setPose(poses[static_cast<std::size_t>(frame) % poses.size()]);
      core::Image img;
      r.render(img);
      writer.submit(dir / output::frameFileName(frame % 16 + 1, 16, "png"), std::move(img));
      ++frame;
    }
    writer.finish();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}

// The whole run: render every frame and hand it to the FrameWriter.
void BM_FramesWritten(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  writeFrames(state, testFace(), benchScene(w, h, static_cast<int>(state.range(2))),
              deformedPoses(testFace(), 8));
}
BENCHMARK(BM_FramesWritten)
    ->Args({640, 480, 2})->Args({1920, 1080, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The bundled face (data/face), at rest, rendered and written through the FrameWriter.
void BM_BundledFaceFramesWritten(benchmark::State& state) {
  const face::Face& f = bundledFace();
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  writeFrames(state, f, benchScene(w, h, static_cast<int>(state.range(2))), {deform::restPose(f)});
  state.SetLabel(std::to_string(f.skin.triangles.size()) + " skin triangles");
}
BENCHMARK(BM_BundledFaceFramesWritten)
    ->Args({640, 480, 1})->Args({640, 480, 2})->Args({1920, 1080, 1})->Args({1920, 1080, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The bundled face's skin subdivision (scene [skin] subdivision = levels): a frame of a
// posed face (setPose, which subdivides the deformed cage, and render) at width ×
// height, 4 spp, on this thread alone, so that CPU time is the frame's.
void BM_SkinSubdivision(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  render::Scene s = benchScene(w, h, 1);
  s.skin.subdivisionLevels = static_cast<int>(state.range(2));
  renderFrames(state, bundledFace(), s, deformedPoses(bundledFace(), 4));
}
BENCHMARK(BM_SkinSubdivision)
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Args({1920, 1080, 0})
    ->Args({1920, 1080, 1})
    ->Unit(benchmark::kMillisecond);

// The bundled face's frame (pose update, fibre curves and render) at width × height, 4
// spp, on one thread, with its hair, brows and lashes (arg 1) or with [fibres] enabled =
// false (arg 0). CPU time: the cost of the fibres (docs/performance.md, "Fibres").
void BM_BundledFaceFibres(benchmark::State& state) {
  const face::Face& f = bundledFace();
  render::Scene s =
      benchScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1);
  s.fibres.enabled = state.range(2) != 0;
  renderFrames(state, f, s, {deform::restPose(f)});
  state.SetLabel(s.fibres.enabled ? std::to_string(f.fibres.fibres.size()) + " fibres"
                                  : "no fibres");
}
BENCHMARK(BM_BundledFaceFibres)
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({1920, 1080, 0})
    ->Args({1920, 1080, 1})
    ->Unit(benchmark::kMillisecond);

// The skin's shading (render/skin.h) on the bundled face's frame at width × height, 4
// spp, one thread, no fibres (so the skin is most of the picture): arg 0 Green's wrap
// with no detail (scattering = false, pores, blotches, beard and lip lines 0), 1 the
// pre-integrated scattering alone, 2 everything (the default). CPU time
// (docs/performance.md, "Skin shading").
void BM_BundledFaceSkin(benchmark::State& state) {
  render::Scene s =
      benchScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1);
  s.fibres.enabled = false;
  const auto mode = state.range(2);
  render::SkinLook& look = s.skin.look;
  look.scattering = mode >= 1;
  if (mode < 2) look.pores = look.blotches = look.beard = look.lipLines = 0.0f;
  renderFrames(state, bundledFace(), s, {deform::restPose(bundledFace())});
  state.SetLabel(mode == 0 ? "wrap, no detail" : mode == 1 ? "scattering" : "scattering + detail");
}
BENCHMARK(BM_BundledFaceSkin)
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Args({1920, 1080, 0})
    ->Args({1920, 1080, 2})
    ->Unit(benchmark::kMillisecond);

// A bundled face's frame stage by stage, on one thread (a one-slot task arena, so each
// stage's thread CPU time is its cost): the pose (the skin's subdivision and normals, the
// fibres' curves), the BVHs (the skin's refit in the shading and occlusion scenes, the
// fibres' rebuild), the per-vertex ambient occlusion, the tiles (camera rays, shading,
// shadow and penumbra rays) and the PNG (level 1). Counters: ms per frame of each stage.
// Args: width, height, fibres (0: [fibres] enabled = false), adaptive sampling (1: on).
void BM_BundledFaceStages(benchmark::State& state) {
  const face::Face& f = bundledFace();
  render::Scene s =
      benchScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1);
  s.fibres.enabled = state.range(2) != 0;
  const deform::Pose rest = deform::restPose(f);
  const std::vector<deform::Pose> poses = deformedPoses(f, 4);
  const fs::path dir = benchDir();
  fs::create_directories(dir);
  output::WriteOptions o;
  o.pngCompression = 1;
  tbb::task_arena arena(1);
  arena.execute([&] {
    render::FaceGeometry g(f, s.skin.subdivisionLevels, s.fibres.enabled);
    render::SamplePatterns patterns;
    patterns.prepare(s.spp);
    render::AmbientOcclusion ao;
    render::TileRenderer tiles;
    const render::Integrator integrator(s, g, patterns);
    // A = 1: adaptive sampling (adaptive.h), a first pass of one centred sample.
    const bool adaptive = state.range(3) != 0;
    render::SamplePatterns centrePatterns;
    centrePatterns.prepare(1);
    const render::Integrator centre(s, g, centrePatterns, true);
    double oneSample = 0.0;
    core::Image img;
    img.resize(s.width, s.height);
    auto cpu = [] {
      timespec t{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    std::array<double, 5> total{};
    int frame = 0;
    auto run = [&](bool timed) {
      const deform::Pose& p = poses[static_cast<std::size_t>(frame++ % 4)];
      std::array<double, 6> t{};
      t[0] = cpu();
      g.setPose(p);
      t[1] = cpu();
      g.commit();
      t[2] = cpu();
      ao.invalidate();
      ao.update(g, patterns, s.ambient.occlusionMm, rest, p);
      t[3] = cpu();
      tiles.render(s, patterns, integrator, img, {}, adaptive ? &centre : nullptr, &g);
      if (timed) oneSample += static_cast<double>(tiles.oneSamplePixels());
      t[4] = cpu();
      output::writeImage(dir / "stage.png", img, o);
      t[5] = cpu();
      if (timed)
        for (std::size_t i = 0; i < 5; ++i) total[i] += t[i + 1] - t[i];
    };
    run(false);  // the occlusion's rest pose, traced once
    for (auto _ : state) run(true);
    const char* names[] = {"pose_ms", "bvh_ms", "ao_ms", "tiles_ms", "png_ms"};
    for (std::size_t i = 0; i < 5; ++i)
      state.counters[names[i]] =
          benchmark::Counter(1e3 * total[i], benchmark::Counter::kAvgIterations);
    if (adaptive)
      state.counters["one_sample_pct"] =
          benchmark::Counter(100.0 * oneSample / (static_cast<double>(s.width) * s.height),
                             benchmark::Counter::kAvgIterations);
  });
  fs::remove_all(dir);
}
BENCHMARK(BM_BundledFaceStages)
    ->Args({640, 480, 1, 0})
    ->Args({640, 480, 1, 1})
    ->Args({640, 480, 0, 0})
    ->Args({640, 480, 0, 1})
    ->Args({1920, 1080, 1, 0})
    ->Args({1920, 1080, 1, 1})
    ->Args({1920, 1080, 0, 0})
    ->Args({1920, 1080, 0, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
