#pragma once

// Facial anatomy for the skin's look: where the skin is oily and where it is flushed,
// estimated from the eyes' landmarks. tools/facegen writes these into the default
// face's files; the loaders give them to faces whose files have none (Waters' face).

#include <vector>

#include <glm/vec3.hpp>

#include "face/face.h"

namespace faceanim::face {

/// The zones of a skin point `p` (rest pose) of `face`: oil on the forehead and the
/// nose (the "T-zone"), flush on the cheeks, the nose tip and the ears, each 0..1 with
/// smooth edges, measured in eye separations from the point between the eyeball
/// centres so that any face's proportions carry it (63 mm when the eyes are not set).
SkinZone skinZoneAt(const Face& face, glm::vec3 p);

/// skinZoneAt of every skin vertex of `face` at rest, in order.
std::vector<SkinZone> skinZonesFromLandmarks(const Face& face);

}  // namespace faceanim::face
