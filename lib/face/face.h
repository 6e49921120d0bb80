#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "face/fibres.h"

namespace faceanim::face {

// Coordinate frame of every face (ours, and Waters' after import): millimetres,
// right-handed, +y up, +z out of the face towards a frontal viewer, +x to that
// viewer's right (the face's own left), the sagittal plane is x = 0. The origin is on
// the midline at the height and depth of the two eyeball centres.

/// Which muscle actions and motions move a skin vertex (paper section 4.1, Table 1).
enum class VertexTag : std::uint8_t { kUpper, kLower, kBoth, kNone, kJawRot };

/// Which vertices a muscle or motion acts on (paper section 4.1, Table 1). kJawRot is
/// the jaw rotation, which is a motion, not a muscle.
enum class MotionTag : std::uint8_t { kUpper, kLower, kBoth, kJawRot };

/// The regions of the paper's Figure 1: the upper face, the lower face (which the jaw
/// carries) and the intermediate band between them that keeps the skin continuous.
enum class Region : std::uint8_t { kUpper, kIntermediate, kLower };

/// Surface materials; scene files give each one its look by these names
/// (see materialName).
enum class Material : std::uint8_t {
  kSkin, kLips, kBrow, kHair, kCavity, kTongue, kGums, kTeeth, kSclera, kIris, kPupil,
  kCount
};

/// "skin", "lips", "brow", "hair", "cavity", "tongue", "gums", "teeth", "sclera",
/// "iris", "pupil".
std::string_view materialName(Material m);
/// The Material of a name, or Material::kCount when there is none.
Material materialFromName(std::string_view name);

std::string_view tagName(VertexTag t);   ///< "UPPER", "LOWER", "BOTH", "NONE", "JAWROT"
std::string_view tagName(MotionTag t);   ///< "UPPER", "LOWER", "BOTH", "JAWROT"
std::string_view regionName(Region r);   ///< "upper", "intermediate", "lower"

/// Table 1 of the paper: whether a muscle (or the jaw motion) with tag `motion` moves
/// a vertex tagged `vertex`.
bool moves(MotionTag motion, VertexTag vertex);

/// An indexed triangle mesh with one material per triangle. Triangles wind
/// counter-clockwise seen from outside.
struct TriMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<Material> materials;  ///< one per triangle
};

/// A linear muscle (Waters 1987; paper section 4.2, Figure 3).
struct Muscle {
  std::string name;  ///< lower_snake_case; paired muscles end in "_l" / "_r"
  glm::vec3 v1{};    ///< bony attachment: the apex of the zone of influence (V1)
  glm::vec3 v2{};    ///< insertion in the skin (V2); the muscle pulls towards V1
  float zoneDeg = 0; ///< θ: a vertex is inside when the angle between V1→P and V1→V2 ≤ θ
  float fallStart = 0;   ///< Rs, distance from V1
  float fallFinish = 0;  ///< Rf, distance from V1; Rf > Rs > 0
  float springK = 1;     ///< k, the spring constant (mm of displacement per unit of contraction)
  float clampMin = 0;    ///< lowest allowed contraction
  float clampMax = 1;    ///< highest allowed contraction
  MotionTag tag = MotionTag::kBoth;  ///< UPPER, LOWER or BOTH
  int mirror = -1;       ///< index of the left/right partner; -1 for a midline muscle
};

/// The lower jaw turns about the axis through the two jaw joints (paper section 4.3).
struct Jaw {
  glm::vec3 jointRight{};  ///< the condyle on the face's right side (x < 0)
  glm::vec3 jointLeft{};   ///< the condyle on the face's left side (x > 0)
  float maxOpenDeg = 30;   ///< largest opening the rig allows
};

/// Where a skin vertex lies in the skin's zones, each 0..1 with smooth edges: `oil` the
/// oily T-zone (forehead, nose), `flush` the flushed skin with more blood under it
/// (cheeks, nose tip, ears). The renderer blends the skin material's oily gloss and
/// flush colour in by them.
struct SkinZone {
  float oil = 0.0f;
  float flush = 0.0f;
};

/// One eyeball, rigid; both turn together about x and y (paper section 4.4).
struct Eye {
  glm::vec3 centre{};
  float radiusMm = 12;
};

