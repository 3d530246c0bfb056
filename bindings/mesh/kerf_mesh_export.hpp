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
Mesh to_openmesh(const kerf_mesh_data &data);

// Write through OpenMesh::IO (format from the extension: .obj, .ply, .off,
// .stl; OpenMesh stores single-precision floats, written with 9 digits; STL
// binary); vertex normals in OBJ and PLY, PLY also the curvatures.
// Written to a temporary file and renamed: nothing partly written.  Returns
// false with a message in *error.
bool write(const kerf_mesh_data &data, const std::string &path, std::string *error);

} // namespace kerf_om

#endif
