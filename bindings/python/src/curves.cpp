// curves.cpp - the _kerf functions of single curves: Bezier segments and B-splines
// (evaluation, derivatives, split, elevation, reduction, frames, length,
// nearest points, conversion between B-splines and Bezier chains).
#include "convert.hpp"

#include <cstring>
#include <vector>

using namespace kerfpy;

namespace {

py::object bezier_eval(const py::object &points, const py::object &weights, const py::object &t)
{
    Points p = points_in(points, weights, "bezier_eval");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
        double tv = t.cast<double>();
        Arr out = new_array({(py::ssize_t)p.dim});
        double *o = out.mutable_data();
        run_released(rep, [&] { return kerf_bezier_eval(&b, tv, o, &rep); });
        return std::move(out);
    }
    Arr ts = Arr::ensure(t);
    if (!ts || ts.ndim() != 1) shape_error("bezier_eval: t must be a number or shape (m,), got " +
                                           (ts ? shape_str(ts) : std::string("a non-array")));
    Arr out = new_array({ts.shape(0), (py::ssize_t)p.dim});
    const double *tp = ts.data();
    double *o = out.mutable_data();
    size_t m = (size_t)ts.shape(0);
    run_released(rep, [&] { return kerf_bezier_eval_many(&b, m, tp, o, &rep); });
    return std::move(out);
}

Arr bezier_deriv(const py::object &points, const py::object &weights, size_t order, double t)
{
    Points p = points_in(points, weights, "bezier_deriv");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    if (order > KERF_MAX_DEGREE) shape_error("bezier_deriv: order must be at most " + std::to_string(KERF_MAX_DEGREE));
    Arr out = new_array({(py::ssize_t)order + 1, (py::ssize_t)p.dim});
    double *o = out.mutable_data();
    run_released(rep, [&] { return kerf_bezier_deriv(&b, order, t, o, &rep); });
    return out;
}

Arr bezier_hodograph(const py::object &points)
{
    Points p = points_in(points, py::none(), "bezier_hodograph");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    Arr out = new_array({(py::ssize_t)p.count - 1, (py::ssize_t)p.dim});
    double *o = out.mutable_data();
    run_released(rep, [&] { return kerf_bezier_hodograph(&b, p.count > 1 ? o : nullptr, &rep); });
    return out;
}

py::tuple bezier_split(const py::object &points, const py::object &weights, double t)
{
    Points p = points_in(points, weights, "bezier_split");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    py::ssize_t n1 = (py::ssize_t)p.count, d = (py::ssize_t)p.dim;
    Arr lp = new_array({n1, d}), rp = new_array({n1, d}), lw = new_array({n1}), rw = new_array({n1});
    double *a = lp.mutable_data(), *bb = rp.mutable_data(), *c = lw.mutable_data(), *e = rw.mutable_data();
    run_released(rep, [&] { return kerf_bezier_split(&b, t, a, c, bb, e, &rep); });
    return py::make_tuple(lp, weights_or_none(lw, p.rational), rp, weights_or_none(rw, p.rational));
}

py::tuple bezier_subsegment(const py::object &points, const py::object &weights, double a, double bpar)
{
    Points p = points_in(points, weights, "bezier_subsegment");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    Arr op = new_array({(py::ssize_t)p.count, (py::ssize_t)p.dim}), ow = new_array({(py::ssize_t)p.count});
    double *x = op.mutable_data(), *w = ow.mutable_data();
    run_released(rep, [&] { return kerf_bezier_subsegment(&b, a, bpar, x, w, &rep); });
    return py::make_tuple(op, weights_or_none(ow, p.rational));
}

py::tuple bezier_elevate(const py::object &points, const py::object &weights, size_t r)
{
    Points p = points_in(points, weights, "bezier_elevate");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    if (r > KERF_MAX_DEGREE) shape_error("bezier_elevate: r is too large");
    py::ssize_t m = (py::ssize_t)(p.count + r);
    Arr op = new_array({m, (py::ssize_t)p.dim}), ow = new_array({m});
    double *x = op.mutable_data(), *w = ow.mutable_data();
    run_released(rep, [&] { return kerf_bezier_elevate(&b, r, x, w, &rep); });
    return py::make_tuple(op, weights_or_none(ow, p.rational));
}

