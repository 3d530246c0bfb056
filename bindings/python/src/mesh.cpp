// mesh.cpp - the _kerf functions of offset meshes: a patch's or a B-spline
// surface's offset triangulated (kerf_patch_offset_mesh,
// kerf_bspline_surface_offset_mesh) and written through the OpenMesh exporter.
#include "convert.hpp"

#ifdef KERF_HAVE_OPENMESH
#include "kerf_mesh_export.hpp"
#endif

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace kerfpy;

namespace {

// Write a mesh through the OpenMesh exporter, or say that it was not built:
// (vertices, triangles) written.  A mesh that is not manifold is written not
// at all (kerf.DegenerateError), never as a smaller file.
py::tuple write_mesh_data(const kerf_mesh_data &md, const std::string &path)
{
#ifdef KERF_HAVE_OPENMESH
    std::string err;
    kerf_om::Written w;
    bool ok;
    {
        py::gil_scoped_release nogil;
        ok = kerf_om::write(md, path, &err, &w);
    }
    if (!ok && w.not_manifold) {
        kerf_report rep = KERF_REPORT_INIT;
        std::snprintf(rep.message, sizeof rep.message, "%s", err.c_str());
        check(KERF_ERR_DEGENERATE, rep);
    }
    if (!ok) throw py::value_error(err);
    return py::make_tuple((int64_t)w.vertices, (int64_t)w.triangles);
#else
    (void)md;
    (void)path;
    throw py::value_error("the mesh exporter was not built: OpenMesh was not found (apt-get install libopenmesh-dev, "
                          "then reinstall kerf)");
#endif
}

// A mesh (owned by keep) as the dict both mesh functions return; written to path when given.
py::dict mesh_dict(kerf_mesh *m, kerf_status st, const kerf_report &rep, const std::string &path)
{
    std::unique_ptr<kerf_mesh, void (*)(kerf_mesh *)> keep(m, kerf_mesh_free);
    if (st < 0) check(st, rep);
    kerf_mesh_data md;
    kerf_mesh_get(m, &md, nullptr);
    py::object written = py::none();
    if (!path.empty()) written = write_mesh_data(md, path);
    py::ssize_t nv = (py::ssize_t)md.vertex_count, nt = (py::ssize_t)md.triangle_count;
    Arr V = new_array({nv, 3}), N = new_array({nv, 3}), K1 = new_array({nv}), K2 = new_array({nv}), UV = new_array({nv, 2});
    std::memcpy(V.mutable_data(), md.vertices, (size_t)nv * 3 * sizeof(double));
    std::memcpy(N.mutable_data(), md.normals, (size_t)nv * 3 * sizeof(double));
    std::memcpy(K1.mutable_data(), md.k_max, (size_t)nv * sizeof(double));
    std::memcpy(K2.mutable_data(), md.k_min, (size_t)nv * sizeof(double));
    std::memcpy(UV.mutable_data(), md.uv, (size_t)nv * 2 * sizeof(double));
    py::array_t<uint32_t> T({nt, (py::ssize_t)3});
    std::memcpy(T.mutable_data(), md.triangles, (size_t)nt * 3 * sizeof(uint32_t));
    py::dict out;
    out["vertices"] = V;
    out["normals"] = N;
    out["k_max"] = K1;
    out["k_min"] = K2;
    out["uv"] = UV;
    out["triangles"] = T;
    out["error"] = rep.residual;
    out["grid"] = (int64_t)rep.iterations;
    out["written"] = written;
    if (st > 0) check(st, rep);
    return out;
}

// Run a mesh function (given the resolved options) without the GIL; its mesh as mesh_dict's.
template <typename F> py::dict run_mesh(F fn, bool trim, uint32_t grid, const std::string &path)
{
    kerf_mesh *m = nullptr;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    {
        py::gil_scoped_release nogil;
        kerf_mesh_options mo = KERF_MESH_OPTIONS_INIT;
        mo.trim = trim ? 1 : 0;
        mo.grid = grid;
        st = fn(&mo, &m, &rep);
    }
    return mesh_dict(m, st, rep, path);
}

py::dict patch_offset_mesh(const py::object &points, const py::object &weights, double d, double tol,
                           const std::string &path, bool trim, uint32_t grid)
{
    PatchIn p = patch_in(points, weights, "patch_offset_mesh");
    return run_mesh([&](const kerf_mesh_options *mo, kerf_mesh **m, kerf_report *rep) {
        return kerf_patch_offset_mesh(&p.view, d, tol, mo, nullptr, m, rep);
    }, trim, grid, path);
}

// Write mesh arrays (a mesh dict, as export_mesh passes it) through the exporter.
py::tuple mesh_write(const py::object &vertices, const py::object &normals, const py::object &k_max,
                     const py::object &k_min, const py::object &triangles, const std::string &path)
{
    Arr V = Arr::ensure(vertices), N = Arr::ensure(normals), K1 = Arr::ensure(k_max), K2 = Arr::ensure(k_min);
    auto T = py::array_t<uint32_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
    if (!V || V.ndim() != 2 || V.shape(1) != 3) shape_error("mesh_write: vertices must have shape (n, 3)");
    py::ssize_t n = V.shape(0);
    if (!N || N.ndim() != 2 || N.shape(0) != n || N.shape(1) != 3) shape_error("mesh_write: normals must have shape (n, 3)");
    if (!K1 || K1.ndim() != 1 || K1.shape(0) != n || !K2 || K2.ndim() != 1 || K2.shape(0) != n)
        shape_error("mesh_write: k_max and k_min must have shape (n,)");
    if (!T || T.ndim() != 2 || T.shape(1) != 3) shape_error("mesh_write: triangles must have shape (m, 3)");
    for (py::ssize_t i = 0; i < T.size(); ++i)
        if ((py::ssize_t)T.data()[i] >= n) shape_error("mesh_write: a triangle refers to a vertex past the end");
    kerf_mesh_data md;
    md.vertex_count = (size_t)n;
    md.triangle_count = (size_t)T.shape(0);
    md.vertices = V.data();
    md.normals = N.data();
    md.k_max = K1.data();
    md.k_min = K2.data();
    md.uv = nullptr;
    md.triangles = T.data();
    return write_mesh_data(md, path);
}

bool have_mesh_exporter()
{
#ifdef KERF_HAVE_OPENMESH
    return true;
#else
    return false;
#endif
}

py::dict bsurface_offset_mesh(size_t pu, size_t pv, const py::object &points, const py::object &weights,
                              const py::object &knots_u, const py::object &knots_v, double d, double tol,
                              const std::string &path, bool trim, uint32_t grid)
{
    BSurfIn b = bsurf_in(pu, pv, points, weights, knots_u, knots_v, "bsurface_offset_mesh");
    return run_mesh([&](const kerf_mesh_options *mo, kerf_mesh **m, kerf_report *rep) {
        return kerf_bspline_surface_offset_mesh(&b.view, d, tol, mo, nullptr, m, rep);
    }, trim, grid, path);
}

} // namespace

