#pragma once

#include <span>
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

/// What appendObjObject writes of a mesh besides its triangles and materials.
struct ObjPart {
  /// The vertices, one per mesh vertex (a deformed pose); empty: the mesh's own.
  std::span<const glm::vec3> positions;
  /// When not empty, one per vertex: `vn` lines, and faces as `f a//a b//b c//c`.
  std::span<const glm::vec3> normals;
  bool group = false;  ///< a `g NAME` line after `o NAME` (mesh tools group by it)
};

/// Appends `mesh` as object `name` to an OBJ text whose earlier objects hold
/// `vertexBase` vertices in all: `o NAME`, `v` per vertex, `usemtl NAME`
/// (materialName) before each run of triangles of one material (a triangle past the
/// material list counts as skin), `f` per triangle, counter-clockwise seen from
/// outside. Numbers are written in their shortest exact form, so a write/parse round
/// trip gives the same floats. The one OBJ writer: the face files and `pose
/// --export-obj` both use it.
void appendObjObject(std::string& out, std::string_view name, const TriMesh& mesh,
                     std::size_t vertexBase, const ObjPart& part = {});

}  // namespace faceanim::face
