#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostics.h"
#include "face/face.h"

namespace faceanim::face {

/// One `o NAME` object of an OBJ file: its own vertices (the `v` lines after the `o`
/// line) and triangles indexing them from 0.
struct ObjObject {
  std::string name;
  int line = 0;  ///< line of the `o` statement
  TriMesh mesh;
};

/// Parses the subset of Wavefront OBJ that faces use: `o`, `v`, `f` (with `v`, `v/vt`,
/// `v//vn` or `v/vt/vn` references, 1-based or negative; polygons are fanned into
/// triangles) and `usemtl NAME` with a materialName() name. `g`, `s`, `vn`, `vt` and
/// `mtllib` are accepted and ignored (texture coordinates and normals are not used:
/// normals are recomputed from the deformed positions). Every other statement, a face
/// before its object's `usemtl`, a reference to another object's vertices, a repeated
/// vertex in one face, an index out of range and a non-finite coordinate are errors,
/// all collected in `diagnostics` as "file:line:column: error: ...".
std::vector<ObjObject> parseObj(std::string_view text, const std::string& fileName,
                                core::Diagnostics& diagnostics);

/// Appends `mesh` as object `name` to an OBJ text whose earlier objects hold
/// `vertexBase` vertices in all; positions are written with the shortest exact
/// representation, so a write/parse round trip gives the same floats.
void appendObjObject(std::string& out, std::string_view name, const TriMesh& mesh,
                     std::size_t vertexBase);

}  // namespace faceanim::face