void kerfpy::bind_mesh(py::module_ &m)
{
    m.def("patch_offset_mesh", &patch_offset_mesh, py::arg("points"), py::arg("weights"), py::arg("d"), py::arg("tol"),
          py::arg("path") = "", py::arg("trim") = true, py::arg("grid") = 0,
          "Triangulate the exact offset within a chordal tol (self-intersected regions cut away unless trim=False); "
          "with a path, also write it through OpenMesh.");
    m.def("mesh_write", &mesh_write, py::arg("vertices"), py::arg("normals"), py::arg("k_max"), py::arg("k_min"),
          py::arg("triangles"), py::arg("path"),
          "Write mesh arrays through the OpenMesh exporter: (vertices, triangles) written; DegenerateError, "
          "nothing written, for a mesh that is not manifold.");
    m.def("have_mesh_exporter", &have_mesh_exporter, "Whether the OpenMesh exporter was built in.");
    m.def("bsurface_offset_mesh", &bsurface_offset_mesh, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"), py::arg("d"), py::arg("tol"),
          py::arg("path") = "", py::arg("trim") = true, py::arg("grid") = 0,
          "Triangulate a B-spline surface's offset: every patch on one grid, welded, cut against the whole surface; "
          "with a path, also write it through OpenMesh.");
}
