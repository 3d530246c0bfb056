// surfaces.cpp - the _kerf functions of patches and B-spline surfaces: derivatives,
// frames, curvature range, split, elevation, ridges, Bezier patches, the
// offset's approximation and its self-intersection curves.
#include "convert.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace kerfpy;

namespace {

py::dict surface_frame_dict(const kerf_surface_frame &f)
{
    py::dict d;
    d["point"] = vec3(f.point);
    d["du"] = vec3(f.du);
    d["dv"] = vec3(f.dv);
    d["normal"] = vec3(f.normal);
    d["E"] = f.E;
    d["F"] = f.F;
    d["G"] = f.G;
    d["L"] = f.L;
    d["M"] = f.M;
    d["N"] = f.N;
    d["K"] = f.K;
    d["H"] = f.H;
    d["k_max"] = f.k_max;
    d["k_min"] = f.k_min;
    d["dir_max"] = vec3(f.dir_max);
    d["dir_min"] = vec3(f.dir_min);
    return d;
}

Arr patch_deriv(const py::object &points, const py::object &weights, double u, double v)
{
    PatchIn p = patch_in(points, weights, "patch_deriv");
    Arr out = new_array({6, (py::ssize_t)p.view.dim});
    kerf_report rep = KERF_REPORT_INIT;
    double *o = out.mutable_data();
    run_released(rep, [&] { return kerf_patch_deriv(&p.view, u, v, o, &rep); });
    return out;
}

py::dict patch_frame(const py::object &points, const py::object &weights, double u, double v)
{
    PatchIn p = patch_in(points, weights, "patch_frame");
    kerf_surface_frame f;
    kerf_report rep = KERF_REPORT_INIT;
    run_released(rep, [&] { return kerf_patch_frame(&p.view, u, v, &f, &rep); });
    return surface_frame_dict(f);
}

py::dict patch_offset_frame(const py::object &points, const py::object &weights, double d, double u, double v)
{
    PatchIn p = patch_in(points, weights, "patch_offset_frame");
    kerf_surface_frame f;
    kerf_report rep = KERF_REPORT_INIT;
    run_released(rep, [&] { return kerf_patch_offset_frame(&p.view, d, u, v, &f, &rep); });
    return surface_frame_dict(f);
}

py::dict patch_curvature_range(const py::object &points, const py::object &weights)
{
    PatchIn p = patch_in(points, weights, "patch_curvature_range");
    double kmin, kmax, dpos, dneg;
    kerf_report rep = KERF_REPORT_INIT;
    run_released(rep, [&] { return kerf_patch_curvature_range(&p.view, &kmin, &kmax, &dpos, &dneg, &rep); });
    py::dict d;
    d["k_min"] = kmin;
    d["k_max"] = kmax;
    d["d_pos"] = dpos;
    d["d_neg"] = dneg;
    return d;
}

py::tuple patch_split(const py::object &points, const py::object &weights, int dir, double t)
{
    PatchIn p = patch_in(points, weights, "patch_split");
    std::vector<py::ssize_t> shp = { p.pts.shape(0), p.pts.shape(1), p.pts.shape(2) };
    Arr lo = new_array(shp), hi = new_array(shp), lw = new_array({shp[0], shp[1]}), hw = new_array({shp[0], shp[1]});
    kerf_report rep = KERF_REPORT_INIT;
    double *a = lo.mutable_data(), *b = hi.mutable_data(), *c = lw.mutable_data(), *e = hw.mutable_data();
    run_released(rep, [&] { return kerf_patch_split(&p.view, dir, t, a, c, b, e, &rep); });
    bool rat = p.view.weights != nullptr;
    return py::make_tuple(py::make_tuple(lo, weights_or_none(lw, rat)), py::make_tuple(hi, weights_or_none(hw, rat)));
}

py::tuple patch_elevate(const py::object &points, const py::object &weights, size_t ru, size_t rv)
{
    PatchIn p = patch_in(points, weights, "patch_elevate");
    if (ru > KERF_MAX_DEGREE || rv > KERF_MAX_DEGREE) shape_error("patch_elevate: elevation too large");
    py::ssize_t a = p.pts.shape(0) + (py::ssize_t)ru, b = p.pts.shape(1) + (py::ssize_t)rv;
    Arr out = new_array({a, b, p.pts.shape(2)}), w = new_array({a, b});
    kerf_report rep = KERF_REPORT_INIT;
    double *o = out.mutable_data(), *ow = w.mutable_data();
    run_released(rep, [&] { return kerf_patch_elevate(&p.view, ru, rv, o, ow, &rep); });
    return py::make_tuple(out, weights_or_none(w, p.view.weights != nullptr));
}

// The kernel's two-call protocol for variable-length point lists: ask for
// the count (KERF_ERR_BUFFER), then fetch into a vector of that size.
template <class T, class Call> std::vector<T> fetch_points(Call &&call)
{
    std::vector<T> pts;
    size_t n = 0;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    {
        py::gil_scoped_release nogil;
        st = call(static_cast<T *>(nullptr), static_cast<size_t>(0), &n, &rep);
        if (st == KERF_ERR_BUFFER) {
            pts.resize(n);
            rep = KERF_REPORT_INIT;
            st = call(pts.data(), pts.size(), &n, &rep);
        }
    }
    check(st, rep);
    pts.resize(n);
    return pts;
}

// [begin, end) runs of consecutive points with the same .curve.
template <class T> std::vector<std::pair<size_t, size_t>> curve_runs(const std::vector<T> &pts)
{
    std::vector<std::pair<size_t, size_t>> runs;
    size_t k = 0;
    while (k < pts.size()) {
        size_t e = k;
        while (e < pts.size() && pts[e].curve == pts[k].curve) ++e;
        runs.emplace_back(k, e);
        k = e;
    }
    return runs;
}

py::list patch_ridges(const py::object &points, const py::object &weights, double d, uint32_t grid)
{
    PatchIn p = patch_in(points, weights, "patch_ridges");
    std::vector<kerf_ridge_point> pts = fetch_points<kerf_ridge_point>(
        [&](kerf_ridge_point *out, size_t cap, size_t *n, kerf_report *rep) {
            return kerf_patch_ridges(&p.view, d, grid, out, cap, n, rep);
        });
    py::list curves;
    for (auto run : curve_runs(pts)) {
        size_t k = run.first, e = run.second;
        Arr uv = new_array({(py::ssize_t)(e - k), 2}), xyz = new_array({(py::ssize_t)(e - k), 3}),
            off = new_array({(py::ssize_t)(e - k), 3});
        for (size_t i = k; i < e; ++i) {
            uv.mutable_data()[2 * (i - k)] = pts[i].u;
            uv.mutable_data()[2 * (i - k) + 1] = pts[i].v;
            for (int q = 0; q < 3; ++q) {
                xyz.mutable_data()[3 * (i - k) + q] = pts[i].point[q];
                off.mutable_data()[3 * (i - k) + q] = pts[i].offset_point[q];
            }
        }
        py::dict c;
        c["which"] = pts[k].which == 0 ? "k_min" : "k_max";
        c["closed"] = pts[k].closed != 0;
        c["uv"] = uv;
        c["points"] = xyz;
        c["offset_points"] = off;
        curves.append(c);
    }
    return curves;
}

// B-spline surface: points (cu, cv, dim), weights (cu, cv) or None, knots per direction
py::tuple bsurface_to_patches(size_t pu, size_t pv, const py::object &points, const py::object &weights,
                              const py::object &knots_u, const py::object &knots_v)
{
    Arr P = Arr::ensure(points), W, KU = Arr::ensure(knots_u), KV = Arr::ensure(knots_v);
    if (!P || P.ndim() != 3 || P.shape(2) < 1 || P.shape(2) > KERF_MAX_DIM)
        shape_error("bsurface: points must have shape (count_u, count_v, dim), got " +
                    (P ? shape_str(P) : std::string("a non-array")));
    if (!KU || KU.ndim() != 1 || !KV || KV.ndim() != 1) shape_error("bsurface: knots must be 1-D arrays");
    size_t cu = (size_t)P.shape(0), cv = (size_t)P.shape(1), dim = (size_t)P.shape(2);
    if ((size_t)KU.shape(0) != cu + pu + 1 || (size_t)KV.shape(0) != cv + pv + 1)
        shape_error("bsurface: knots_u needs count_u + degree_u + 1 = " + std::to_string(cu + pu + 1) +
                    " values and knots_v " + std::to_string(cv + pv + 1) + ", got " + std::to_string(KU.shape(0)) +
                    " and " + std::to_string(KV.shape(0)));
    if (!weights.is_none()) {
        W = Arr::ensure(weights);
        if (!W || W.ndim() != 2 || (size_t)W.shape(0) != cu || (size_t)W.shape(1) != cv)
            shape_error("bsurface: weights must have shape (count_u, count_v)");
    }
    kerf_bspline_surface s{ pu, pv, cu, cv, dim, P.data(), weights.is_none() ? nullptr : W.data(), KU.data(), KV.data() };
    size_t nu = 0, nv = 0;
    kerf_report rep = KERF_REPORT_INIT;
    run_released(rep, [&] { return kerf_bspline_surface_patch_count(&s, &nu, &nv, &rep); });
    Arr out = new_array({(py::ssize_t)nu, (py::ssize_t)nv, (py::ssize_t)(pu + 1), (py::ssize_t)(pv + 1), (py::ssize_t)dim});
    Arr ow = new_array({(py::ssize_t)nu, (py::ssize_t)nv, (py::ssize_t)(pu + 1), (py::ssize_t)(pv + 1)});
    Arr su = new_array({(py::ssize_t)nu + 1}), sv = new_array({(py::ssize_t)nv + 1});
    double *o = out.mutable_data(), *w = ow.mutable_data(), *a = su.mutable_data(), *b = sv.mutable_data();
    run_released(rep, [&] { return kerf_bspline_surface_to_patches(&s, o, w, a, b, &rep); });
    return py::make_tuple(out, weights_or_none(ow, s.weights != nullptr), su, sv);
}

py::tuple patch_offset_approx(const py::object &points, const py::object &weights, double d, double tol,
                              const std::string &method, uint32_t max_level, uint32_t samples)
{
    PatchIn p = patch_in(points, weights, "patch_offset_approx");
    kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
    if (method == "net")
        o.method = KERF_SURFACE_APPROX_NET;
    else if (method == "lsq")
        o.method = KERF_SURFACE_APPROX_LSQ;
    else
        shape_error("patch_offset_approx: method must be 'net' or 'lsq', got '" + method + "'");
    o.max_level = max_level;
    o.samples = samples;
    kerf_surface *s = nullptr;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    {
        py::gil_scoped_release nogil;
        st = kerf_patch_offset_approx(&p.view, d, tol, &o, nullptr, &s, &rep);
    }
    std::unique_ptr<kerf_surface, void (*)(kerf_surface *)> keep(s, kerf_surface_free);
    if (st < 0) check(st, rep);
    kerf_bspline_surface v;
    kerf_surface_view(s, &v, nullptr);
    Arr P = new_array({(py::ssize_t)v.count_u, (py::ssize_t)v.count_v, 3});
    std::memcpy(P.mutable_data(), v.points, v.count_u * v.count_v * 3 * sizeof(double));
    py::object W = py::none();
    if (v.weights) {
        Arr w = new_array({(py::ssize_t)v.count_u, (py::ssize_t)v.count_v});
        std::memcpy(w.mutable_data(), v.weights, v.count_u * v.count_v * sizeof(double));
        W = w;
    }
    Arr ku = new_array({(py::ssize_t)(v.count_u + v.degree_u + 1)}), kv = new_array({(py::ssize_t)(v.count_v + v.degree_v + 1)});
    std::memcpy(ku.mutable_data(), v.knots_u, (v.count_u + v.degree_u + 1) * sizeof(double));
    std::memcpy(kv.mutable_data(), v.knots_v, (v.count_v + v.degree_v + 1) * sizeof(double));
    py::tuple out = py::make_tuple(py::make_tuple(v.degree_u, v.degree_v), P, W, ku, kv, rep.residual, rep.iterations);
    if (st > 0) check(st, rep); // the warning, after the result is safe
    return out;
}

py::list patch_self_intersect(const py::object &points, const py::object &weights, double d, double step)
{
    PatchIn p = patch_in(points, weights, "patch_self_intersect");
    std::vector<kerf_selfx_point> pts = fetch_points<kerf_selfx_point>(
        [&](kerf_selfx_point *out, size_t cap, size_t *n, kerf_report *rep) {
            return kerf_patch_offset_self_intersect(&p.view, d, step, out, cap, n, rep);
        });
    py::list curves;
    for (auto run : curve_runs(pts)) {
        size_t k = run.first, e = run.second;
        py::ssize_t m = (py::ssize_t)(e - k);
        Arr st2 = new_array({m, 2}), uv = new_array({m, 2}), xyz = new_array({m, 3});
        for (size_t i = k; i < e; ++i) {
            size_t r = i - k;
            st2.mutable_data()[2 * r] = pts[i].s;
            st2.mutable_data()[2 * r + 1] = pts[i].t;
            uv.mutable_data()[2 * r] = pts[i].u;
            uv.mutable_data()[2 * r + 1] = pts[i].v;
            for (int q = 0; q < 3; ++q) xyz.mutable_data()[3 * r + q] = pts[i].point[q];
        }
        py::dict c;
        c["closed"] = pts[k].closed != 0;
        c["isolated"] = pts[k].isolated != 0;
        c["st"] = st2;
        c["uv"] = uv;
        c["points"] = xyz;
        curves.append(c);
    }
    return curves;
}

py::tuple bsurface_offset_approx(size_t pu, size_t pv, const py::object &points, const py::object &weights,
                                 const py::object &knots_u, const py::object &knots_v, double d, double tol,
                                 uint32_t max_level, uint32_t samples)
{
    BSurfIn b = bsurf_in(pu, pv, points, weights, knots_u, knots_v, "bsurface_offset_approx");
    kerf_surface_approx_options o = KERF_SURFACE_APPROX_OPTIONS_INIT;
    o.max_level = max_level;
    o.samples = samples;
    kerf_surface *res = nullptr;
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st;
    {
        py::gil_scoped_release nogil;
        st = kerf_bspline_surface_offset_approx(&b.view, d, tol, &o, nullptr, &res, &rep);
    }
    std::unique_ptr<kerf_surface, void (*)(kerf_surface *)> keep(res, kerf_surface_free);
    if (st < 0) check(st, rep);
    kerf_bspline_surface v;
    kerf_surface_view(res, &v, nullptr);
    Arr out = new_array({(py::ssize_t)v.count_u, (py::ssize_t)v.count_v, 3});
    std::memcpy(out.mutable_data(), v.points, v.count_u * v.count_v * 3 * sizeof(double));
    Arr ku = new_array({(py::ssize_t)(v.count_u + 4)}), kv = new_array({(py::ssize_t)(v.count_v + 4)});
    std::memcpy(ku.mutable_data(), v.knots_u, (v.count_u + 4) * sizeof(double));
    std::memcpy(kv.mutable_data(), v.knots_v, (v.count_v + 4) * sizeof(double));
    py::tuple t = py::make_tuple(out, ku, kv, rep.residual);
    if (st > 0) check(st, rep);
    return t;
}

} // namespace

