// _kerf: pybind11 bindings over libkerf's public C ABI (kerf/kerf.h only).
//
// Conventions: inputs are C-contiguous float64 numpy arrays (other dtypes are
// converted), shapes are checked here with messages that name the expected
// shape; outputs are numpy arrays allocated here and filled by the C call;
// the GIL is released around each kernel call (never around a Python
// callback); negative statuses raise the exception classes of kerf._errors,
// positive ones issue the matching warnings.  The Pythonic classes live in
// the pure-Python package (kerf/curves.py) on top of these functions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <kerf/kerf.h>
#ifdef KERF_HAVE_OPENMESH
#include "kerf_mesh_export.hpp"
#endif

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace py = pybind11;

using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace {

// ---- status -> exception / warning -----------------------------------------

py::handle g_errors; // the kerf._errors module, kept alive for the process

py::handle error_class(kerf_status st)
{
    const char *name = "KerfError";
    switch (st) {
    case KERF_ERR_NULL:
    case KERF_ERR_INVALID:
    case KERF_ERR_BUFFER:
    case KERF_ERR_VERSION: name = "InvalidArgumentError"; break;
    case KERF_ERR_NONFINITE: name = "NonFiniteError"; break;
    case KERF_ERR_DEGENERATE: name = "DegenerateError"; break;
    case KERF_ERR_NO_CONVERGENCE: name = "ConvergenceError"; break;
    case KERF_ERR_NOMEM: name = "KerfMemoryError"; break;
    case KERF_ERR_WEIGHT: name = "WeightError"; break;
    case KERF_ERR_KNOTS: name = "KnotError"; break;
    case KERF_ERR_DOMAIN: name = "DomainError"; break;
    case KERF_ERR_RANGE: name = "RangeError"; break;
    default: break;
    }
    return g_errors.attr(name);
}

py::handle warning_class(kerf_status st)
{
    return g_errors.attr(st == KERF_WARN_ILL_CONDITIONED ? "IllConditionedWarning" : "ToleranceWarning");
}

std::string message_of(kerf_status st, const kerf_report &rep)
{
    std::string m = rep.message[0] ? rep.message : kerf_status_str(st);
    return m;
}

// Raise for errors, warn for warnings, nothing for KERF_OK.  Call with the GIL.
void check(kerf_status st, const kerf_report &rep)
{
    if (st == KERF_OK) return;
    std::string msg = message_of(st, rep);
    if (st < 0) {
        py::object cls = py::reinterpret_borrow<py::object>(error_class(st));
        py::object exc = cls(msg, st, rep.argument, rep.index);
        PyErr_SetObject(cls.ptr(), exc.ptr());
        throw py::error_already_set();
    }
    py::object cls = py::reinterpret_borrow<py::object>(warning_class(st));
    if (PyErr_WarnEx(cls.ptr(), msg.c_str(), 2) < 0) throw py::error_already_set();
}

// Run a kernel call with the GIL released, then raise or warn for its status.
template <class F> void run_released(kerf_report &rep, F &&call)
{
    kerf_status st;
    {
        py::gil_scoped_release nogil;
        st = call();
    }
    check(st, rep);
}

[[noreturn]] void shape_error(const std::string &msg)
{
    py::object cls = py::reinterpret_borrow<py::object>(g_errors.attr("InvalidArgumentError"));
    py::object exc = cls(msg, (int)KERF_ERR_INVALID, 0, -1);
    PyErr_SetObject(cls.ptr(), exc.ptr());
    throw py::error_already_set();
}

std::string shape_str(const py::array &a)
{
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) {
        if (i) s += ", ";
        s += std::to_string(a.shape(i));
    }
    if (a.ndim() == 1) s += ",";
    return s + ")";
}

// ---- input views -------------------------------------------------------------

struct Points {
    Arr pts;
    Arr w; // size 0 when integral
    bool rational = false;
    size_t count = 0, dim = 0;
};

