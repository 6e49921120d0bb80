#pragma once

#include <array>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace faceanim::core {

/// Everything that moves the face in one frame: the output of the animation stage and
/// the input of the deformation. Muscle displacements are linear in the contractions,
/// so interpolating states between keyframes interpolates the skin too.
struct FaceState {
  /// One contraction per muscle, in the order of the face's muscle list
  /// (face::Face::muscles). Missing trailing entries count as 0.
  std::vector<float> contractions;
  /// Jaw opening in degrees about the axis through the jaw joints; 0 is closed,
  /// positive opens the mouth.
  float jawDeg = 0.0f;
  /// Where both eyes look, in degrees: x turns about the vertical axis (positive to the
  /// viewer's right, i.e. +x), y about the horizontal axis (positive up). Never about z.
  glm::vec2 gazeDeg{0.0f, 0.0f};
  /// The eyelids of each eye, [0] the face's right (x < 0), [1] its left, as rig
  /// parameters in −1..1 (face::Lids gives their angles):
  ///   upper: −1 shut (AU43/45, down onto the lower lid), 0 rest, +1 fully raised (AU5);
  ///   lower: +1 raised and tightened (AU6/AU7), 0 rest, −1 dropped.
  /// The lids also follow the eyes' pitch (a downward gaze lowers the upper lid); that
  /// is added by the deformation, not here.
  struct Lids {
    float upper = 0.0f;
    float lower = 0.0f;
  };
  std::array<Lids, 2> lids{};
  /// The head's turn about the neck pivot (face::Head), degrees: x yaw (positive turns
  /// the face towards +x, the viewer's right), y pitch (positive up: the chin rises),
  /// z roll (positive tilts the top of the head towards +x). The skull, teeth, eyes and
  /// tongue turn with it; the neck follows by its weights and the shoulders stay.
  glm::vec3 headDeg{0.0f, 0.0f, 0.0f};
  /// The tongue, as rig parameters 0..1 (face::Tongue): `tip` 1 puts the tip on the
  /// alveolar ridge (t d n l r), `back` 1 raises its back against the palate (k g);
  /// 0 and 0 let it lie low on the floor of the mouth (open vowels).
  struct Tongue {
    float tip = 0.0f;
    float back = 0.0f;
  };
  Tongue tongue{};
  /// The lips pressed together, 0..1 (FACS AU24, and every b m p): at 1 the lower lip
  /// stays sealed against the upper one however far the jaw opens (within the few
  /// millimetres speakers open it on a bilabial), the chin and not the lips taking the
  /// jaw's turn.
  float lipSeal = 0.0f;
};

}  // namespace faceanim::core
