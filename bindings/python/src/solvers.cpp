// solvers.cpp - the _kerf functions of the numerical kernels: the Bernstein basis
// and roots, constrained least squares, Newton in one and n unknowns (with
// Python callbacks).
#include "convert.hpp"

#include <cmath>
#include <cstring>
#include <vector>

using namespace kerfpy;

namespace {

Arr bernstein_basis(size_t degree, double t)
{
    kerf_report rep = KERF_REPORT_INIT;
    if (degree > KERF_MAX_DEGREE) shape_error("bernstein_basis: degree exceeds " + std::to_string(KERF_MAX_DEGREE));
    Arr out = new_array({(py::ssize_t)degree + 1});
    kerf_status st = kerf_bernstein_basis(degree, t, out.mutable_data(), &rep);
    check(st, rep);
    return out;
}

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

void kerfpy::bind_solvers(py::module_ &m)
{
    m.def("bernstein_basis", &bernstein_basis, py::arg("degree"), py::arg("t"), "B_i^n(t), i = 0..n.");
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