/// The eyelids' rig: each lid turns about an axis through its eyeball's centre,
/// parallel to the line between the eye's corners, so it slides over the eye on a
/// sphere concentric with it and never enters it, and the corners stay put. A skin vertex follows its lid by its lid weight (Face::upperLidWeights,
/// lowerLidWeights), 1 along the lid margin at the middle of the eye and less towards
/// the corners and up into the brow, so the lid margin keeps its shape as it moves.
/// The weights are the margin's angular opening at the vertex's place relative to the
/// middle's: turning both margins by `closeDeg` (together) shuts the whole fissure at
/// once, corners to middle.
struct Lids {
  /// The angular opening of the fissure in the middle of the eye at rest (degrees
  /// about the eye centre, upper margin to lower): an upper lid at −1 comes down by
  /// this much and meets the lower lid's rest margin.
  float closeDeg = 0.0f;
  /// The turning axis of the right eye's lids (eyes[0]), unit length, about +x: from the
  /// outer corner towards the inner one; the left eye's is its mirror image (x, −y, −z),
  /// so a positive lift turns both the same way. A turn by −θ about it lifts a lid by θ.
  glm::vec3 axisRight{1.0f, 0.0f, 0.0f};
  float upperRaiseDeg = 0.0f;  ///< how far an upper lid at +1 goes up (AU5)
  float lowerRaiseDeg = 0.0f;  ///< how far a lower lid at +1 goes up (AU6/AU7)
  float lowerDropDeg = 0.0f;   ///< how far a lower lid at −1 goes down
  /// Share of the eyes' pitch the upper and lower lids follow (a downward gaze lowers
  /// the upper lid; Evinger 1991 measures ~0.9 for the upper lid, less for the lower).
  float followGazeUpper = 0.0f;
  float followGazeLower = 0.0f;

  /// Whether the face has lids at all (a Waters import has none: every weight 0).
  bool present() const { return closeDeg > 0.0f; }
};

/// The head's turn (core::FaceState::headDeg) about a pivot in the neck. A skin vertex
/// turns by its head weight's share of the rotation (Face::headWeights): 1 over the
/// whole head, falling smoothly to 0 down the neck, 0 on the shoulders. The upper teeth,
/// the lower teeth (after the jaw), the eyes and the tongue turn with the skull.
struct Head {
  /// The point the head turns about: inside the neck on the cervical spine at the level
  /// of C3–C4 (about the height of the jaw's angle), behind the airway
  /// (docs/face.md, "The head").
  glm::vec3 pivot{};
};

/// A muscle that drives a fold or a wrinkle, and how much (the fold's or wrinkle's drive
/// is Σ weight·contraction over its drivers).
struct Driver {
  std::string muscle;  ///< a Face::muscles name
  float weight = 1.0f;
};

/// A fold of the skin that a contraction deepens or a bulge it pushes up (the
/// nasolabial fold of a smile, the cheek a smile pushes up under the eye): every skin
/// vertex within `radiusMm` of the segment from → to (rest pose) moves along its rest
/// normal by depthMm·b(d/radiusMm) per unit of drive, b(t) = (1 − t²)² (a smooth bump,
/// 1 on the segment, 0 at the radius). depthMm < 0 is a groove, > 0 a bulge. Linear in
/// the contractions, like the muscles, so it adds to their displacements. The lips
/// (vertices of lips-material triangles) never fold.
struct Fold {
  std::string name;
  std::vector<Driver> drivers;
  glm::vec3 from{}, to{};
  float radiusMm = 5.0f;
  float depthMm = 0.0f;
};

/// Fine wrinkles that a contraction brings out (forehead lines, the frown's vertical
/// lines, crow's feet, the nose bridge's lines): too fine for the mesh, they shade as
/// grooves that tilt the normal (a wrinkle map), strength clamp(drive, 0, 1). They lie
/// within the ellipsoid of radii (radiiMm.x, radiiMm.y, max of the two) round `centre`
/// (rest pose; x, y as seen from the front), fading to its edge, and run horizontally,
/// vertically, or fan out from `origin` (radial), `spacingMm` apart; `depth` is the
/// grooves' greatest slope at full strength.
struct Wrinkle {
  enum class Lines : std::uint8_t { kHorizontal, kVertical, kRadial };
  std::string name;
  std::vector<Driver> drivers;
  glm::vec3 centre{};
  glm::vec2 radiiMm{10.0f, 10.0f};
  Lines lines = Lines::kHorizontal;
  glm::vec3 origin{};  ///< where radial lines fan out from
  float spacingMm = 5.0f;
  float depth = 0.3f;
};

std::string_view linesName(Wrinkle::Lines l);  ///< "horizontal", "vertical", "radial"

