#include "face/face.h"

#include <cmath>

namespace faceanim::face {
namespace {

constexpr std::array<std::string_view, static_cast<size_t>(Material::kCount)> kMaterialNames = {
    "skin", "lips", "brow", "hair", "cavity", "tongue", "gums", "teeth", "sclera", "iris", "pupil"};

}  // namespace

std::string_view materialName(Material m) {
  const auto i = static_cast<size_t>(m);
  return i < kMaterialNames.size() ? kMaterialNames[i] : "unknown";
}

Material materialFromName(std::string_view name) {
  for (size_t i = 0; i < kMaterialNames.size(); ++i)
    if (kMaterialNames[i] == name) return static_cast<Material>(i);
  return Material::kCount;
}

std::string_view linesName(Wrinkle::Lines l) {
  switch (l) {
    case Wrinkle::Lines::kHorizontal: return "horizontal";
    case Wrinkle::Lines::kVertical: return "vertical";
    case Wrinkle::Lines::kRadial: return "radial";
  }
  return "horizontal";
}

glm::vec3 estimatedHeadPivot(const Face& face) {
  const glm::vec3 mid = 0.5f * (face.eyes[0].centre + face.eyes[1].centre);
  float ipd = std::abs(face.eyes[1].centre.x - face.eyes[0].centre.x);
  if (!(ipd > 0.0f)) ipd = 63.0f;  // no eyes placed: an adult's
  return {0.0f, mid.y - 1.6f * ipd, mid.z - 1.4f * ipd};
}

std::string_view tagName(VertexTag t) {
  switch (t) {
    case VertexTag::kUpper: return "UPPER";
    case VertexTag::kLower: return "LOWER";
    case VertexTag::kBoth: return "BOTH";
    case VertexTag::kNone: return "NONE";
    case VertexTag::kJawRot: return "JAWROT";
  }
  return "?";
}

std::string_view tagName(MotionTag t) {
  switch (t) {
    case MotionTag::kUpper: return "UPPER";
    case MotionTag::kLower: return "LOWER";
    case MotionTag::kBoth: return "BOTH";
    case MotionTag::kJawRot: return "JAWROT";
  }
  return "?";
}

std::string_view regionName(Region r) {
  switch (r) {
    case Region::kUpper: return "upper";
    case Region::kIntermediate: return "intermediate";
    case Region::kLower: return "lower";
  }
  return "?";
}

// Table 1 of the paper, row = motion, column = vertex tag UPPER LOWER BOTH NONE JAWROT.
bool moves(MotionTag motion, VertexTag vertex) {
  static constexpr bool kTable[4][5] = {
      /* UPPER  */ {true, false, true, false, false},
      /* LOWER  */ {false, true, true, false, false},
      /* BOTH   */ {true, true, true, false, false},
      /* JAWROT */ {false, true, true, false, true},
  };
  return kTable[static_cast<int>(motion)][static_cast<int>(vertex)];
}

int Face::findMuscle(std::string_view n) const {
  for (size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Face::muscleNames() const {
  std::vector<std::string> names;
  names.reserve(muscles.size());
  for (const Muscle& m : muscles) names.push_back(m.name);
  return names;
}

}  // namespace faceanim::face
