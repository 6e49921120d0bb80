#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

// The landmarks of the default head: the measured points, lines and axes that the sculpt
// (sculpt.cpp), the skin's mesh (mesher.cpp and its stages) and the rig (rig.cpp) are
// placed by. All lengths are millimetres in the face frame of lib/face/face.h (+x to the
// head's left, +y up, +z towards the viewer; the origin on the midline between the
// eyeball centres); angles say their unit in their name. The anatomical figures are the
// targets of docs/face.md, "Anatomical targets"; the tests check the mesh against them.
// The right side (x < 0) is the one the mesher builds; the left is its mirror image.

namespace faceanim::facegen {

// --- the eyes -------------------------------------------------------------------------

/// The eyeball centres' |x|: half the interpupillary distance 63.
inline constexpr float kEyeX = 31.5f;
/// Eyeball radius (diameter ~24).
inline constexpr float kEyeRadius = 12.0f;
/// Iris radius (diameter 11.7).
inline constexpr float kIrisRadius = 5.85f;
/// Pupil radius (diameter ~4).
inline constexpr float kPupilRadius = 2.0f;
/// The right eyeball's centre (the left one's is its mirror image).
inline constexpr glm::vec3 kRightEyeCentre{-kEyeX, 0.0f, 0.0f};
/// Inner eye corners' |x|: intercanthal width 31.4.
inline constexpr float kCanthusInnerX = 15.7f;
/// Outer eye corners' |x|: biocular width 93, fissure 30.8.
inline constexpr float kCanthusOuterX = 46.5f;
/// The mesh's lid corners, |x| of the lid margin's inner and outer ends: inside the
/// fissure's 28 mm, so that the lids can wrap round the eyeball to meet there instead of
/// leaving a wedge open beside it.
inline constexpr float kLidInnerX = 16.4f;
inline constexpr float kLidOuterX = 44.6f;
/// Front-view (x, y) centre of the right orbit's skin: the middle of the egg that the
/// eye's outer loops grow into, and the centre its loops are stitched round.
inline constexpr glm::vec2 kRightOrbitCentre{-32.0f, 3.0f};

// --- the nose -------------------------------------------------------------------------

/// Height of the soft nasion (the nose's root), a little above the pupils.
inline constexpr float kNasionY = 8.0f;
/// Height of the subnasale (the nose's base): nose height nasion–subnasale 53.
inline constexpr float kSubnasaleY = -45.0f;
/// The right nostril's centre in the nose floor's (x, z): the middle of its dark lens.
inline constexpr glm::vec2 kRightNostrilXZ{-6.7f, 21.4f};

// --- the mouth and chin ---------------------------------------------------------------

/// Height of the stomion, where the closed lips meet on the midline: upper lip sn–sto 23.
inline constexpr float kStomionY = -68.0f;
/// Height of the menton, the chin's bottom: face height n–gn 123, lower face sn–gn 70.
inline constexpr float kMentonY = -115.0f;
/// Mouth corners' |x| (cheilion): mouth width 54.
inline constexpr float kMouthHalfWidth = 27.0f;
/// Upper vermilion height on the cupid's bow, 8–10.
inline constexpr float kUpperVermilion = 8.5f;
/// Lower vermilion height on the midline, 9–11.
inline constexpr float kLowerVermilion = 10.0f;

// --- the ears -------------------------------------------------------------------------

/// Height and depth of the ear canal's opening (the concha's centre): it lies where the
/// sideways line at this height and depth leaves the side of the head.
inline constexpr float kEarCanalY = -19.0f;
inline constexpr float kEarCanalZ = -88.0f;
/// The auricle's long axis leans back from the vertical by this much.
inline constexpr float kEarTiltDeg = 15.0f;

// --- the head's and neck's axes, the bottom cut ---------------------------------------

/// Depth of the head's vertical axis (x = 0), round which the hairline's azimuth runs.
inline constexpr float kHeadAxisZ = -72.0f;

/// The depth of the neck's axis (x = 0) at height y: the neck leans forward, its centre
/// moving back ~21 mm for every 100 mm down.
inline float neckAxisZ(float y) {
  return -88.0f + 0.21f * (y + 100.0f);
}

/// The flat cut under the chest and shoulders: the bottom of the portrait frame.
inline constexpr float kBustCutY = -290.0f;
/// The skin's lowest row of vertices, just above the cut (the bottom pole lies on it).
inline constexpr float kSkinBottomRowY = -284.0f;

// --- the hairline ---------------------------------------------------------------------

/// The hairline's knots: height (mm) at |azimuth| (rad, 0 = front, π = back, about the
/// head's axis) through the forehead, temples, the sideburns in front of the ears, above
/// the ears and the nape. An adult man's: a slight recession at each temple (the line
/// rises ~4 mm over the outer third of the forehead before it turns down to the
/// temples); the sideburn, knots 5 to 8, is a strip ~12 mm wide in front of the ear,
/// squared off at the bottom.
inline constexpr float kHairlineAzimuthRad[] = {0.0f,  0.25f, 0.48f, 0.62f, 0.9f, 1.16f, 1.22f,
                                                1.33f, 1.39f, 1.5f,  2.05f, 2.4f, 3.15f};
inline constexpr float kHairlineY[] = {75.0f, 75.8f, 79.0f, 75.5f, 60.0f,  38.0f, 6.0f,
                                       3.0f,  20.0f, 24.0f, 24.0f, -18.0f, -52.0f};
static_assert(sizeof(kHairlineAzimuthRad) == sizeof(kHairlineY));

// --- the brows ------------------------------------------------------------------------

/// The brow's knots from its head to its tail: |x|, and the heights of its lower and
/// upper edges there. The lower edge just below the orbital rim at the head, at the rim
/// over the pupil, a few mm above it at the tail; the arch's peak ~0.95 eye widths from
/// the inner corner; ~9 mm tall at the blunt head, tapering to a point at the tail.
inline constexpr float kBrowX[] = {14.0f, 17.0f, 21.0f, 31.5f, 42.0f, 47.0f, 51.5f};
inline constexpr float kBrowLowerY[] = {12.0f, 12.2f, 12.9f, 14.4f, 16.0f, 16.4f, 16.6f};
inline constexpr float kBrowUpperY[] = {18.0f, 20.0f, 21.4f, 22.6f, 22.6f, 20.8f, 17.0f};
static_assert(sizeof(kBrowX) == sizeof(kBrowLowerY) && sizeof(kBrowX) == sizeof(kBrowUpperY));

}  // namespace faceanim::facegen
