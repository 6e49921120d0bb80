// Adaptive sampling ([image] adaptive, adaptive.h): the decision depends on the frame
// alone, edges keep the full pattern, the smooth rest one sample, and the look stays
// near the full pattern's.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deform/normals.h"
#include "deform/pose.h"
#include "face/face_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/fixtures/render_checks.h"
#include "tests/fixtures/test_face.h"

namespace faceanim::render {
namespace {

Scene adaptiveScene(int width, int height, int spp) {
  Scene s = fixtures::smallScene(width, height, spp);
  s.adaptive = true;
  return s;
}

/// The mean absolute difference of two images' colour channels.
double meanDifference(const Image& a, const Image& b) {
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c)
        sum += std::abs(static_cast<double>(a.at(x, y)[c] - b.at(x, y)[c]));
  return sum / (3.0 * a.width * a.height);
}

TEST(AdaptiveSampling, SameBitsOnOneAndTwoThreads) {
  const face::Face f = fixtures::makeTestFace();
  const deform::Pose rest = deform::restPose(f);
  const Scene s = adaptiveScene(64, 48, 4);
  EXPECT_TRUE(fixtures::sameBits(fixtures::renderOnThreads(f, s, 1, rest),
                                 fixtures::renderOnThreads(f, s, 2, rest)));
}

TEST(AdaptiveSampling, SameBitsOnOneAndTwoThreadsWithTheFibres) {
  // The bundled face: its hair, brows and lashes are the edges that get the pattern.
  const face::Face f = face::loadFace(face::defaultFacePath());
  ASSERT_FALSE(f.fibres.empty());
  const deform::Pose rest = deform::restPose(f);
  Scene s = adaptiveScene(80, 60, 4);
  const Image a = fixtures::renderOnThreads(f, s, 1, rest);
  EXPECT_TRUE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 2, rest)));
  // And it is rendered adaptively: the full pattern everywhere differs.
  s.adaptive = false;
  EXPECT_FALSE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 1, rest)));
}

TEST(AdaptiveSampling, SmoothPixelsKeepOneSampleAndSilhouettesThePattern) {
  const face::Face f = fixtures::makeTestFace();
  Scene s = adaptiveScene(64, 48, 4);
  s.background.transparent = true;  // alpha = coverage
  Renderer r(f, s);
  Image img;
  r.render(img);
  const double share = r.oneSampleShare();
  EXPECT_GT(share, 0.5);  // the background and the inside of the surfaces
  EXPECT_LT(share, 1.0);
  // A pixel of one sample is covered or not; only pixels with the full pattern can be
  // partly covered, and the silhouette has them.
  int partial = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y)[3] > 0.0f && img.at(x, y)[3] < 1.0f) ++partial;
  EXPECT_GT(partial, 0);
  EXPECT_LT(partial, static_cast<int>(std::lround((1.0 - share) * s.width * s.height)) + 1);
  // Rendered again by the same renderer: the same bits (no state carried over).
  Image again;
  r.render(again);
  EXPECT_TRUE(fixtures::sameBits(img, again));
}

TEST(AdaptiveSampling, StaysAsCloseToManySamplesAsTheFullPattern) {
  const face::Face f = fixtures::makeTestFace();
  const deform::Pose rest = deform::restPose(f);
  Scene s = adaptiveScene(64, 48, 4);
  const Image adaptive = fixtures::renderOnThreads(f, s, 1, rest);
  s.adaptive = false;
  const Image uniform = fixtures::renderOnThreads(f, s, 1, rest);
  s.spp = 64;
  const Image reference = fixtures::renderOnThreads(f, s, 1, rest);
  const double eu = meanDifference(uniform, reference);
  const double ea = meanDifference(adaptive, reference);
  EXPECT_GT(eu, 0.0);
  EXPECT_LT(ea, 1.1 * eu) << "adaptive " << ea << ", full pattern " << eu;
}

TEST(AdaptiveSampling, NothingToAdaptAtOneSample) {
  // At 1 spp there is nothing to adapt: the same bits as without the key.
  const face::Face f = fixtures::makeTestFace();
  const deform::Pose rest = deform::restPose(f);
  Scene s = adaptiveScene(32, 24, 1);
  const Image a = fixtures::renderOnThreads(f, s, 1, rest);
  s.adaptive = false;
  EXPECT_TRUE(fixtures::sameBits(a, fixtures::renderOnThreads(f, s, 1, rest)));
}

TEST(AdaptiveSampling, SceneKey) {
  EXPECT_FALSE(defaultScene().adaptive);
  EXPECT_TRUE(parseScene("[image]\nadaptive = true\n", "s.toml").adaptive);
  EXPECT_FALSE(parseScene("[image]\nadaptive = false\n", "s.toml").adaptive);
  // Located errors: the value's line and column, the key's.
  auto firstLine = [](const std::string& m) { return m.substr(0, m.find('\n')); };
  EXPECT_EQ(firstLine(fixtures::sceneError("[image]\nadaptive = 1\n")),
            "s.toml:2:12: error: [image] adaptive must be true or false, not an integer");
  EXPECT_EQ(firstLine(fixtures::sceneError("[image]\nadaptiv = true\n")),
            "s.toml:2:1: error: unknown key \"adaptiv\" in [image] (did you mean \"adaptive\"?)");
}

}  // namespace
}  // namespace faceanim::render
