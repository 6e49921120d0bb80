// Google Benchmark of the deformation per frame (lib/deform): a Deformer built once and
// reused, as `say` does, and the pure function deform() that builds one per call.
// On the bundled face (data/face) and on a synthetic grid of similar size.

#include <benchmark/benchmark.h>

#include <memory>

#include "deform/deform.h"
#include "deform/grid_face.h"
#include "face/face_io.h"

namespace {

using namespace faceanim;

const face::Face& gridFace() {
  static const face::Face f = deform::testing::makeGridFace(40, 1.0f);  // 6561 vertices
  return f;
}

const face::Face* defaultFace() {
  static const std::unique_ptr<face::Face> f = [] {
    try {
      return std::make_unique<face::Face>(face::loadFace(face::defaultFacePath()));
    } catch (const std::exception&) {
      return std::unique_ptr<face::Face>();
    }
  }();
  return f.get();
}

/// A busy frame: every muscle at half its range, the jaw half open, eyes turned.
core::FaceState busyState(const face::Face& f) {
  core::FaceState s;
  for (const face::Muscle& m : f.muscles) s.contractions.push_back(0.5f * (m.clampMin + m.clampMax));
  s.jawDeg = 0.5f * f.jaw.maxOpenDeg;
  s.gazeDeg = {10.0f, 5.0f};
  return s;
}

void frame(benchmark::State& st, const face::Face* f) {
  if (f == nullptr) {
    st.SkipWithError("the default face could not be loaded");
    return;
  }
  const deform::Deformer deformer(*f);
  const core::FaceState s = busyState(*f);
  deform::Pose pose;
  for (auto _ : st) {
    deformer.deform(s, pose);
    benchmark::DoNotOptimize(pose.skinPositions.data());
  }
  st.counters["vertices"] = static_cast<double>(f->skin.positions.size());
  st.counters["triangles"] = static_cast<double>(f->skin.triangles.size());
}

void pure(benchmark::State& st, const face::Face* f) {
  if (f == nullptr) {
    st.SkipWithError("the default face could not be loaded");
    return;
  }
  const core::FaceState s = busyState(*f);
  for (auto _ : st) {
    deform::Pose pose = deform::deform(*f, s);
    benchmark::DoNotOptimize(pose.skinPositions.data());
  }
}

void BM_DeformerFrame_DefaultFace(benchmark::State& st) { frame(st, defaultFace()); }
void BM_DeformerFrame_Grid(benchmark::State& st) { frame(st, &gridFace()); }
void BM_DeformPure_DefaultFace(benchmark::State& st) { pure(st, defaultFace()); }
void BM_DeformPure_Grid(benchmark::State& st) { pure(st, &gridFace()); }

BENCHMARK(BM_DeformerFrame_DefaultFace)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformerFrame_Grid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformPure_DefaultFace)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformPure_Grid)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
