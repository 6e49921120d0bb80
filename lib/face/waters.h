#pragma once

#include <cstddef>
#include <filesystem>

#include "core/diagnostics.h"
#include "face/face.h"

namespace faceanim::face {

/// The largest file of Waters' face faceanim reads (faceline.dat, index.dat,
/// muscle.dat): 64 MiB, room for the 1,000,000 vertices or polygons a count may
/// declare (the classic faceline.dat is 9 KB).
inline constexpr std::size_t kMaxWatersFileBytes = std::size_t{64} << 20;

/// Loads Keith Waters' classic face ("geoface": Parke & Waters, Computer Facial
/// Animation, 1996, Appendix 1) from a folder holding faceline.dat, index.dat and
/// muscle.dat (format: docs/face.md, "Waters' face"), and converts it
/// into our Face:
///
/// - Geometry: the half face is mirrored in x = 0; vertices on the midline (x exactly
///   0) are shared, as in his program. Quads (a b c d) become (a b c) + (a c d).
///   His polygons wind clockwise seen from the front; we reverse them so that they
///   wind counter-clockwise seen from outside (decided from the data: the winding
///   whose area-weighted normals point to +z), and swap two vertices of each mirrored
///   triangle to keep it. Centimetres become millimetres.
/// - Origin: our frame puts it on the midline at the height and depth of the eyeball
///   centres. His face has no eyeballs, so we estimate them: each eye centre is the
///   centroid of the eye opening (the boundary loop of the mesh around each eye,
///   found from the topology) moved kEyeCentreBehindOpeningMm back along −z.
/// - Muscles: his tail is V1 (the bony end, apex of the cone), his head V2. Rs, Rf in
///   mm, the zone in degrees as given. His program scales the vector from the tail
///   to the vertex by (1 − cos α / cos θ)·contraction, so his clamps are on a scale
///   of muscle length; we keep his clamp as clampMax (clampMin 0) and choose
///   k = |1 − 1/cos θ| · |V2 − V1| (mm), which is the displacement his program would
///   give the insertion V2 at contraction 1 before its radial falloff. Paired names
///   follow our frame, not his prefixes: a muscle whose midpoint has x < 0 is on the
///   face's right and ends in "_r" (his "L_" muscles lie at x < 0). Names map to ours
///   (Zygomatic_Major → zygomatic_major, Angular_Depressor → depressor_anguli_oris,
///   Labi_Nasi → levator_labii_superioris, Inner_Labi_Nasi →
///   levator_labii_superioris_alaeque_nasi, Lateral_Corigator → corrugator_supercilii,
///   Frontalis_Inner/Major/Outer → frontalis_inner/major/outer, Secondary_Frontalis →
///   frontalis_secondary); all are tagged BOTH, like every vertex.
/// - Jaw (approximate: his face has no jaw): the mouth slit is the boundary loop on
///   the midline; lower-lip vertices of the slit and everything more than 12 mm below
///   it get jaw weight 1, upper-lip vertices of the slit and everything more than 8 mm
///   above it weight 0, and the weights in between are harmonic (smoothed over the
///   mesh edges), so the cheeks beside the corners stretch. Regions follow the weights
///   (0 upper, 1 lower, otherwise intermediate). The joints are placed where an adult
///   condyle sits relative to the eyes: x = ±50 mm, 20 mm below and 70 mm behind the
///   eye centres; maxOpenDeg = 30.
/// - No teeth and no eyeball mesh (Face::eyeball stays empty); eyes get radius 12 mm.
///
/// Errors (core::InputError, "file:line:column: error: …"): a missing count, a count
/// out of range, a truncated file, text where a number belongs, NaN or infinite
/// numbers, vertex indices out of range or repeated in one polygon, extra data after
/// the last record, a muscle with V1 = V2, Rs ≥ Rf, a zone outside (0°, 180°), a
/// clamp that is negative, a duplicated or unpaired muscle, a file over
/// kMaxWatersFileBytes. A missing file, or one that is not a regular file, is a
/// core::IoError.
///
/// The distributed muscle.dat repeats its first lines (count, name, head, tail, then
/// the count again): a record cut off by the count followed by a name is treated as
/// the file starting over, with a warning added to `warnings` when given.
Face loadWatersFace(const std::filesystem::path& folder, core::Diagnostics* warnings = nullptr);

/// How far behind the centroid of each eye opening the estimated eyeball centre lies.
inline constexpr float kEyeCentreBehindOpeningMm = 11.0f;

}  // namespace faceanim::face
