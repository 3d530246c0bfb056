#include "kerf_mesh_export.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

namespace kerf_om {

const char *const K_MAX = "k_max";
const char *const K_MIN = "k_min";

Mesh to_openmesh(const kerf_mesh_data &data)
{
    Mesh m;
    std::vector<Mesh::VertexHandle> vh;
    vh.reserve(data.vertex_count);
    OpenMesh::VPropHandleT<double> kmax, kmin;
    m.add_property(kmax, K_MAX);
    m.add_property(kmin, K_MIN);
    m.property(kmax).set_persistent(true);
    m.property(kmin).set_persistent(true);
    for (size_t i = 0; i < data.vertex_count; ++i) {
        const double *x = data.vertices + 3 * i, *n = data.normals + 3 * i;
        Mesh::VertexHandle v = m.add_vertex(Mesh::Point(x[0], x[1], x[2]));
        m.set_normal(v, Mesh::Normal(n[0], n[1], n[2]));
        m.property(kmax, v) = data.k_max[i];
        m.property(kmin, v) = data.k_min[i];
        vh.push_back(v);
    }
    for (size_t t = 0; t < data.triangle_count; ++t) {
        const uint32_t *f = data.triangles + 3 * t;
        m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]);
    }
    return m;
}

static std::string extension(const std::string &path)
{
    size_t dot = path.find_last_of('.');
    std::string e = dot == std::string::npos ? "" : path.substr(dot);
    for (char &c : e) c = (char)std::tolower((unsigned char)c);
    return e;
}

bool write(const kerf_mesh_data &data, const std::string &path, std::string *error)
{
    std::string ext = extension(path);
    if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl") {
        if (error) *error = path + ": unknown mesh format '" + ext + "' (kerf writes .obj, .ply, .off, .stl)";
        return false;
    }
    Mesh m = to_openmesh(data);
    OpenMesh::IO::Options opt;
    // normals in OBJ and PLY (OFF's normal variant, NOFF, is not read by most tools)
    if (ext == ".obj" || ext == ".ply") opt += OpenMesh::IO::Options::VertexNormal;
    if (ext == ".ply") opt += OpenMesh::IO::Options::Custom;
    if (ext == ".stl") opt += OpenMesh::IO::Options::Binary;
    // OpenMesh picks the writer by the extension: keep it on the temporary name
    std::string tmp = path.substr(0, path.size() - ext.size()) + ".tmp" + std::to_string((long)getpid()) + ext;
    if (!OpenMesh::IO::write_mesh(m, tmp, opt, 9)) { /* OpenMesh writes floats: 9 digits keep them */
        std::remove(tmp.c_str());
        if (error) *error = path + ": OpenMesh could not write the mesh";
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        if (error) *error = path + ": cannot move the written mesh into place";
        return false;
    }
    return true;
}

} // namespace kerf_om
