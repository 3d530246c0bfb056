#include "kerf_mesh_export.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cstdio>
#include <string>
#include <unistd.h>
#include <unordered_map>
#include <vector>

namespace kerf_om {

const char *const K_MAX = "k_max";
const char *const K_MIN = "k_min";

std::string manifold_problem(const kerf_mesh_data &data)
{
    // each undirected edge (lo, hi): the triangles using it, and in which direction
    struct Use {
        size_t count = 0, forward = 0, first = 0, second = 0;
    };
    std::unordered_map<uint64_t, Use> uses;
    uses.reserve(3 * data.triangle_count);
    for (size_t t = 0; t < data.triangle_count; ++t) {
        const uint32_t *f = data.triangles + 3 * t;
        for (int k = 0; k < 3; ++k)
            if (f[k] >= data.vertex_count)
                return "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(f[k]) + " of " +
                       std::to_string(data.vertex_count);
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
            return "triangle " + std::to_string(t) + " repeats a vertex (" + std::to_string(f[0]) + ", " +
                   std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")";
        for (int k = 0; k < 3; ++k) {
            uint32_t a = f[k], b = f[(k + 1) % 3], lo = a < b ? a : b, hi = a < b ? b : a;
            Use &u = uses[(uint64_t)lo << 32 | hi];
            if (u.count == 0) u.first = t;
            if (u.count == 1) u.second = t;
            ++u.count;
            if (a == lo) ++u.forward;
            std::string edge = "edge (" + std::to_string(lo) + ", " + std::to_string(hi) + ")";
            if (u.count > 2)
                return edge + " is used by more than two triangles (" + std::to_string(u.first) + ", " +
                       std::to_string(u.second) + ", " + std::to_string(t) + ")";
            if (u.count == 2 && u.forward != 1)
                return edge + " runs the same way in triangles " + std::to_string(u.first) + " and " +
                       std::to_string(t) + " (wound against each other)";
        }
    }
    return "";
}

Mesh to_openmesh(const kerf_mesh_data &data, size_t *refused, size_t *first)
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
    size_t bad = 0, at = 0;
    // (add_face says "complex vertex" / "complex edge" on std::cerr: counted here instead)
    bool was = omerr().is_enabled();
    omerr().disable();
    for (size_t t = 0; t < data.triangle_count; ++t) {
        const uint32_t *f = data.triangles + 3 * t;
        if (!m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]).is_valid() && bad++ == 0) at = t;
    }
    if (was) omerr().enable();
    if (refused) *refused = bad;
    if (first) *first = at;
    return m;
}

static std::string extension(const std::string &path)
{
    size_t dot = path.find_last_of('.');
    std::string e = dot == std::string::npos ? "" : path.substr(dot);
    for (char &c : e) c = (char)std::tolower((unsigned char)c);
    return e;
}

bool write(const kerf_mesh_data &data, const std::string &path, std::string *error, Written *written)
{
    std::string ext = extension(path);
    if (written) *written = Written();
    if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl") {
        if (error) *error = path + ": unknown mesh format '" + ext + "' (kerf writes .obj, .ply, .off, .stl)";
        return false;
    }
    std::string why = manifold_problem(data);
    size_t refused = 0, first = 0;
    Mesh m;
    if (why.empty()) {
        m = to_openmesh(data, &refused, &first);
        if (refused)
            why = std::to_string(refused) + " of its " + std::to_string(data.triangle_count) +
                  " triangles meet others at a non-manifold vertex (the first: triangle " + std::to_string(first) + ")";
    }
    if (!why.empty()) {
        if (error) *error = path + ": not written: the mesh is not manifold: " + why;
        if (written) written->not_manifold = true;
        return false;
    }
    OpenMesh::IO::Options opt;
    // normals in OBJ and PLY (OFF's normal variant, NOFF, is not read by most tools)
    if (ext == ".obj" || ext == ".ply") opt += OpenMesh::IO::Options::VertexNormal;
    if (ext == ".ply") opt += OpenMesh::IO::Options::Custom;
    if (ext == ".stl") opt += OpenMesh::IO::Options::Binary;
    // OpenMesh picks the writer by the extension: keep it on the temporary name
    std::string tmp = path.substr(0, path.size() - ext.size()) + ".tmp" + std::to_string((long)getpid()) + ext;
    // (the writers announce themselves on omlog: a library prints nothing of its own)
    bool logging = omlog().is_enabled();
    omlog().disable();
    bool wrote = OpenMesh::IO::write_mesh(m, tmp, opt, 9); /* OpenMesh writes floats: 9 digits keep them */
    if (logging) omlog().enable();
    if (!wrote) {
        std::remove(tmp.c_str());
        if (error) *error = path + ": OpenMesh could not write the mesh";
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        if (error) *error = path + ": cannot move the written mesh into place";
        return false;
    }
    if (written) {
        written->vertices = m.n_vertices();
        written->triangles = m.n_faces();
    }
    return true;
}

} // namespace kerf_om