py::tuple bezier_reduce(const py::object &points, const py::object &weights, size_t m)
{
    Points p = points_in(points, weights, "bezier_reduce");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    if (m >= p.count - 1 && p.count >= 1)
        shape_error("bezier_reduce: target degree " + std::to_string(m) + " must be below the degree " +
                    std::to_string(p.count - 1));
    Arr op = new_array({(py::ssize_t)m + 1, (py::ssize_t)p.dim}), ow = new_array({(py::ssize_t)m + 1});
    double *x = op.mutable_data(), *w = ow.mutable_data();
    run_released(rep, [&] { return kerf_bezier_reduce(&b, m, x, w, &rep); });
    return py::make_tuple(op, weights_or_none(ow, p.rational), rep.residual);
}

py::tuple bezier_bbox(const py::object &points, const py::object &weights, bool tight)
{
    Points p = points_in(points, weights, "bezier_bbox");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    Arr lo = new_array({(py::ssize_t)p.dim}), hi = new_array({(py::ssize_t)p.dim});
    double *l = lo.mutable_data(), *h = hi.mutable_data();
    run_released(rep, [&] { return tight ? kerf_bezier_bbox(&b, l, h, &rep) : kerf_bezier_bbox_hull(&b, l, h, &rep); });
    return py::make_tuple(lo, hi);
}

py::dict bezier_frame(const py::object &points, const py::object &weights, double t)
{
    Points p = points_in(points, weights, "bezier_frame");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    kerf_frame f;
    run_released(rep, [&] { return kerf_bezier_frame(&b, t, &f, &rep); });
    return frame_dict(f, p.dim);
}

double bezier_length(const py::object &points, const py::object &weights, double a, double bpar, double tol)
{
    Points p = points_in(points, weights, "bezier_length");
    kerf_bezier b = bezier_view(p);
    kerf_report rep = KERF_REPORT_INIT;
    double len = 0;
    run_released(rep, [&] { return kerf_bezier_length(&b, a, bpar, tol, &len, &rep); });
    return len;
}

py::tuple bezier_nearest(const py::object &points, const py::object &weights, const py::object &query)
{
    Points p = points_in(points, weights, "bezier_nearest");
    kerf_bezier b = bezier_view(p);
    Arr q = query_in(query, p.dim, "bezier_nearest");
    kerf_report rep = KERF_REPORT_INIT;
    Arr pt = new_array({(py::ssize_t)p.dim});
    double t = 0, d = 0, *o = pt.mutable_data();
    const double *qq = q.data();
    run_released(rep, [&] { return kerf_bezier_nearest(&b, qq, &t, o, &d, &rep); });
    return py::make_tuple(t, pt, d);
}

py::tuple bspline_domain(size_t degree, const py::object &points, const py::object &weights,
                         const py::object &knots, bool periodic)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    double lo = 0, hi = 0;
    kerf_status st = kerf_bspline_domain(&s.view, &lo, &hi, &rep);
    check(st, rep);
    return py::make_tuple(lo, hi);
}

py::object bspline_eval(size_t degree, const py::object &points, const py::object &weights,
                        const py::object &knots, bool periodic, const py::object &t)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    kerf_status st = KERF_OK;
    size_t dim = s.p.dim;
    if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
        double tv = t.cast<double>();
        Arr out = new_array({(py::ssize_t)dim});
        double *o = out.mutable_data();
        run_released(rep, [&] { return kerf_bspline_eval(&s.view, tv, o, &rep); });
        return std::move(out);
    }
    Arr ts = Arr::ensure(t);
    if (!ts || ts.ndim() != 1) shape_error("bspline_eval: t must be a number or shape (m,)");
    size_t m = (size_t)ts.shape(0);
    Arr out = new_array({(py::ssize_t)m, (py::ssize_t)dim});
    std::vector<double> tmp(m * dim);
    const double *tp = ts.data();
    size_t bad = 0;
    {
        py::gil_scoped_release nogil;
        for (size_t j = 0; j < m; ++j) {
            st = kerf_bspline_eval(&s.view, tp[j], tmp.data() + j * dim, &rep);
            if (st != KERF_OK) {
                bad = j;
                break;
            }
        }
    }
    if (st != KERF_OK) {
        std::string msg = "parameter " + std::to_string(bad) + ": " + message_of(st, rep);
        std::strncpy(rep.message, msg.c_str(), sizeof rep.message - 1);
        rep.index = (int64_t)bad;
        check(st, rep);
    }
    std::memcpy(out.mutable_data(), tmp.data(), tmp.size() * sizeof(double));
    return std::move(out);
}

