#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "landmarks.h"

// The shape of the default head as an implicit field: the skin is the zero set of
// headField(p), negative inside. Big forms are smooth unions of ellipsoids and
// capsules (skull, midface, cheekbones, jaw, neck and shoulders, nose; the ears are
// separate shells, see ear.cpp); details are small offsets added to the field (lips,
// philtrum, nasolabial folds, hair). All numbers are millimetres in the face frame of
// lib/face/face.h; the landmarks they are placed by are in landmarks.h.

namespace faceanim::facegen {

/// π, and degrees to radians as deg · π / 180 (in that order of operations).
inline constexpr float kPi = 3.14159265358979f;
constexpr float degToRad(float deg) { return deg * kPi / 180.0f; }

/// The signed field of the whole head and neck; < 0 inside.
float headField(const glm::vec3& p);

/// The lip line (stomion line) at x: the height where the closed lips meet.
float lipLineY(float x);
/// Upper vermilion height above the lip line at x (cupid's bow, tapering to the corner).
float upperVermilionHeight(float x);
/// Lower vermilion height below the lip line at x (fuller in the middle third).
float lowerVermilionHeight(float x);
/// The vermilion heights' fall-off from 1 at the middle towards the corner at x: full
/// across the middle, tapering late and quickly (blunt at the corner, not pointed).
float vermilionTaper(float x);
/// The lips' offset (mm, along the face's front) added to the muzzle at front-view
/// position (x, y): the vermilion's graded protrusion, the tubercle, the white roll,
/// the philtrum, the labiomental fold and the tucked-in corners.
float lipOffset(float x, float y);

/// Height of the hairline at azimuth `azimuthRad` around the head's vertical axis
/// (0 = front, ±π = back).
float hairlineY(float azimuthRad);
/// The azimuth of p around the head's vertical axis through (0, ·, kHeadAxisZ), in radians.
float headAzimuth(const glm::vec3& p);

/// The gradient of headField by central differences (not normalised).
glm::vec3 fieldGradient(const glm::vec3& p);

/// The outermost surface point on the ray from `origin` along the unit vector `dir`,
/// searching from `maxT` inwards; origin must be inside the head.
glm::vec3 castInward(const glm::vec3& origin, const glm::vec3& dir, float maxT);
/// The first surface point on the ray from `origin` (inside the head) along the unit
/// vector `dir`, marching outwards up to `maxT`: the nearest exit, where castInward
/// finds the farthest (they differ where a ray passes over the shoulders).
glm::vec3 castOutward(const glm::vec3& origin, const glm::vec3& dir, float maxT);
/// The frontmost surface point at front-view position (x, y).
glm::vec3 projectFront(float x, float y);

float smoothstep(float e0, float e1, float x);

}  // namespace faceanim::facegen