Points points_in(const py::object &points, const py::object &weights, const char *what)
{
    Points p;
    p.pts = Arr::ensure(points);
    if (!p.pts) shape_error(std::string(what) + ": points must be a float array of shape (count, dim)");
    if (p.pts.ndim() != 2 || p.pts.shape(0) < 1 || p.pts.shape(1) < 1 || p.pts.shape(1) > KERF_MAX_DIM)
        shape_error(std::string(what) + ": points must have shape (count, dim) with count >= 1 and dim in 1.." +
                    std::to_string(KERF_MAX_DIM) + ", got " + shape_str(p.pts));
    p.count = (size_t)p.pts.shape(0);
    p.dim = (size_t)p.pts.shape(1);
    if (!weights.is_none()) {
        p.w = Arr::ensure(weights);
        if (!p.w || p.w.ndim() != 1 || (size_t)p.w.shape(0) != p.count)
            shape_error(std::string(what) + ": weights must have shape (" + std::to_string(p.count) +
                        ",), got " + (p.w ? shape_str(p.w) : std::string("a non-array")));
        p.rational = true;
    }
    return p;
}

kerf_bezier bezier_view(const Points &p)
{
    kerf_bezier b;
    b.degree = p.count - 1;
    b.dim = p.dim;
    b.points = p.pts.data();
    b.weights = p.rational ? p.w.data() : nullptr;
    return b;
}

struct Spline {
    Points p;
    Arr knots;
    kerf_bspline view;
};

Spline spline_in(size_t degree, const py::object &points, const py::object &weights,
                 const py::object &knots, bool periodic)
{
    Spline s;
    s.p = points_in(points, weights, "bspline");
    s.knots = Arr::ensure(knots);
    if (!s.knots || s.knots.ndim() != 1)
        shape_error("bspline: knots must have shape (k,), got " +
                    (s.knots ? shape_str(s.knots) : std::string("a non-array")));
    s.view.degree = degree;
    s.view.dim = s.p.dim;
    s.view.count = s.p.count;
    s.view.points = s.p.pts.data();
    s.view.weights = s.p.rational ? s.p.w.data() : nullptr;
    s.view.knot_count = (size_t)s.knots.shape(0);
    s.view.knots = s.knots.data();
    s.view.periodic = periodic ? 1 : 0;
    return s;
}

Arr new_array(std::vector<py::ssize_t> shape) { return Arr(shape); }

py::object weights_or_none(const Arr &w, bool rational) { return rational ? py::object(w) : py::none(); }

py::dict frame_dict(const kerf_frame &f, size_t dim)
{
    Arr point = new_array({(py::ssize_t)dim}), tangent = new_array({(py::ssize_t)dim}),
        normal = new_array({(py::ssize_t)dim});
    for (size_t k = 0; k < dim; ++k) {
        point.mutable_data()[k] = f.point[k];
        tangent.mutable_data()[k] = f.tangent[k];
        normal.mutable_data()[k] = f.normal[k];
    }
    py::dict d;
    d["point"] = point;
    d["tangent"] = tangent;
    d["normal"] = normal;
    d["speed"] = f.speed;
    d["curvature"] = f.curvature;
    d["dcurvature"] = f.dcurvature;
    return d;
}

// ---- Bézier ----------------------------------------------------------------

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

