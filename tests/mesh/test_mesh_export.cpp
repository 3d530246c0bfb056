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