void kerfpy::bind_surfaces(py::module_ &m)
{
    m.def("patch_deriv", &patch_deriv, py::arg("points"), py::arg("weights"), py::arg("u"), py::arg("v"),
          "S, S_u, S_v, S_uu, S_uv, S_vv of a patch at (u, v): shape (6, dim).");
    m.def("patch_frame", &patch_frame, py::arg("points"), py::arg("weights"), py::arg("u"), py::arg("v"),
          "Normal, fundamental forms and curvatures (k = -II/I) of a patch at (u, v).");
    m.def("patch_offset_frame", &patch_offset_frame, py::arg("points"), py::arg("weights"), py::arg("d"),
          py::arg("u"), py::arg("v"), "The exact offset surface's frame at (u, v) (13.20-13.24).");
    m.def("patch_curvature_range", &patch_curvature_range, py::arg("points"), py::arg("weights"),
          "k_min, k_max over the patch and the critical offset distances d_pos, d_neg.");
    m.def("patch_split", &patch_split, py::arg("points"), py::arg("weights"), py::arg("dir"), py::arg("t"),
          "Split in u (dir 0) or v (dir 1): ((points, weights), (points, weights)).");
    m.def("patch_elevate", &patch_elevate, py::arg("points"), py::arg("weights"), py::arg("ru"), py::arg("rv"),
          "Degree elevation by (ru, rv): (points, weights).");
    m.def("patch_ridges", &patch_ridges, py::arg("points"), py::arg("weights"), py::arg("d"), py::arg("grid") = 0,
          "Ridge polylines of the offset at d: [{which, closed, uv, points, offset_points}, ...].");
    m.def("patch_offset_approx", &patch_offset_approx, py::arg("points"), py::arg("weights"), py::arg("d"),
          py::arg("tol"), py::arg("method") = "lsq", py::arg("max_level") = 6, py::arg("samples") = 8,
          "Approximate the offset surface within tol: (degree, points, weights, knots_u, knots_v, error, tries).");
    m.def("patch_self_intersect", &patch_self_intersect, py::arg("points"), py::arg("weights"), py::arg("d"),
          py::arg("step") = 0.0,
          "Self-intersection curves of the offset at d: [{closed, st, uv, points}, ...] (both pre-images, space).");
    m.def("bsurface_offset_approx", &bsurface_offset_approx, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"), py::arg("d"), py::arg("tol"),
          py::arg("max_level") = 6, py::arg("samples") = 8,
          "Least-squares bicubic approximation of a B-spline surface's offset: (points, knots_u, knots_v, error).");
    m.def("bsurface_to_patches", &bsurface_to_patches, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"),
          "B-spline surface to Bezier patches: (points (nu, nv, p+1, q+1, dim), weights or None, spans_u, spans_v).");
}
