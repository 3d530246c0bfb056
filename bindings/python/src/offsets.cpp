// offsets.cpp - the _kerf functions of chains (kerf_curve): the offset and its
// independent error, curvature range, cusps, offset frames, continuity, area,
// NURBS form, self-intersections, the offset methods' names.
#include "convert.hpp"

#include <cstring>
#include <string>
#include <vector>

using namespace kerfpy;

namespace {

py::tuple curve_offset(const py::list &segments, bool closed, const py::object &params, double d, double tol,
                       const std::string &method, uint32_t max_segments, uint32_t samples)
{
    CurveHandle in, out;
    make_curve(segments, closed, params, in, "offset");
    kerf_offset_options o = KERF_OFFSET_OPTIONS_INIT;
    o.method = method_of(method);
    o.max_segments = max_segments;
    o.samples = samples;
    kerf_report rep = KERF_REPORT_INIT;
    run_released(rep, [&] { return kerf_curve_offset(in.c, d, tol, &o, nullptr, &out.c, &rep); });
    return py::make_tuple(curve_segments(out.c), kerf_curve_is_closed(out.c) != 0, rep.residual,
                          (int64_t)rep.iterations);
}

double curve_offset_error(const py::list &segments, bool closed, const py::object &params, double d,
                          const py::list &out_segments, const py::object &out_params, uint32_t samples)
{
    CurveHandle in, out;
    make_curve(segments, closed, params, in, "offset_error");
    make_curve(out_segments, false, out_params, out, "offset_error");
    kerf_report rep = KERF_REPORT_INIT;
    double e = 0;
    run_released(rep, [&] { return kerf_curve_offset_error(in.c, d, out.c, samples, &e, &rep); });
    return e;
}

py::dict curve_curvature_range(const py::list &segments, bool closed, const py::object &params)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "curvature_range");
    kerf_report rep = KERF_REPORT_INIT;
    double kmin, tmin, kmax, tmax, dpos, dneg;
    run_released(rep, [&] { return kerf_curve_curvature_range(in.c, &kmin, &tmin, &kmax, &tmax, &dpos, &dneg, &rep); });
    py::dict r;
    r["k_min"] = kmin;
    r["t_min"] = tmin;
    r["k_max"] = kmax;
    r["t_max"] = tmax;
    r["d_pos"] = dpos;
    r["d_neg"] = dneg;
    return r;
}

py::tuple curve_offset_cusps(const py::list &segments, bool closed, const py::object &params, double d)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "offset_cusps");
    kerf_report rep = KERF_REPORT_INIT;
    size_t count = 0;
    std::vector<double> buf(64);
    std::vector<int32_t> kinds(64);
    kerf_status st = kerf_curve_offset_cusps(in.c, d, buf.data(), kinds.data(), buf.size(), &count, &rep);
    if (st == KERF_ERR_BUFFER) {
        buf.resize((size_t)rep.index);
        kinds.resize((size_t)rep.index);
        rep = KERF_REPORT_INIT;
        st = kerf_curve_offset_cusps(in.c, d, buf.data(), kinds.data(), buf.size(), &count, &rep);
    }
    check(st, rep);
    Arr out = new_array({(py::ssize_t)count});
    std::memcpy(out.mutable_data(), buf.data(), count * sizeof(double));
    py::list k;
    for (size_t i = 0; i < count; ++i) k.append(kinds[i] == KERF_CUSP_EXTRAORDINARY ? "extraordinary" : "ordinary");
    return py::make_tuple(out, k);
}

py::dict curve_offset_frame(const py::list &segments, bool closed, const py::object &params, double d, double t)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "offset_frame");
    kerf_report rep = KERF_REPORT_INIT;
    kerf_frame f;
    run_released(rep, [&] { return kerf_curve_offset_frame(in.c, d, t, &f, &rep); });
    return frame_dict(f, 2);
}

int32_t curve_continuity(const py::list &segments, bool closed, const py::object &params, size_t joint,
                         double tol, double angle_tol)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "continuity");
    kerf_report rep = KERF_REPORT_INIT;
    int32_t g = 0;
    check(kerf_curve_continuity(in.c, joint, tol, angle_tol, &g, &rep), rep);
    return g;
}

double curve_area(const py::list &segments, bool closed, const py::object &params)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "area");
    kerf_report rep = KERF_REPORT_INIT;
    double a = 0.0;
    check(kerf_curve_area(in.c, &a, &rep), rep);
    return a;
}

