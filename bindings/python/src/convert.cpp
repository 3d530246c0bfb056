// convert.cpp - the conversions of convert.hpp.
#include "convert.hpp"

#include <cstring>
#include <memory>

namespace kerfpy {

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

Arr query_in(const py::object &q, size_t dim, const char *what)
{
    Arr a = Arr::ensure(q);
    if (!a || a.ndim() != 1 || (size_t)a.shape(0) != dim)
        shape_error(std::string(what) + ": query must have shape (" + std::to_string(dim) + ",), got " +
                    (a ? shape_str(a) : std::string("a non-array")));
    return a;
}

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

} // namespace kerfpy
