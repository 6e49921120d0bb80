#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "face/face.h"

// The builder that the skin's stages (mesher.cpp) add their vertices and triangles to:
// the right half of the skin (x ≤ 0) with the midline, and the per-vertex facts the
// rig needs later (which part a vertex belongs to, which lip, its lid weights). At the
// end it is mirrored into the whole skin (mirrorSkin).

namespace faceanim::facegen {

/// Which part of the skin a vertex belongs to; the jaw weights depend on it.
enum class Part : std::uint8_t { kSkin, kLipInner, kCavity, kTongue, kEyeCup, kEar };

/// The right half of the skin: vertices with x ≤ 0 (midline ones flagged) and the
/// triangles among them.
struct HalfMesh {
  std::vector<glm::vec3> pos;
  std::vector<std::uint8_t> midline;
  std::vector<std::int8_t> lipSide;  ///< +1 upper lip set, −1 lower lip set, 0 neither
  std::vector<Part> part;
  std::vector<float> cavityWeight;  ///< jaw weight of cavity vertices (−1: computed)
  std::vector<float>
      lipScale;  ///< the lips' inner rings are narrower: x / lipScale is on the lip line
  std::vector<float> lipDepthMm;         ///< and set back: z + lipDepthMm is the lip line's depth
  std::vector<float> upperLid;           ///< share of the upper lid's turn (face::Lids)
  std::vector<float> lowerLid;           ///< share of the lower lid's turn
  std::vector<std::uint8_t> onHairline;  ///< a grid vertex moved onto the hairline
  std::vector<glm::uvec3> tris;
  std::vector<face::Material> mats;

  /// Adds a vertex (on the midline: x = 0; never beyond it) and returns its index.
  std::uint32_t add(glm::vec3 p, bool mid, Part pt, int side = 0, float cw = -1.0f);
  /// Adds a triangle, counter-clockwise seen from outside; degenerate ones are dropped.
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, face::Material m);
  /// The quad a b c d (in that order round it) as the triangles a b c and a c d.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, face::Material m);
};

/// A loop (or an open chain) of vertex indices, indexed by position along it.
class Ring {
 public:
  explicit Ring(int size = 0) : ids_(static_cast<std::size_t>(size), 0) {}
  std::uint32_t& operator[](int m) { return ids_[static_cast<std::size_t>(m)]; }
  std::uint32_t operator[](int m) const { return ids_[static_cast<std::size_t>(m)]; }

 private:
  std::vector<std::uint32_t> ids_;
};

/// How far p lies above the hairline (mm; negative below it).
float aboveHairline(const glm::vec3& p);

/// A skin triangle with its material from where it lies: hair where all three corners
/// are on or above the hairline (the grid vertices next to it are moved onto it, so the
/// hair's edge follows mesh edges), else plain skin. (The brows are drawn by the eye's
/// loops, the nostrils are lenses of their own.)
void skinTri(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c);
/// The quad a b c d as the skin triangles a b c and a c d.
void skinQuad(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d);
/// The quad a b c d as two skin triangles split along a–c when `alongAC`, else along b–d.
void skinQuadSplit(HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
                   bool alongAC);
/// Whether a–c is the quad's shorter diagonal (or as long as b–d).
bool acIsShorter(const HalfMesh& h, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                 std::uint32_t d);

/// Fills `face`'s skin with `h` and its mirror image: the vertices no triangle uses are
/// dropped, every vertex off the midline gets a partner at −x (face.mirrorOf), every
/// triangle a mirrored twin; also the lid weights. Returns, for each vertex of the skin,
/// the half-mesh vertex it comes from.
std::vector<std::uint32_t> mirrorSkin(const HalfMesh& h, face::Face& face);

}  // namespace faceanim::facegen