Arr query_in(const py::object &q, size_t dim, const char *what)
{
    Arr a = Arr::ensure(q);
    if (!a || a.ndim() != 1 || (size_t)a.shape(0) != dim)
        shape_error(std::string(what) + ": query must have shape (" + std::to_string(dim) + ",), got " +
                    (a ? shape_str(a) : std::string("a non-array")));
    return a;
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

Arr bernstein_basis(size_t degree, double t)
{
    kerf_report rep = KERF_REPORT_INIT;
    if (degree > KERF_MAX_DEGREE) shape_error("bernstein_basis: degree exceeds " + std::to_string(KERF_MAX_DEGREE));
    Arr out = new_array({(py::ssize_t)degree + 1});
    kerf_status st = kerf_bernstein_basis(degree, t, out.mutable_data(), &rep);
    check(st, rep);
    return out;
}

// ---- B-spline ----------------------------------------------------------------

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

// ---- chains (kerf_curve) --------------------------------------------------------

struct CurveHandle {
    kerf_curve *c = nullptr;
    ~CurveHandle() { kerf_curve_free(c); }
};

py::list curve_segments(const kerf_curve *c)
{
    py::list out;
    size_t n = kerf_curve_segment_count(c);
    for (size_t i = 0; i < n; ++i) {
        kerf_bezier seg;
        double a = 0, b = 0;
        kerf_report rep = KERF_REPORT_INIT;
        check(kerf_curve_segment(c, i, &seg, &a, &b, &rep), rep);
        Arr pts = new_array({(py::ssize_t)seg.degree + 1, (py::ssize_t)seg.dim});
        std::memcpy(pts.mutable_data(), seg.points, (seg.degree + 1) * seg.dim * sizeof(double));
        py::object w = py::none();
        if (seg.weights) {
            Arr wa = new_array({(py::ssize_t)seg.degree + 1});
            std::memcpy(wa.mutable_data(), seg.weights, (seg.degree + 1) * sizeof(double));
            w = wa;
        }
        out.append(py::make_tuple(pts, w, a, b));
    }
    return out;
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

// Build a kerf_curve from [(points, weights), ...], closed, params (or None).
void make_curve(const py::list &segments, bool closed, const py::object &params, CurveHandle &h,
                const char *what)
{
    std::vector<Points> keep;
    std::vector<kerf_bezier> views;
    if (segments.size() == 0) shape_error(std::string(what) + ": at least one segment is needed");
    for (size_t i = 0; i < segments.size(); ++i) {
        py::tuple item = segments[i].cast<py::tuple>();
        if (item.size() < 1) shape_error(std::string(what) + ": each segment is (points, weights)");
        keep.push_back(points_in(item[0], item.size() > 1 ? py::object(item[1]) : py::none(), what));
    }
    for (const Points &p : keep) views.push_back(bezier_view(p));
    kerf_report rep = KERF_REPORT_INIT;
    check(kerf_curve_from_beziers(views.size(), views.data(), closed ? 1 : 0, nullptr, &h.c, &rep), rep);
    if (!params.is_none()) {
        Arr pa = Arr::ensure(params);
        if (!pa || pa.ndim() != 1 || (size_t)pa.shape(0) != views.size() + 1)
            shape_error(std::string(what) + ": params must have shape (" + std::to_string(views.size() + 1) + ",)");
        check(kerf_curve_set_params(h.c, pa.data(), &rep), rep);
    }
}

int32_t method_of(const std::string &name)
{
    int32_t m = kerf_offset_method_from_name(name.c_str());
    if (m < 0) {
        std::string all;
        for (int32_t i = 0; i < KERF_OFFSET_METHOD_COUNT; ++i) all += std::string(i ? ", " : "") + kerf_offset_method_name(i);
        shape_error("unknown offset method '" + name + "' (one of: " + all + ")");
    }
    return m;
}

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

struct RegionHandle {
    kerf_region *r = nullptr;
    ~RegionHandle() { kerf_region_free(r); }
};

py::list region_loops(const kerf_region *r)
{
    py::list loops;
    for (size_t i = 0; i < kerf_region_loop_count(r); ++i) {
        const kerf_curve *l = kerf_region_loop(r, i);
        loops.append(py::make_tuple(curve_segments(l), kerf_curve_is_closed(l) != 0));
    }
    return loops;
}

// A region of curves [(segments, closed, params), ...]: by nesting
// (kerf_region_from_curves), or filled (kerf_region_from_fills) when fills
// is a list of (path, rule) per curve.
void make_region(const py::list &curves, const py::object &fills, double close_tol, RegionHandle &in,
                 const char *what)
{
    std::vector<std::unique_ptr<CurveHandle>> keep;
    std::vector<const kerf_curve *> cs;
    for (size_t i = 0; i < curves.size(); ++i) {
        py::tuple t = curves[i].cast<py::tuple>();
        if (t.size() != 3) shape_error(std::string(what) + ": each curve is (segments, closed, params)");
        keep.emplace_back(new CurveHandle());
        make_curve(t[0].cast<py::list>(), t[1].cast<bool>(), t[2], *keep.back(), "region");
        cs.push_back(keep.back()->c);
    }
    if (cs.empty()) shape_error(std::string(what) + ": at least one curve is needed");
    kerf_report rep = KERF_REPORT_INIT;
    if (fills.is_none()) {
        check(kerf_region_from_curves(cs.size(), cs.data(), close_tol, nullptr, &in.r, &rep), rep);
        return;
    }
    py::list fl = fills.cast<py::list>();
    if (fl.size() != cs.size()) shape_error(std::string(what) + ": one (path, rule) per curve is needed");
    std::vector<kerf_fill> f(cs.size());
    for (size_t i = 0; i < cs.size(); ++i) {
        py::tuple t = fl[i].cast<py::tuple>();
        if (t.size() != 2) shape_error(std::string(what) + ": each fill is (path, rule)");
        f[i].path = t[0].cast<uint32_t>();
        f[i].rule = t[1].cast<int32_t>();
    }
    run_released(rep, [&] { return kerf_region_from_fills(cs.size(), cs.data(), f.data(), close_tol, nullptr, &in.r, &rep); });
}

py::list region_fill(const py::list &curves, const py::list &fills, double close_tol)
{
    RegionHandle in;
    make_region(curves, fills, close_tol, in, "region_fill");
    return region_loops(in.r);
}

py::list region_offset(const py::list &curves, double d, double tol, int32_t join, double miter_limit,
                        const std::string &method, double close_tol, bool outline, int32_t cap, double fillet,
                        const py::object &fills)
{
    kerf_report rep = KERF_REPORT_INIT;
    RegionHandle in, out;
    make_region(curves, fills, close_tol, in, "region_offset");
    kerf_trim_options o = KERF_TRIM_OPTIONS_INIT;
    o.join = join;
    o.miter_limit = miter_limit;
    o.method = method_of(method);
    o.outline = outline ? 1 : 0;
    o.cap = cap;
    o.fillet = fillet;
    run_released(rep, [&] { return kerf_region_offset(in.r, d, tol, &o, nullptr, &out.r, &rep); });
    return region_loops(out.r);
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

// ---- surfaces ------------------------------------------------------------------------

struct PatchIn {
    Arr pts, w;
    kerf_patch view;
};

// points (p+1, q+1, dim), weights (p+1, q+1) or None
PatchIn patch_in(const py::object &points, const py::object &weights, const char *what)
{
    PatchIn p;
    p.pts = Arr::ensure(points);
    if (!p.pts || p.pts.ndim() != 3 || p.pts.shape(0) < 2 || p.pts.shape(1) < 2 || p.pts.shape(2) < 1 ||
        p.pts.shape(2) > KERF_MAX_DIM)
        shape_error(std::string(what) + ": points must have shape (p+1, q+1, dim) with p, q >= 1, got " +
                    (p.pts ? shape_str(p.pts) : std::string("a non-array")));
    p.view.degree_u = (size_t)p.pts.shape(0) - 1;
    p.view.degree_v = (size_t)p.pts.shape(1) - 1;
    p.view.dim = (size_t)p.pts.shape(2);
    p.view.points = p.pts.data();
    p.view.weights = nullptr;
    if (!weights.is_none()) {
        p.w = Arr::ensure(weights);
        if (!p.w || p.w.ndim() != 2 || p.w.shape(0) != p.pts.shape(0) || p.w.shape(1) != p.pts.shape(1))
            shape_error(std::string(what) + ": weights must have shape (" + std::to_string(p.pts.shape(0)) + ", " +
                        std::to_string(p.pts.shape(1)) + "), got " + (p.w ? shape_str(p.w) : std::string("a non-array")));
        p.view.weights = p.w.data();
    }
    return p;
}

Arr vec3(const double *x)
{
    Arr a = new_array({3});
    for (int k = 0; k < 3; ++k) a.mutable_data()[k] = x[k];
    return a;
}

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

// A B-spline surface's arrays checked and viewed (the arrays held while the view is used).
struct BSurfIn {
    Arr P, W, KU, KV;
    kerf_bspline_surface view;
};

BSurfIn bsurf_in(size_t pu, size_t pv, const py::object &points, const py::object &weights, const py::object &knots_u,
                 const py::object &knots_v, const char *fn)
{
    BSurfIn b;
    b.P = Arr::ensure(points);
    b.KU = Arr::ensure(knots_u);
    b.KV = Arr::ensure(knots_v);
    std::string f(fn);
    if (!b.P || b.P.ndim() != 3 || b.P.shape(2) != 3) shape_error(f + ": points must have shape (cu, cv, 3)");
    if (!b.KU || b.KU.ndim() != 1 || !b.KV || b.KV.ndim() != 1) shape_error(f + ": knots must be 1-D");
    size_t cu = (size_t)b.P.shape(0), cv = (size_t)b.P.shape(1);
    if ((size_t)b.KU.shape(0) != cu + pu + 1 || (size_t)b.KV.shape(0) != cv + pv + 1)
        shape_error(f + ": knots need count + degree + 1 values per direction");
    if (!weights.is_none()) {
        b.W = Arr::ensure(weights);
        if (!b.W || b.W.ndim() != 2 || (size_t)b.W.shape(0) != cu || (size_t)b.W.shape(1) != cv)
            shape_error(f + ": weights must have shape (cu, cv)");
    }
    b.view = kerf_bspline_surface{ pu, pv, cu, cv, 3, b.P.data(), weights.is_none() ? nullptr : b.W.data(),
                                   b.KU.data(), b.KV.data() };
    return b;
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

py::dict bsurface_offset_mesh(size_t pu, size_t pv, const py::object &points, const py::object &weights,
                              const py::object &knots_u, const py::object &knots_v, double d, double tol,
                              const std::string &path, bool trim, uint32_t grid)
{
    BSurfIn b = bsurf_in(pu, pv, points, weights, knots_u, knots_v, "bsurface_offset_mesh");
    return run_mesh([&](const kerf_mesh_options *mo, kerf_mesh **m, kerf_report *rep) {
        return kerf_bspline_surface_offset_mesh(&b.view, d, tol, mo, nullptr, m, rep);
    }, trim, grid, path);
}

// ---- solvers -------------------------------------------------------------------------

py::tuple lsq_solve(const py::object &A, const py::object &B, const py::object &C, const py::object &D)
{
    Arr a = Arr::ensure(A), b = Arr::ensure(B);
    if (!a || a.ndim() != 2) shape_error("lsq_solve: A must have shape (rows, cols)");
    size_t rows = (size_t)a.shape(0), cols = (size_t)a.shape(1);
    bool vec = b && b.ndim() == 1;
    if (!b || (b.ndim() != 1 && b.ndim() != 2) || (size_t)b.shape(0) != rows)
        shape_error("lsq_solve: B must have shape (" + std::to_string(rows) + ",) or (" + std::to_string(rows) +
                    ", rhs), got " + (b ? shape_str(b) : std::string("a non-array")));
    size_t rhs = vec ? 1 : (size_t)b.shape(1);
    Arr c, d;
    size_t p = 0;
    if (!C.is_none()) {
        c = Arr::ensure(C);
        d = Arr::ensure(D);
        if (!c || c.ndim() != 2 || (size_t)c.shape(1) != cols)
            shape_error("lsq_solve: C must have shape (constraints, " + std::to_string(cols) + ")");
        p = (size_t)c.shape(0);
        if (!d || (size_t)d.shape(0) != p || (vec ? d.ndim() != 1 : (d.ndim() != 2 || (size_t)d.shape(1) != rhs)))
            shape_error("lsq_solve: D must have shape (" + std::to_string(p) + (vec ? ",)" : ", " + std::to_string(rhs) + ")"));
    }
    Arr x = vec ? new_array({(py::ssize_t)cols}) : new_array({(py::ssize_t)cols, (py::ssize_t)rhs});
    kerf_report rep = KERF_REPORT_INIT;
    const double *ap = a.data(), *bp = b.data(), *cp = p ? c.data() : nullptr, *dp = p ? d.data() : nullptr;
    double *xp = x.mutable_data();
    run_released(rep, [&] { return kerf_lsq_solve(rows, cols, ap, rhs, bp, p, cp, dp, nullptr, xp, &rep); });
    return py::make_tuple(x, rep.residual);
}

Arr bernstein_roots(const py::object &coeffs, double tol)
{
    Arr c = Arr::ensure(coeffs);
    if (!c || c.ndim() != 1 || c.shape(0) < 1)
        shape_error("bernstein_roots: coeffs must have shape (degree + 1,)");
    size_t n = (size_t)c.shape(0) - 1;
    std::vector<double> roots(n + 1);
    size_t count = 0;
    kerf_report rep = KERF_REPORT_INIT;
    const double *cp = c.data();
    run_released(rep, [&] { return kerf_bernstein_roots(n, cp, tol, roots.data(), roots.size(), &count, &rep); });
    Arr out = new_array({(py::ssize_t)count});
    std::memcpy(out.mutable_data(), roots.data(), count * sizeof(double));
    return out;
}

// Python callbacks: the GIL stays held (the kernel calls back into Python).
// A failing callback leaves its Python error set and returns nonzero, which
// makes the kernel stop at once; the binding then re-raises that error.
struct PyCallback {
    py::object fn;
    size_t n = 1;
    bool failed = false;
};

// Runs body, turning a Python or C++ exception into that protocol.
template <class Body> int guarded(PyCallback *cb, Body &&body)
{
    try {
        body();
        return 0;
    } catch (py::error_already_set &e) {
        cb->failed = true;
        e.restore();
        return 1;
    } catch (std::exception &e) {
        cb->failed = true;
        PyErr_SetString(PyExc_ValueError, e.what());
        return 1;
    }
}

int newton1_cb(void *ctx, double x, double *f, double *df)
{
    PyCallback *cb = static_cast<PyCallback *>(ctx);
    return guarded(cb, [&] {
        py::tuple r = cb->fn(x).cast<py::tuple>();
        if (r.size() != 2) throw py::value_error("the function must return (f, df)");
        *f = r[0].cast<double>();
        *df = r[1].cast<double>();
    });
}

py::tuple newton_solve1(const py::object &fn, double lo, double hi, double x0, double xtol, double ftol,
                        uint32_t max_iterations)
{
    PyCallback cb;
    cb.fn = fn;
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    o.xtol = xtol;
    o.ftol = ftol;
    o.max_iterations = max_iterations;
    kerf_report rep = KERF_REPORT_INIT;
    double x = 0;
    kerf_status st = kerf_newton_solve1(newton1_cb, &cb, lo, hi, x0, &o, &x, &rep);
    if (cb.failed) throw py::error_already_set();
    check(st, rep);
    return py::make_tuple(x, (int64_t)rep.iterations, rep.residual);
}

int newton_cb(void *ctx, const double *x, double *f, double *jac)
{
    PyCallback *cb = static_cast<PyCallback *>(ctx);
    return guarded(cb, [&] {
        Arr xa = new_array({(py::ssize_t)cb->n});
        std::memcpy(xa.mutable_data(), x, cb->n * sizeof(double));
        py::tuple r = cb->fn(xa).cast<py::tuple>();
        if (r.size() != 2) throw py::value_error("the function must return (F, J)");
        Arr fa = Arr::ensure(r[0]), ja = Arr::ensure(r[1]);
        if (!fa || fa.size() != (py::ssize_t)cb->n)
            throw py::value_error("F must have shape (" + std::to_string(cb->n) + ",)");
        if (!ja || ja.size() != (py::ssize_t)(cb->n * cb->n))
            throw py::value_error("J must have shape (" + std::to_string(cb->n) + ", " + std::to_string(cb->n) + ")");
        std::memcpy(f, fa.data(), cb->n * sizeof(double));
        if (jac) std::memcpy(jac, ja.data(), cb->n * cb->n * sizeof(double));
    });
}

py::tuple newton_solve(const py::object &fn, const py::object &x0, const py::object &lo, const py::object &hi,
                       double xtol, double ftol, uint32_t max_iterations)
{
    Arr x0a = Arr::ensure(x0);
    if (!x0a || x0a.ndim() != 1 || x0a.shape(0) < 1 || x0a.shape(0) > KERF_NEWTON_MAX_DIM)
        shape_error("newton_solve: x0 must have shape (n,) with n in 1.." + std::to_string(KERF_NEWTON_MAX_DIM));
    size_t n = (size_t)x0a.shape(0);
    Arr loa, hia;
    if (!lo.is_none()) {
        loa = Arr::ensure(lo);
        if (!loa || loa.ndim() != 1 || (size_t)loa.shape(0) != n) shape_error("newton_solve: lo must have shape (n,)");
    }
    if (!hi.is_none()) {
        hia = Arr::ensure(hi);
        if (!hia || hia.ndim() != 1 || (size_t)hia.shape(0) != n) shape_error("newton_solve: hi must have shape (n,)");
    }
    PyCallback cb;
    cb.fn = fn;
    cb.n = n;
    kerf_newton_options o = KERF_NEWTON_OPTIONS_INIT;
    o.xtol = xtol;
    o.ftol = ftol;
    o.max_iterations = max_iterations;
    kerf_report rep = KERF_REPORT_INIT;
    Arr x = new_array({(py::ssize_t)n});
    kerf_status st = kerf_newton_solve(n, newton_cb, &cb, lo.is_none() ? nullptr : loa.data(),
                                       hi.is_none() ? nullptr : hia.data(), x0a.data(), &o, x.mutable_data(), &rep);
    if (cb.failed) throw py::error_already_set();
    check(st, rep);
    return py::make_tuple(x, (int64_t)rep.iterations, rep.residual);
}

} // namespace

PYBIND11_MODULE(_kerf, m)
{
    m.doc() = "Low-level bindings of libkerf's C ABI. Use the kerf package's classes instead.";
    g_errors = py::module_::import("kerf._errors").release();

    m.def("version", &kerf_version, "The library's version string.");
    m.def("abi_version", &kerf_abi_version, "The ABI major version (the SONAME number).");
    m.def("status_str", &kerf_status_str, py::arg("status"), "Name and meaning of a status code.");
    m.attr("MAX_DEGREE") = KERF_MAX_DEGREE;
    m.attr("MAX_DIM") = KERF_MAX_DIM;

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
    m.def("bernstein_basis", &bernstein_basis, py::arg("degree"), py::arg("t"), "B_i^n(t), i = 0..n.");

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
    m.def("patch_offset_mesh", &patch_offset_mesh, py::arg("points"), py::arg("weights"), py::arg("d"), py::arg("tol"),
          py::arg("path") = "", py::arg("trim") = true, py::arg("grid") = 0,
          "Triangulate the exact offset within a chordal tol (self-intersected regions cut away unless trim=False); "
          "with a path, also write it through OpenMesh.");
    m.def("mesh_write", &mesh_write, py::arg("vertices"), py::arg("normals"), py::arg("k_max"), py::arg("k_min"),
          py::arg("triangles"), py::arg("path"),
          "Write mesh arrays through the OpenMesh exporter: (vertices, triangles) written; DegenerateError, "
          "nothing written, for a mesh that is not manifold.");
    m.def("have_mesh_exporter", &have_mesh_exporter, "Whether the OpenMesh exporter was built in.");
    m.def("patch_self_intersect", &patch_self_intersect, py::arg("points"), py::arg("weights"), py::arg("d"),
          py::arg("step") = 0.0,
          "Self-intersection curves of the offset at d: [{closed, st, uv, points}, ...] (both pre-images, space).");
    m.def("bsurface_offset_approx", &bsurface_offset_approx, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"), py::arg("d"), py::arg("tol"),
          py::arg("max_level") = 6, py::arg("samples") = 8,
          "Least-squares bicubic approximation of a B-spline surface's offset: (points, knots_u, knots_v, error).");
    m.def("bsurface_offset_mesh", &bsurface_offset_mesh, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"), py::arg("d"), py::arg("tol"),
          py::arg("path") = "", py::arg("trim") = true, py::arg("grid") = 0,
          "Triangulate a B-spline surface's offset: every patch on one grid, welded, cut against the whole surface; "
          "with a path, also write it through OpenMesh.");
    m.def("bsurface_to_patches", &bsurface_to_patches, py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
          py::arg("weights"), py::arg("knots_u"), py::arg("knots_v"),
          "B-spline surface to Bezier patches: (points (nu, nv, p+1, q+1, dim), weights or None, spans_u, spans_v).");
    m.def("region_offset", &region_offset, py::arg("curves"), py::arg("d"), py::arg("tol"), py::arg("join") = 0,
          py::arg("miter_limit") = 4.0, py::arg("method") = "auto", py::arg("close_tol") = 1e-9,
          py::arg("outline") = false, py::arg("cap") = 0, py::arg("fillet") = 0.0, py::arg("fills") = py::none(),
          "Trimmed offset of a region of chains [(segments, closed, params), ...] (filled by fills "
          "[(path, rule), ...] when given): its loops [(segments, closed), ...].");
    m.def("region_fill", &region_fill, py::arg("curves"), py::arg("fills"), py::arg("close_tol") = 1e-9,
          "Boundary of the set chains [(segments, closed, params), ...] fill by fills [(path, rule), ...]: "
          "its loops [(segments, closed), ...].");
    m.def("curve_self_intersect", &curve_self_intersect, py::arg("segments"), py::arg("closed"), py::arg("params"),
          py::arg("tol") = 1e-9, "Self-intersections [(s, t, x, y, tangential), ...].");
    m.def("offset_methods", &offset_methods, "Names of the offset methods, by their C enum value.");

    m.def("lsq_solve", &lsq_solve, py::arg("A"), py::arg("B"), py::arg("C") = py::none(), py::arg("D") = py::none(),
          "min ||A X - B|| subject to C X = D by Householder QR: (X, residual).");
    m.def("bernstein_roots", &bernstein_roots, py::arg("coeffs"), py::arg("tol") = 1e-14,
          "Distinct real roots in [0, 1] of sum c_i B_i^n(t), ascending.");
    m.def("newton_solve1", &newton_solve1, py::arg("f"), py::arg("lo"), py::arg("hi"), py::arg("x0"),
          py::arg("xtol") = 1e-13, py::arg("ftol") = 0.0, py::arg("max_iterations") = 100,
          "Solve f(x) = 0 on [lo, hi]; f(x) returns (f, df). Returns (x, iterations, |f(x)|).");
    m.def("newton_solve", &newton_solve, py::arg("f"), py::arg("x0"), py::arg("lo") = py::none(),
          py::arg("hi") = py::none(), py::arg("xtol") = 1e-13, py::arg("ftol") = 0.0,
          py::arg("max_iterations") = 100,
          "Solve F(x) = 0; f(x) returns (F, J). Returns (x, iterations, max|F(x)|).");
}
