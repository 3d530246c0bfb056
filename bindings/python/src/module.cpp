// _kerf: pybind11 bindings over libkerf's public C ABI (kerf/kerf.h only).
//
// Conventions: inputs are C-contiguous float64 numpy arrays (other dtypes are
// converted), shapes are checked here with messages that name the expected
// shape; outputs are numpy arrays allocated here and filled by the C call;
// the GIL is released around each kernel call (never around a Python
// callback); negative statuses raise the exception classes of kerf._errors,
// positive ones issue the matching warnings.  The Pythonic classes live in
// the pure-Python package (kerf/curves.py) on top of these functions.
//
// The areas live in curves.cpp, offsets.cpp, regions.cpp, surfaces.cpp, mesh.cpp
// and solvers.cpp, each adding its functions (bind_*); convert.hpp is the one
// conversion of arrays and statuses they share.
#include "convert.hpp"

PYBIND11_MODULE(_kerf, m)
{
    m.doc() = "Low-level bindings of libkerf's C ABI. Use the kerf package's classes instead.";
    kerfpy::g_errors = py::module_::import("kerf._errors").release();

    m.def("version", &kerf_version, "The library's version string.");
    m.def("abi_version", &kerf_abi_version, "The ABI major version (the SONAME number).");
    m.def("status_str", &kerf_status_str, py::arg("status"), "Name and meaning of a status code.");
    m.attr("MAX_DEGREE") = KERF_MAX_DEGREE;
    m.attr("MAX_DIM") = KERF_MAX_DIM;

    kerfpy::bind_curves(m);
    kerfpy::bind_offsets(m);
    kerfpy::bind_regions(m);
    kerfpy::bind_surfaces(m);
    kerfpy::bind_mesh(m);
    kerfpy::bind_solvers(m);
}
