// The OpenMesh exporter: a sphere band's offset tessellated by kerf, written
// as OBJ, PLY, OFF and STL through OpenMesh's IO, read back by OpenMesh:
// counts, vertex positions (radius 2.5), normals, orientation, and the
// curvature properties (PLY).
#include <catch2/catch.hpp>

#include "kerf_mesh_export.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

std::vector<double> band_points(double R, std::vector<double> &w)
{
    const double h1 = M_PI / 4, h2 = M_PI / 8;
    const double lon[3][3] = { { 1, 0, 1 }, { 1, std::tan(h1), std::cos(h1) }, { 0, 1, 1 } };
    const double lat[3][3] = { { 1, 0, 1 }, { 1, std::tan(h2), std::cos(h2) }, { std::cos(2 * h2), std::sin(2 * h2), 1 } };
    std::vector<double> p;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            p.push_back(R * lat[j][0] * lon[i][0]);
            p.push_back(R * lat[j][0] * lon[i][1]);
            p.push_back(R * lat[j][1]);
            w.push_back(lon[i][2] * lat[j][2]);
        }
    return p;
}

} // namespace

TEST_CASE("meshes written in every format read back by OpenMesh", "[mesh]")
{
    std::vector<double> w, pts = band_points(2.0, w);
    kerf_patch p{ 2, 2, 3, pts.data(), w.data() };
    kerf_mesh *m = nullptr;
    REQUIRE(kerf_patch_offset_mesh(&p, 0.5, 1e-3, nullptr, nullptr, &m, nullptr) == KERF_OK);
    kerf_mesh_data md;
    REQUIRE(kerf_mesh_get(m, &md, nullptr) == KERF_OK);
    for (std::string ext : { ".obj", ".ply", ".off", ".stl" }) {
        std::string path = "kerf_mesh_test" + ext, err;
        REQUIRE(kerf_om::write(md, path, &err));
        kerf_om::Mesh back;
        OpenMesh::IO::Options opt;
        if (ext == ".obj" || ext == ".ply") opt += OpenMesh::IO::Options::VertexNormal;
        if (ext == ".ply") opt += OpenMesh::IO::Options::Custom;
        back.request_vertex_normals();
        REQUIRE(OpenMesh::IO::read_mesh(back, path, opt));
        INFO(ext);
        CHECK(back.n_faces() == md.triangle_count);
        // STL stores triangles without shared vertices; OpenMesh merges them again
        CHECK(back.n_vertices() == md.vertex_count);
        double worst = 0;
        for (auto v : back.vertices()) worst = std::max(worst, std::fabs(back.point(v).norm() - 2.5));
        CHECK(worst < 1e-6); // OpenMesh's writers store floats (about 1e-7 relative)
        // every face turns outwards (consistent orientation)
        for (auto f : back.faces()) {
            auto it = back.cfv_iter(f);
            auto a = back.point(*it), b = back.point(*(++it)), c = back.point(*(++it));
            auto n = OpenMesh::cross(b - a, c - a);
            CHECK(OpenMesh::dot(n, a) > 0);
        }
        if ((ext == ".obj" || ext == ".ply") && opt.check(OpenMesh::IO::Options::VertexNormal)) {
            double wn = 0;
            for (auto v : back.vertices()) {
                auto x = back.point(v);
                wn = std::max(wn, (back.normal(v) - x / x.norm()).norm());
            }
            CHECK(wn < 1e-6);
        }
        if (ext == ".ply") {
            OpenMesh::VPropHandleT<double> kmax;
            if (back.get_property_handle(kmax, kerf_om::K_MAX)) {
                for (auto v : back.vertices()) CHECK(back.property(kmax, v) == Approx(0.4).margin(1e-9));
            } else {
                WARN("this OpenMesh reads no custom PLY properties back");
            }
        }
        std::remove(path.c_str());
    }
    std::string err;
    CHECK_FALSE(kerf_om::write(md, "x.vtk", &err));
    CHECK(err.find("unknown mesh format") != std::string::npos);
    kerf_mesh_free(m);
}

TEST_CASE("a mesh OpenMesh cannot hold whole is not written", "[mesh][badinput]")
{
    // a closed fan around vertex 0 and one more face at it: every edge is
    // fine, but add_face refuses the last face (a complex vertex)
    std::vector<double> V = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 2, 2, 0, 2, 3, 0 }, N(V.size(), 0.0);
    std::vector<double> K(7, 0.0);
    for (size_t i = 0; i < 7; ++i) N[3 * i + 2] = 1.0;
    std::vector<uint32_t> fan = { 0, 1, 2, 0, 2, 4, 0, 4, 1, 0, 5, 6 }, three = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
    kerf_mesh_data md{};
    md.vertex_count = 7;
    md.vertices = V.data();
    md.normals = N.data();
    md.k_max = md.k_min = K.data();
    md.triangles = fan.data();
    md.triangle_count = 4;
    CHECK(kerf_om::manifold_problem(md).empty());
    size_t refused = 0, first = 0;
    kerf_om::Mesh m = kerf_om::to_openmesh(md, &refused, &first);
    CHECK(refused == 1);
    CHECK(first == 3);
    CHECK(m.n_faces() == 3);
    std::string err;
    kerf_om::Written w;
    CHECK_FALSE(kerf_om::write(md, "kerf_mesh_bad.obj", &err, &w));
    CHECK(w.not_manifold);
    CHECK(err.find("triangle 3") != std::string::npos);
    CHECK(std::fopen("kerf_mesh_bad.obj", "r") == nullptr);
    md.triangles = three.data();
    md.triangle_count = 3;
    CHECK(kerf_om::manifold_problem(md).find("more than two triangles (0, 1, 2)") != std::string::npos);
    md.triangle_count = 2;
    CHECK(kerf_om::manifold_problem(md).empty());
    REQUIRE(kerf_om::write(md, "kerf_mesh_good.obj", &err, &w));
    CHECK(w.triangles == 2);
    CHECK(w.vertices == 7);
    std::remove("kerf_mesh_good.obj");
}
