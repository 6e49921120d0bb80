#pragma once

// Facial anatomy for the skin's look: where the skin is oily and where it is flushed.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "face/face.h"

namespace faceanim::render {

/// Where on `face` a skin point `p` (rest pose) lies in the skin's zones, as (oil,
/// flush), each 0..1 with smooth edges: oil on the forehead and the nose (the "T-zone"),
/// flush on the cheeks, the nose tip and the ears. Measured in eye separations from the
/// point between the eyeball centres, so any face's proportions carry it.
glm::vec2 skinZones(const face::Face& face, glm::vec3 p);

}  // namespace faceanim::render
