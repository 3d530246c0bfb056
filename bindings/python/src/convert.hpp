// convert.hpp - what every area of the _kerf extension shares: kernel statuses
// raised as kerf._errors exceptions and warnings (the GIL released around each
// kernel call), and numpy arrays checked, with messages naming the expected
// shape, and viewed as the C ABI's structs (segments, B-splines, chains,
// patches, B-spline surfaces).  The areas (curves.cpp, offsets.cpp,
// regions.cpp, surfaces.cpp, mesh.cpp, solvers.cpp) each add their functions
// to the module (bind_*); module.cpp calls them.
#ifndef KERF_PY_CONVERT_HPP
#define KERF_PY_CONVERT_HPP

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <kerf/kerf.h>

#include <string>
#include <vector>

namespace py = pybind11;

using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace kerfpy {

extern py::handle g_errors; // the kerf._errors module, kept alive for the process

py::handle error_class(kerf_status st);

py::handle warning_class(kerf_status st);

std::string message_of(kerf_status st, const kerf_report &rep);

// Raise for errors, warn for warnings, nothing for KERF_OK.  Call with the GIL.
void check(kerf_status st, const kerf_report &rep);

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

[[noreturn]] void shape_error(const std::string &msg);

std::string shape_str(const py::array &a);

struct Points {
    Arr pts;
    Arr w; // size 0 when integral
    bool rational = false;
    size_t count = 0, dim = 0;
};

Points points_in(const py::object &points, const py::object &weights, const char *what);

kerf_bezier bezier_view(const Points &p);

struct Spline {
    Points p;
    Arr knots;
    kerf_bspline view;
};

Spline spline_in(size_t degree, const py::object &points, const py::object &weights,
                 const py::object &knots, bool periodic);

Arr new_array(std::vector<py::ssize_t> shape);

py::object weights_or_none(const Arr &w, bool rational);

py::dict frame_dict(const kerf_frame &f, size_t dim);

Arr query_in(const py::object &q, size_t dim, const char *what);

struct CurveHandle {
    kerf_curve *c = nullptr;
    ~CurveHandle() { kerf_curve_free(c); }
};

py::list curve_segments(const kerf_curve *c);

// Build a kerf_curve from [(points, weights), ...], closed, params (or None).
void make_curve(const py::list &segments, bool closed, const py::object &params, CurveHandle &h,
                const char *what);

int32_t method_of(const std::string &name);

struct PatchIn {
    Arr pts, w;
    kerf_patch view;
};

// points (p+1, q+1, dim), weights (p+1, q+1) or None
PatchIn patch_in(const py::object &points, const py::object &weights, const char *what);

Arr vec3(const double *x);

// A B-spline surface's arrays checked and viewed (the arrays held while the view is used).
struct BSurfIn {
    Arr P, W, KU, KV;
    kerf_bspline_surface view;
};

BSurfIn bsurf_in(size_t pu, size_t pv, const py::object &points, const py::object &weights, const py::object &knots_u,
                 const py::object &knots_v, const char *fn);

// The areas' functions added to the module.
void bind_curves(py::module_ &m);
void bind_offsets(py::module_ &m);
void bind_regions(py::module_ &m);
void bind_surfaces(py::module_ &m);
void bind_mesh(py::module_ &m);
void bind_solvers(py::module_ &m);

} // namespace kerfpy

#endif
