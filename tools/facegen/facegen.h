#pragma once

#include <filesystem>
#include <string>

#include "face/face.h"

// tools/facegen: the generator of the project's default face (data/face/). See the
// docs/face.md, "The default head", and data/face/README.md.

namespace faceanim::facegen {

/// Builds the whole default face: buildSurfaces() and its hair, brow and lash fibres
/// (buildFibres). Deterministic.
face::Face buildFace();

/// The default face without its fibres: skin (with lips, brows, hair, mouth cavity,
/// tongue), teeth, the eyeball, per-vertex tags, regions, jaw weights, mirror pairs and
/// skin zones, the jaw, the eyes and lids, the paper's 34 muscles and the procerus, the
/// folds and wrinkles, the head's neck pivot and weights. Placing the fibres clear of
/// the skin under every pose is most of buildFace's time.
face::Face buildSurfaces();

/// Skin part of the head, its lid rig and the jaw weights, regions, tags and mirror
/// pairs of its vertices (mesher.cpp runs the stages of skin_stages.h).
void buildSkin(face::Face& face);
/// Upper and lower teeth with their gums, and the eyeball (parts.cpp).
void buildParts(face::Face& face);
/// The jaw, eyes and muscles (rig.cpp); needs the skin.
void buildRig(face::Face& face);
/// The folds and bulges that contractions deepen (face::Fold: nasolabial fold, cheek,
/// infraorbital bulge, chin boss); after buildRig, which makes their driving muscles.
void buildFolds(face::Face& face);
/// The fine wrinkles the renderer shades (face::Wrinkle: forehead, glabella, nose
/// bridge, crow's feet); after buildRig.
void buildWrinkles(face::Face& face);

/// The tongue's rig (face::Tongue: the alveolar ridge and palate targets, the anchors)
/// and its tip and back weights, from the tongue-material vertices; after buildParts
/// (the ridge lies on the upper gum).
void buildTongue(face::Face& face);
/// The lips' seal weights (Face::lipSealWeights): 1 on the lips, fading towards the chin.
void buildLipSeal(face::Face& face);

/// The hair, brows and lashes (face::Fibres, fibres.cpp), rooted on the finished skin.
void buildFibres(face::Face& face);

/// Renders front, three-quarter and profile views of `face` at rest into `folder` as
/// PNG files with a small z-buffer rasteriser (preview.cpp): a check of the geometry
/// that does not need the Embree renderer. `jawDeg` opens the jaw (lower skin by its
/// weights, lower teeth rigidly) to look at the lips parting.
void writePreviews(const face::Face& face, const std::filesystem::path& folder, int width,
                   float jawDeg);

}  // namespace faceanim::facegen