Arr bspline_deriv(size_t degree, const py::object &points, const py::object &weights, const py::object &knots,
                  bool periodic, size_t order, double t)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    if (order > KERF_MAX_DEGREE) shape_error("bspline_deriv: order is too large");
    Arr out = new_array({(py::ssize_t)order + 1, (py::ssize_t)s.p.dim});
    double *o = out.mutable_data();
    run_released(rep, [&] { return kerf_bspline_deriv(&s.view, order, t, o, &rep); });
    return out;
}

py::tuple bspline_insert_knot(size_t degree, const py::object &points, const py::object &weights,
                              const py::object &knots, bool periodic, double u, size_t times)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    if (times > KERF_MAX_DEGREE) shape_error("bspline_insert_knot: times exceeds the largest degree");
    py::ssize_t n = (py::ssize_t)(s.view.count + times), k = (py::ssize_t)(s.view.knot_count + times);
    Arr op = new_array({n, (py::ssize_t)s.p.dim}), ow = new_array({n}), ok = new_array({k});
    double *a = op.mutable_data(), *b = ow.mutable_data(), *c = ok.mutable_data();
    run_released(rep, [&] { return kerf_bspline_insert_knot(&s.view, u, times, a, b, c, &rep); });
    return py::make_tuple(op, weights_or_none(ow, s.p.rational), ok);
}

py::dict bspline_frame(size_t degree, const py::object &points, const py::object &weights,
                       const py::object &knots, bool periodic, double t)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    kerf_frame f;
    run_released(rep, [&] { return kerf_bspline_frame(&s.view, t, &f, &rep); });
    return frame_dict(f, s.p.dim);
}

double bspline_length(size_t degree, const py::object &points, const py::object &weights, const py::object &knots,
                      bool periodic, double a, double b, double tol)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    double len = 0;
    run_released(rep, [&] { return kerf_bspline_length(&s.view, a, b, tol, &len, &rep); });
    return len;
}

py::tuple bspline_nearest(size_t degree, const py::object &points, const py::object &weights,
                          const py::object &knots, bool periodic, const py::object &query)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    Arr q = query_in(query, s.p.dim, "bspline_nearest");
    kerf_report rep = KERF_REPORT_INIT;
    Arr pt = new_array({(py::ssize_t)s.p.dim});
    double t = 0, d = 0, *o = pt.mutable_data();
    const double *qq = q.data();
    run_released(rep, [&] { return kerf_bspline_nearest(&s.view, qq, &t, o, &d, &rep); });
    return py::make_tuple(t, pt, d);
}

py::tuple bspline_to_beziers(size_t degree, const py::object &points, const py::object &weights,
                             const py::object &knots, bool periodic)
{
    Spline s = spline_in(degree, points, weights, knots, periodic);
    kerf_report rep = KERF_REPORT_INIT;
    CurveHandle h;
    run_released(rep, [&] { return kerf_curve_from_bspline(&s.view, nullptr, &h.c, &rep); });
    return py::make_tuple(curve_segments(h.c), kerf_curve_is_closed(h.c) != 0);
}

py::tuple beziers_to_bspline(const py::list &segments, bool closed, double tol)
{
    std::vector<Points> keep;
    std::vector<kerf_bezier> views;
    if (segments.size() == 0) shape_error("beziers_to_bspline: at least one segment is needed");
    for (size_t i = 0; i < segments.size(); ++i) {
        py::tuple item = segments[i].cast<py::tuple>();
        if (item.size() < 1) shape_error("beziers_to_bspline: each segment is (points, weights)");
        keep.push_back(points_in(item[0], item.size() > 1 ? py::object(item[1]) : py::none(), "segment"));
    }
    for (const Points &p : keep) views.push_back(bezier_view(p));
    kerf_report rep = KERF_REPORT_INIT;
    CurveHandle h;
    kerf_status st = kerf_curve_from_beziers(views.size(), views.data(), closed ? 1 : 0, nullptr, &h.c, &rep);
    check(st, rep);
    size_t p = 0, n = 0, nk = 0;
    check(kerf_curve_bspline_size(h.c, &p, &n, &nk, &rep), rep);
    size_t dim = kerf_curve_dim(h.c);
    bool rational = kerf_curve_is_rational(h.c) != 0;
    Arr op = new_array({(py::ssize_t)n, (py::ssize_t)dim}), ow = new_array({(py::ssize_t)n}),
        ok = new_array({(py::ssize_t)nk});
    double *a = op.mutable_data(), *b = ow.mutable_data(), *c = ok.mutable_data();
    run_released(rep, [&] { return kerf_curve_to_bspline(h.c, tol, a, b, c, &rep); });
    return py::make_tuple(p, op, weights_or_none(ow, rational), ok);
}

} // namespace

