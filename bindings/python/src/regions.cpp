// regions.cpp - the _kerf functions of regions: the trimmed offset of a set of chains
// (kerf_region_offset) and the set they fill by SVG's rules.
#include "convert.hpp"

#include <memory>
#include <string>
#include <vector>

using namespace kerfpy;

namespace {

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

} // namespace

void kerfpy::bind_regions(py::module_ &m)
{
    m.def("region_offset", &region_offset, py::arg("curves"), py::arg("d"), py::arg("tol"), py::arg("join") = 0,
          py::arg("miter_limit") = 4.0, py::arg("method") = "auto", py::arg("close_tol") = 1e-9,
          py::arg("outline") = false, py::arg("cap") = 0, py::arg("fillet") = 0.0, py::arg("fills") = py::none(),
          "Trimmed offset of a region of chains [(segments, closed, params), ...] (filled by fills "
          "[(path, rule), ...] when given): its loops [(segments, closed), ...].");
    m.def("region_fill", &region_fill, py::arg("curves"), py::arg("fills"), py::arg("close_tol") = 1e-9,
          "Boundary of the set chains [(segments, closed, params), ...] fill by fills [(path, rule), ...]: "
          "its loops [(segments, closed), ...].");
}
