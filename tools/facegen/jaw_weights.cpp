// The jaw weights of the skin (paper section 4.3, Figure 1), and the regions and vertex
// tags that follow from them.

#include <algorithm>
#include <cmath>
#include <vector>

#include "sculpt.h"
#include "skin_stages.h"

namespace faceanim::facegen {

using glm::vec3;

void assignJawWeights(const HalfMesh& h, const std::vector<std::uint32_t>& src, face::Face& face) {
  const face::TriMesh& skin = face.skin;
  const std::size_t n = skin.positions.size();
  // 1 on the chin and lower lip, 0 on the upper face, a smooth band through the mouth
  // corners that widens over the cheeks.
  face.jawWeights.assign(n, 0.0f);
  face.vertexTags.assign(n, face::VertexTag::kUpper);
  face.regions.assign(n, face::Region::kUpper);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t hv = src[i];
    const vec3 p = skin.positions[i];
    const float ax = std::abs(p.x);
    float w = 0.0f;
    face::VertexTag tag = face::VertexTag::kBoth;
    switch (h.part[hv]) {
      case Part::kTongue:
        w = 1.0f;
        tag = face::VertexTag::kJawRot;
        break;
      case Part::kCavity:
        w = h.cavityWeight[hv];
        tag = face::VertexTag::kJawRot;
        break;
      case Part::kEyeCup:
      case Part::kEar:
        w = 0.0f;
        break;
      case Part::kSkin:
      case Part::kLipInner: {
        // Depth behind the front of the closed lips; the lips' inner surface takes its lip
        // line's, so that its weights join the cavity's at the corners however deep the
        // commissures are set back.
        const float behindLips = std::max(8.0f - p.z - h.lipDepthMm[hv], 0.0f);
        // Height below the line of the closed lips, extended back and up to the joints.
        const float line = lipLineY(std::min(ax, kMouthHalfWidth)) + 0.36f * behindLips;
        const float below = line - p.y;
        const float band = 5.0f + 0.75f * std::max(ax - 22.0f, 0.0f) + 0.1f * behindLips;
        const float base = smoothstep(-band, band, below);
        const float lipX = ax / h.lipScale[hv];
        const float corner = smoothstep(kMouthHalfWidth - 15.0f, kMouthHalfWidth - 0.5f, lipX);
        const int side = h.lipSide[hv];
        if (side > 0)
          w = base * corner;
        else if (side < 0)
          w = 1.0f - (1.0f - base) * corner;
        else
          w = base;
        // Nothing behind the jaw joints (fading out from z −70 to −96) or down the neck follows
        // the jaw.
        const float mandibleBorder = kMentonY + 0.42f * behindLips;
        const float underJaw = mandibleBorder - p.y;
        w *= smoothstep(-96.0f, -70.0f, p.z) * (1.0f - smoothstep(0.0f, 60.0f, underJaw));
        break;
      }
    }
    if (w < 1e-3f) w = 0.0f;
    if (w > 0.999f) w = 1.0f;
    face.jawWeights[i] = w;
    face::Region region = face::Region::kIntermediate;
    if (w == 0.0f) region = face::Region::kUpper;
    if (w == 1.0f) region = face::Region::kLower;
    face.regions[i] = region;
    if (tag != face::VertexTag::kJawRot) {
      tag = region == face::Region::kUpper   ? face::VertexTag::kUpper
            : region == face::Region::kLower ? face::VertexTag::kLower
                                             : face::VertexTag::kBoth;
    }
    face.vertexTags[i] = tag;
  }
}

}  // namespace faceanim::facegen