/// The tongue's rig (core::FaceState::tongue): two regions of the tongue, the tip and the
/// back (the dorsum under the soft palate), each move towards a target fixed to the
/// upper jaw. The jaw carries the whole tongue first; then a vertex with tip weight w
/// moves by tip·w·(ridge − the jaw-carried tipAnchor), so at tip = 1 the anchor (the
/// tip's upper front) lands on `ridge` whatever the jaw opening, and likewise for the
/// back with `palate` and backAnchor. Positions are in the rest frame, which is the
/// upper jaw's (the upper teeth never move relative to it). See docs/face.md, "The tongue".
struct Tongue {
  glm::vec3 ridge{};       ///< just behind the upper incisors on the alveolar ridge (t d n l r)
  glm::vec3 palate{};      ///< under the back of the hard palate / the velum (k g)
  glm::vec3 tipAnchor{};   ///< the tongue point that goes to `ridge` (rest pose)
  glm::vec3 backAnchor{};  ///< the tongue point that goes to `palate` (rest pose)
  bool present = false;    ///< false: the face has no tongue rig (a Waters import)
};

/// A face ready to deform: the rest pose and its rig.
struct Face {
  std::string name;    ///< shown by `faceanim info`
  std::string source;  ///< where it was loaded from

  /// The deformable surface: skin, lips, brows, mouth cavity, tongue and gums. Every
  /// per-vertex array below has one entry per skin.positions entry.
  TriMesh skin;
  std::vector<VertexTag> vertexTags;
  std::vector<Region> regions;
  /// Share of the jaw rotation a vertex follows, 0..1: 1 on the chin, 0 on the upper
  /// face, smooth across the intermediate region so the cheeks stretch, never tear.
  std::vector<float> jawWeights;
  /// Share of its eye's upper / lower lid rotation a vertex follows, 0..1 (Lids); 0
  /// away from the eyes. A vertex belongs to the eye on its side (x < 0: eyes[0]).
  /// Empty when the face has no lids.
  std::vector<float> upperLidWeights;
  std::vector<float> lowerLidWeights;
  /// The mirror partner of each vertex (x → −x); a midline vertex is its own partner.
  std::vector<std::uint32_t> mirrorOf;
  /// Each vertex's skin zones (rig.toml's [skin] zones; faces without them get
  /// skinZonesFromLandmarks). Empty = plain skin everywhere.
  std::vector<SkinZone> skinZones;
  /// Share of the head's turn (Head) each vertex follows, 0..1: 1 over the whole head
  /// (and inside the mouth), smoothly down to 0 across the neck, 0 on the shoulders.
  /// Empty = 1 everywhere: the whole face turns rigidly (a face without a neck).
  std::vector<float> headWeights;
  /// Share of the tongue's tip / back motion a vertex follows, 0..1 (Tongue); 0 off the
  /// tongue. Empty when the face has no tongue rig.
  std::vector<float> tongueTipWeights;
  std::vector<float> tongueBackWeights;
  /// How much of its jaw turn a vertex gives up when the lips are sealed
  /// (core::FaceState::lipSeal), 0..1: 1 on the lips, fading to 0 towards the chin, so a
  /// sealed mouth keeps the lips together while the chin takes the opening (deform.h).
  /// Empty when the face has none (the lips then always follow the jaw).
  std::vector<float> lipSealWeights;

  TriMesh upperTeeth;  ///< rigid, turns only with the head (tag NONE)
  TriMesh lowerTeeth;  ///< rigid, turns with the jaw and the head (tag JAWROT)
  /// One eyeball centred at the origin looking down +z (sclera, iris, pupil), placed at
  /// each of `eyes` by an instance transform.
  TriMesh eyeball;
  std::array<Eye, 2> eyes{};  ///< [0] the face's right eye (x < 0), [1] its left eye

  std::vector<Muscle> muscles;
  Jaw jaw;
  Lids lids;  ///< closeDeg 0 when the face has none
  Head head;  ///< rig.toml's [head], or estimatedHeadPivot() for a face without one
  Tongue tongue;  ///< present false when the face has none
  std::vector<Fold> folds;        ///< none in a Waters import
  std::vector<Wrinkle> wrinkles;  ///< none in a Waters import
  /// Hair, brows and lashes rooted on the skin (rig.toml's `fibres` file); empty when
  /// the face has none (a Waters import).
  Fibres fibres;

  /// Index of a muscle by name, or -1.
  int findMuscle(std::string_view name) const;
  std::vector<std::string> muscleNames() const;
};

/// Where the head of a face without a [head] rig turns (Waters' face, a hand-written
/// rig): on the midline 1.6 interpupillary distances below the eyes' midpoint and 1.4
/// behind it, which is the bundled head's pivot (C3–C4) for its 63 mm.
glm::vec3 estimatedHeadPivot(const Face& face);

}  // namespace faceanim::face