py::tuple curve_to_nurbs(const py::list &segments, bool closed, const py::object &params, double tol,
                         double angle_tol)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "to_nurbs");
    kerf_report rep = KERF_REPORT_INIT;
    size_t p = 0, n = 0, nk = 0, cnt = 0, kc = 0;
    check(kerf_curve_bspline_size(in.c, &p, &n, &nk, &rep), rep);
    size_t dim = kerf_curve_dim(in.c);
    bool rational = kerf_curve_is_rational(in.c) != 0;
    std::vector<double> P(n * dim), W(n), K(nk);
    run_released(rep, [&] {
        return kerf_curve_to_nurbs(in.c, tol, angle_tol, P.data(), W.data(), K.data(), &cnt, &kc, &rep);
    });
    Arr op = new_array({(py::ssize_t)cnt, (py::ssize_t)dim}), ow = new_array({(py::ssize_t)cnt}),
        ok = new_array({(py::ssize_t)kc});
    std::memcpy(op.mutable_data(), P.data(), cnt * dim * sizeof(double));
    std::memcpy(ow.mutable_data(), W.data(), cnt * sizeof(double));
    std::memcpy(ok.mutable_data(), K.data(), kc * sizeof(double));
    return py::make_tuple(p, op, weights_or_none(ow, rational), ok);
}

py::list curve_self_intersect(const py::list &segments, bool closed, const py::object &params, double tol)
{
    CurveHandle in;
    make_curve(segments, closed, params, in, "self_intersect");
    kerf_report rep = KERF_REPORT_INIT;
    std::vector<kerf_intersection> buf(64);
    size_t count = 0;
    kerf_status st = kerf_curve_self_intersect(in.c, tol, nullptr, buf.data(), buf.size(), &count, &rep);
    if (st == KERF_ERR_BUFFER) {
        buf.resize((size_t)rep.index);
        rep = KERF_REPORT_INIT;
        st = kerf_curve_self_intersect(in.c, tol, nullptr, buf.data(), buf.size(), &count, &rep);
    }
    check(st, rep);
    py::list out;
    for (size_t i = 0; i < count; ++i)
        out.append(py::make_tuple(buf[i].s, buf[i].t, buf[i].point[0], buf[i].point[1], buf[i].tangential != 0));
    return out;
}

py::list offset_methods()
{
    py::list l;
    for (int32_t i = 0; i < KERF_OFFSET_METHOD_COUNT; ++i) l.append(kerf_offset_method_name(i));
    return l;
}

} // namespace

void kerfpy::bind_offsets(py::module_ &m)
{
    m.def("curve_offset", &curve_offset, py::arg("segments"), py::arg("closed"), py::arg("params"), py::arg("d"),
          py::arg("tol"), py::arg("method") = "auto", py::arg("max_segments") = 100000, py::arg("samples") = 24,
          "Offset a planar chain: ([(points, weights, a, b), ...], closed, achieved error, fits).");
    m.def("curve_offset_error", &curve_offset_error, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("d"), py::arg("out_segments"), py::arg("out_params"), py::arg("samples") = 200,
          "Independent two-sided error of an offset approximation (dense sampling, global nearest points).");
    m.def("curve_curvature_range", &curve_curvature_range, py::arg("segments"), py::arg("closed"),
          py::arg("params"), "Curvature extremes and critical offset distances (dict).");
    m.def("curve_offset_cusps", &curve_offset_cusps, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("d"), "Chain parameters where the offset at d has a cusp (1 + d k = 0).");
    m.def("curve_offset_frame", &curve_offset_frame, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("d"), py::arg("t"), "Frame of the exact offset at chain parameter t (dict).");
    m.def("curve_continuity", &curve_continuity, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("joint"), py::arg("tol") = 1e-9, py::arg("angle_tol") = 1e-9,
          "Continuity class of a joint: -1 gap, 0 G0, 1 G1, 2 G2.");
    m.def("curve_area", &curve_area, py::arg("segments"), py::arg("closed"), py::arg("params"),
          "Signed area of a closed planar chain (counter-clockwise > 0).");
    m.def("curve_to_nurbs", &curve_to_nurbs, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("tol") = 1e-9, py::arg("angle_tol") = 1e-9,
          "One clamped NURBS with multiplicity p-1 at G1 joints: (degree, points, weights, knots).");
    m.def("curve_self_intersect", &curve_self_intersect, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("tol") = 1e-9, "Self-intersections [(s, t, x, y, tangential), ...].");
    m.def("offset_methods", &offset_methods, "Names of the offset methods, by their C enum value.");
}
