// kerf_mesh_export - kerf's offset-surface meshes as OpenMesh TriMeshes,
// written through OpenMesh's own IO (OBJ, PLY, OFF, STL by the extension).
// C++ over libkerf's C ABI (kerf/surface.h): a kerf_mesh_data in, a mesh out.
#ifndef KERF_MESH_EXPORT_HPP
#define KERF_MESH_EXPORT_HPP

#include <kerf/kerf.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <string>

namespace kerf_om {

struct Traits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
    VertexAttributes(OpenMesh::Attributes::Normal);
};
typedef OpenMesh::TriMesh_ArrayKernelT<Traits> Mesh;

// Property names of the principal curvatures (per vertex, double).
extern const char *const K_MAX;
extern const char *const K_MIN;

// The mesh with vertex normals and the "k_max" / "k_min" vertex properties
// (persistent, so formats that carry custom properties write them).
// *refused (optional) receives how many triangles OpenMesh's add_face
// refused (a non-manifold edge or vertex: it prints nothing for them here),
// *first the index of the first of them.
Mesh to_openmesh(const kerf_mesh_data &data, size_t *refused = nullptr, size_t *first = nullptr);

// Why OpenMesh's halfedge structure cannot hold the triangles, naming the
// first triangle and edge at fault ("" when none of these holds): a vertex
// index past the end, a triangle with a repeated vertex, an edge used twice
// in one direction (two triangles wound against each other) or by more
// than two triangles.
std::string manifold_problem(const kerf_mesh_data &data);

// What write() wrote (the counts in the file), and whether a failure was the
// mesh's (not manifold: nothing written) rather than the format's or the
// file system's.
struct Written {
    size_t vertices = 0, triangles = 0;
    bool not_manifold = false;
};

// Write through OpenMesh::IO (format from the extension: .obj, .ply, .off,
// .stl; OpenMesh stores single-precision floats, written with 9 digits; STL
// binary); vertex normals in OBJ and PLY, PLY also the curvatures.
// Written to a temporary file and renamed: nothing partly written.  A mesh
// that OpenMesh would not hold whole (manifold_problem, or a face add_face
// refuses) is not written: a smaller file would drop faces silently.
// Returns false with a message in *error; *written (optional) receives the
// counts written.
bool write(const kerf_mesh_data &data, const std::string &path, std::string *error, Written *written = nullptr);

} // namespace kerf_om

#endif