void kerfpy::bind_curves(py::module_ &m)
{
    m.def("bezier_eval", &bezier_eval, py::arg("points"), py::arg("weights"), py::arg("t"),
          "Point(s) at t (a number -> shape (dim,), shape (m,) -> shape (m, dim)).");
    m.def("bezier_deriv", &bezier_deriv, py::arg("points"), py::arg("weights"), py::arg("order"), py::arg("t"),
          "Derivatives 0..order at t, shape (order+1, dim).");
    m.def("bezier_hodograph", &bezier_hodograph, py::arg("points"), "Control points of the derivative.");
    m.def("bezier_split", &bezier_split, py::arg("points"), py::arg("weights"), py::arg("t"),
          "Split at t: (left_points, left_weights, right_points, right_weights).");
    m.def("bezier_subsegment", &bezier_subsegment, py::arg("points"), py::arg("weights"), py::arg("a"),
          py::arg("b"), "The sub-segment over [a, b]: (points, weights).");
    m.def("bezier_elevate", &bezier_elevate, py::arg("points"), py::arg("weights"), py::arg("r"),
          "Degree elevation by r: (points, weights).");
    m.def("bezier_reduce", &bezier_reduce, py::arg("points"), py::arg("weights"), py::arg("degree"),
          "Least-squares degree reduction: (points, weights, max control point deviation).");
    m.def("bezier_bbox", &bezier_bbox, py::arg("points"), py::arg("weights"), py::arg("tight") = true,
          "Bounding box (lo, hi): tight (curve extrema) or of the control points.");
    m.def("bezier_frame", &bezier_frame, py::arg("points"), py::arg("weights"), py::arg("t"),
          "Frame at t: dict of point, tangent, normal, speed, curvature, dcurvature.");
    m.def("bezier_length", &bezier_length, py::arg("points"), py::arg("weights"), py::arg("a"), py::arg("b"),
          py::arg("tol"), "Arc length over [a, b] within tol.");
    m.def("bezier_nearest", &bezier_nearest, py::arg("points"), py::arg("weights"), py::arg("query"),
          "Global nearest point: (t, point, distance).");
    m.def("bspline_domain", &bspline_domain, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), "Parameter domain (lo, hi).");
    m.def("bspline_eval", &bspline_eval, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("t"), "Point(s) at t by de Boor's algorithm.");
    m.def("bspline_deriv", &bspline_deriv, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("order"), py::arg("t"), "Derivatives 0..order at t.");
    m.def("bspline_insert_knot", &bspline_insert_knot, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("u"), py::arg("times") = 1,
          "Boehm knot insertion: (points, weights, knots).");
    m.def("bspline_frame", &bspline_frame, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("t"), "Frame at t.");
    m.def("bspline_length", &bspline_length, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("a"), py::arg("b"), py::arg("tol"), "Arc length.");
    m.def("bspline_nearest", &bspline_nearest, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"), py::arg("query"), "Global nearest point: (t, point, distance).");
    m.def("bspline_to_beziers", &bspline_to_beziers, py::arg("degree"), py::arg("points"), py::arg("weights"),
          py::arg("knots"), py::arg("periodic"),
          "Piecewise Bezier form: ([(points, weights, a, b), ...], closed).");
    m.def("beziers_to_bspline", &beziers_to_bspline, py::arg("segments"), py::arg("closed"), py::arg("tol"),
          "One clamped B-spline from [(points, weights), ...]: (degree, points, weights, knots).");
}
