"""The ``kerf`` command-line tool.

    kerf demo [-o kerf-demo.svg]          the built-in example, as a picture
    kerf info FILE                        summarise the geometry (JSON, SVG, DXF)
    kerf eval FILE.json -t T [T ...]      points (and derivatives) at parameters
    kerf split FILE.json -t T -o OUT.json split a curve at a parameter
    kerf offset FILE -d D [--tol T] [--method M] [--raw] [--open O] [--join J] [--fillet R] [--fill F]
                [--close-tol LEN] [--layers L] [--allow-partial] -o OUT
                                          offset a drawing at signed distance D, trimmed: closed chains
                                          the region, open ones outlined for D > 0 (kerf offset --help);
                                          FILE .json/.svg/.dxf, OUT .json/.svg/.dxf/.gcode (G-code
                                          options: kerf offset --help)
    kerf cusps FILE -d D                  cusps and self-intersections of the offset
    kerf surface-offset IN.json -d D [--tol T] -o OUT.obj|.ply|.off|.stl|.json
                                          offset a surface: a mesh, or the approximating NURBS
    kerf plot FILE [-d D] [-c plotter.cfg] [--origin O] [--place X,Y] [--dry-run] [--backend sim|gpiod] [--preview P.svg]
                                          offset (when -d is given) and draw on a pen plotter
                                          through kerf-plot (docs/plotter.md)

Parameters are those of the curve: a B-spline's knot domain, or [0, n] for a
chain of n segments (segment i on [i, i+1]).  Exit status: 0 success, 1 an
incomplete offset (closed input left open pieces; nothing is written) or a
kernel error, 2 bad usage or a bad file (the message names the file and the
element), 3 an offset was written but missed its tolerance somewhere (the
achieved error is printed).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import warnings

import numpy as np

from . import io as kio
from ._errors import DegenerateError, KerfError, KerfWarning
from .cli_common import _as_curve, _fmt, _nonneg, _pick, _point, _positive, _ratio, _rpm, _signed, _vec, say_warnings
from .cli_offset import cmd_offset
from .curves import OFFSET_METHODS, BSpline, Bezier, Curve


def _info_layers(dr):
    counts = getattr(dr, "layer_counts", None)
    if counts:
        print(f"  layers: {len(counts)}")
        for name, n in counts.items():
            k = sum(1 for lay in dr.layers if lay == name)
            print(f"    {name}: {n} entit{'ies' if n != 1 else 'y'}, {k} chain{'s' if k != 1 else ''}")
    elif any(lay is not None for lay in dr.layers):
        names = list(dict.fromkeys(lay for lay in dr.layers if lay is not None))
        print(f"  layers: {len(names)}")
        for name in names:
            k = sum(1 for lay in dr.layers if lay == name)
            print(f"    {name}: {k} chain{'s' if k != 1 else ''}")


def _info_ends(dr):
    from .drawing import dangling_ends

    ends = dangling_ends(dr.chains)
    print(f"  dangling ends: {len(ends)}" + (" (open chains' ends; --close-tol joins those within it)"
                                            if ends else ""))
    for chain, which, p, gap, other in ends:
        where = f"    chain {chain} ({dr.labels[chain]}) {'start' if which == 0 else 'end'} at {_vec(p)}"
        if gap is None:
            print(where + ": no other end")
        else:
            print(where + f": {_fmt(gap)} from the nearest other end (chain {other})")


def cmd_info(args):
    from .drawing import read_drawing

    if os.path.splitext(args.file)[1].lower() == ".json":
        items = kio.load(args.file)
        if any(hasattr(c, "patches") for c in items):
            for i, s in enumerate(items):
                print(f"{args.file}: [{i}] {s!r}")
            return 0
    layers = [n for n in args.layers.split(",") if n] if args.layers else None
    dr = read_drawing(args.file, close_tol=args.close_tol, layers=layers)
    curves = dr.chains
    print(f"{args.file}: {len(curves)} curve{'s' if len(curves) != 1 else ''}")
    msg = dr.skipped_message()
    if msg:
        print(f"  ** warning: {msg} **")
    for note in getattr(dr, "notes", []):
        print(f"  ** warning: {note} **")
    size = dr.size()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", KerfWarning)
        for i, chain in enumerate(curves):
            degrees = sorted({s.degree for s in chain.segments})
            lo, hi = chain.bbox()
            print(f"  [{i}] {dr.labels[i]}: {chain!r}")
            print(f"      segments {len(chain)}, degree {'/'.join(map(str, degrees))}, "
                  f"{'closed' if chain.closed else 'open'}, {'rational' if chain.rational else 'integral'}, "
                  f"dim {chain.dim}")
            print(f"      bbox {_vec(lo)} .. {_vec(hi)}")
            print(f"      length {_fmt(chain.length(tol=1e-9 * size))}")
            if chain.dim == 2:
                r = chain.curvature_range()
                print(f"      curvature {_fmt(r['k_min'])} .. {_fmt(r['k_max'])}")
                if chain.closed:
                    ccw = chain.area > 0
                    lo_d, hi_d = (r["d_neg"], r["d_pos"]) if ccw else (-r["d_pos"], -r["d_neg"])
                    print(f"      cusp-free offsets for {_fmt(lo_d)} < d < {_fmt(hi_d)} as an outer boundary "
                          f"(kerf offset's sign: d > 0 grows; drawn {'counter-' if ccw else ''}clockwise)")
                else:
                    print(f"      cusp-free offsets for {_fmt(r['d_neg'])} < d < {_fmt(r['d_pos'])} "
                          "(d > 0: right of travel)")
    say_warnings(caught)
    _info_layers(dr)
    _info_ends(dr)
    return 0


def _run_forwarding_signals(cmd):
    """Run kerf-plot, passing SIGINT and SIGTERM on to it and waiting for its
    safe stop (pen up, motors off, exit 3): subprocess.call killed it hard
    on Ctrl-C (the trace ended with the pen down and the motors on), and
    SIGTERM ended this process alone (the plot kept running)."""
    import signal
    import subprocess

    procs, pending = [], []

    def forward(sig, _frame):
        if not procs:
            pending.append(sig)  # (before the child exists: passed on once it does)
            return
        try:
            procs[0].send_signal(sig)
        except ProcessLookupError:
            pass

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        procs.append(subprocess.Popen(cmd))
        for sig in pending:
            procs[0].send_signal(sig)
        return procs[0].wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _kerf_plot_binary():
    """kerf-plot: $KERF_PLOT, next to this Python (a venv's bin), or on PATH."""
    import shutil

    env = os.environ.get("KERF_PLOT")
    if env:
        return env
    here = os.path.join(os.path.dirname(sys.executable), "kerf-plot")
    if os.access(here, os.X_OK):
        return here
    found = shutil.which("kerf-plot")
    if not found:
        raise kio.FormatError("kerf-plot not found (pip install . builds it; or set KERF_PLOT)")
    return found


def cmd_plot(args):
    import tempfile

    from .drawing import offset_drawing

    ext = os.path.splitext(args.file)[1].lower()
    tmpdir = None
    place_args = []
    try:
        if ext in (".gcode", ".nc", ".ngc"):
            # G-code is in machine coordinates already: kerf-plot places it
            # only when asked, lower-left at one distance from the origin
            src = args.file
            if args.d is not None:
                raise kio.FormatError(f"{args.file}: G-code is a toolpath; -d offsets drawings (.svg, .dxf, .json)")
            if (args.origin or "as-drawn") != "as-drawn" or args.place is not None:
                if (args.origin or "lower-left") != "lower-left" or args.place is None or \
                        args.place[0] != args.place[1] or args.place[0] < 0:
                    raise kio.FormatError("G-code input is placed by kerf-plot: --origin lower-left "
                                          "--place D (one distance >= 0) only")
                place_args = ["--place", repr(float(args.place[0]))]
        else:
            from .drawing import read_drawing

            dr = read_drawing(args.file)
            chains = dr.chains
            if args.d is not None and args.d != 0.0:
                # the rules of kerf offset: the closed chains' region, open
                # chains outlined for d > 0 and left out for d < 0
                results = offset_drawing(chains, args.d, tol=args.tol, join=args.join, labels=dr.labels)
                print(f"  offset by d = {_fmt(args.d)}: {len(results)} paths")
            else:
                results = chains
            if not results:
                raise kio.FormatError(f"{args.file}: nothing to plot (the offset vanishes)")
            from .placement import moved, shift_for

            origin, place = args.origin or "lower-left", args.place or (0.0, 0.0)
            shift = shift_for(results, origin, place)
            results = moved(results, shift)
            if shift != (0.0, 0.0):
                print(f"  placed: {origin} at ({_fmt(place[0])}, {_fmt(place[1])}), moved by "
                      f"({_fmt(shift[0])}, {_fmt(shift[1])})")
            tmpdir = tempfile.mkdtemp(prefix="kerf-plot-")
            src = os.path.join(tmpdir, "paths.json")
            kio.save_any(src, results)
        cmd = [_kerf_plot_binary()]
        if args.config:
            cmd += ["-c", args.config]
        for kv in args.set or []:
            cmd += ["--set", kv]
        for flag, value in (("--backend", args.backend), ("--preview", args.preview),
                            ("--trace", args.trace), ("--plan", args.plan)):
            if value:
                cmd += [flag, value]
        cmd += place_args
        if args.dry_run:
            cmd.append("--dry-run")
        if args.quiet:
            cmd.append("-q")
        cmd += ["plot", src]
        sys.stdout.flush()
        return _run_forwarding_signals(cmd)
    finally:
        if tmpdir:
            import shutil

            shutil.rmtree(tmpdir, ignore_errors=True)


def cmd_cusps(args):
    curves = kio.load_any(args.file)
    for i, c in enumerate(curves):
        chain = _as_curve(c)
        params, kinds = chain.cusps(args.d, kinds=True)
        print(f"[{i}] offset at d = {_fmt(args.d)}: {len(params)} cusp{'s' if len(params) != 1 else ''}")
        for t, k in zip(params, kinds):
            f = chain.frame(float(t))
            p = f["point"] + args.d * f["normal"]
            print(f"    t = {_fmt(t)} ({k}) at {_vec(p)}")
        raw = chain.offset(args.d, tol=args.tol).curve
        xs = raw.self_intersections(tol=args.tol * 1e-2)
        print(f"    raw offset self-intersections: {len(xs)}")
        for s, t, p, tg in xs:
            print(f"    t = {_fmt(s)} and {_fmt(t)} at {_vec(p)}{' (tangential)' if tg else ''}")
    return 0


def cmd_eval(args):
    curves = kio.load(args.file)
    c = _pick(curves, args.loop, args.file)
    rows = []
    for t in args.t:
        if isinstance(c, BSpline):
            d = c.deriv(t, args.deriv)
        else:
            i, u = c.locate(t)
            d = c.segments[i].deriv(u, args.deriv)
            a, b = c.params[i], c.params[i + 1]
            d = d / (b - a) ** np.arange(args.deriv + 1)[:, None]
        rows.append((t, d))
    if args.json:
        print(json.dumps([{"t": t, "derivatives": d.tolist()} for t, d in rows]))
    else:
        for t, d in rows:
            print(f"t = {_fmt(t)}: point {_vec(d[0])}" +
                  "".join(f", d{k} {_vec(d[k])}" for k in range(1, len(d))))
    return 0


def cmd_split(args):
    curves = kio.load(args.file)
    c = _as_curve(_pick(curves, args.loop, args.file))
    before, after = c.split(args.t)
    parts = [p for p in (before, after) if p is not None]
    kio.dump(parts, args.output)
    print(f"split {args.file} at t = {_fmt(args.t)}: "
          f"{' + '.join(str(len(p)) for p in parts)} segments -> {args.output}")
    return 0


def cmd_surface_offset(args):
    from .surfaces import Surface

    items = kio.load(args.file)
    if len(items) != 1 or not isinstance(items[0], Surface):
        raise kio.FormatError(f"{args.file}: expected one surface ({{\"surface\": ...}})")
    s = items[0]
    ext = os.path.splitext(args.output)[1].lower()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", KerfWarning)
        status = _surface_offset(args, s, ext)
    # (exit 3: written, but the tolerance was missed, as for kerf offset)
    return 3 if say_warnings(caught) and status == 0 else status


def _surface_offset(args, s, ext):
    from .surfaces import export_mesh, offset_surface

    try:
        r = s.curvature_range()
        print(f"{args.file}: {s!r}; cusp-free offsets for {_fmt(r['d_neg'])} < d < {_fmt(r['d_pos'])}")
        if ext == ".json":
            approx, err = offset_surface(s, args.d, args.tol, method=args.method)
            kio.dump([approx], args.output)
            print(f"  offset surface ({args.method}): net {approx.points.shape[0]} x {approx.points.shape[1]}, "
                  f"error {err:.3g} (tol {args.tol:g}) -> {args.output}")
        elif ext in (".obj", ".ply", ".off", ".stl"):
            try:
                m = export_mesh(s, args.d, args.tol, args.output)
            except DegenerateError as e:
                # a mesh that is not manifold is the kernel's fault, not the
                # input's: exit 1 (the exporter wrote nothing)
                raise KerfError(e.message, e.status, e.argument, e.index) from None
            nv, nt = m["written"]
            print(f"  mesh: {nv} vertices, {nt} triangles written, chordal error "
                  f"{m['error']:.3g} (tol {args.tol:g}) -> {args.output}")
        else:
            raise kio.FormatError(f"{args.output}: unknown output format {ext!r} (.json, .obj, .ply, .off, .stl)")
    except ValueError as e:
        if isinstance(e, (kio.FormatError, KerfError)):
            raise
        raise kio.FormatError(f"{args.file}: {e}") from None
    return 0


def demo_geometry():
    """The built-in example: a closed periodic cubic B-spline (a cam-like
    profile) and a rational quadratic arc."""
    ang = np.linspace(0.0, 2.0 * np.pi, 9)[:-1]
    rad = np.array([40.0, 28.0, 36.0, 18.0, 40.0, 30.0, 34.0, 22.0])
    pts = np.c_[rad * np.cos(ang), rad * np.sin(ang)]
    profile = BSpline(3, np.arange(9.0), pts, periodic=True)
    h = np.pi / 4
    arc = Bezier([[70.0, 0.0], [70.0, 30.0 * np.tan(h)], [70.0 - 30.0 + 30.0 * np.cos(2 * h),
                                                          30.0 * np.sin(2 * h)]],
                 [1.0, np.cos(h), 1.0])
    return profile, arc


def cmd_demo(args):
    from .svg import Picture

    profile, arc = demo_geometry()
    chain = profile.to_curve()
    tol = args.tol
    pic = Picture()
    pic.polyline(np.vstack([profile.points, profile.points[:1]]),
                 "fill:none;stroke:#bbb;stroke-width:0.25;stroke-dasharray:1.5,1")
    pic.curve(chain, "fill:none;stroke:#222;stroke-width:0.6")
    r = chain.curvature_range()
    print("kerf demo: offsets of a closed periodic cubic B-spline (a cam profile, 8 control points)")
    print(f"  progenitor: {len(chain)} cubic segments, length {_fmt(chain.length())} mm, "
          f"curvature {_fmt(r['k_min'])} .. {_fmt(r['k_max'])} 1/mm")
    print(f"  cusp-free offsets for {_fmt(r['d_neg'])} < d < {_fmt(r['d_pos'])} mm")
    colours = {3.0: "#1f77b4", -3.0: "#d62728", 8.0: "#2ca02c"}
    for d, colour in colours.items():
        res = chain.offset(d, tol=tol)
        check = chain.offset_error(d, res.curve)
        pic.curve(res.curve, f"fill:none;stroke:{colour};stroke-width:0.5")
        for s in res.curve.segments:
            pic.dot(s.points[0], 0.45, f"fill:{colour}")
        print(f"  d = {d:+g} mm: {len(res.curve)} segments, {res.curve.control_points} control points, "
              f"achieved error {res.error:.2g} mm (tol {tol:g}), independent check {check:.2g} mm")
    # the arc: its offset is exact
    pic.segment(arc, "fill:none;stroke:#222;stroke-width:0.6")
    ares = kerf_offset_arc = Curve([arc]).offset(5.0, tol=tol)
    pic.curve(kerf_offset_arc.curve, "fill:none;stroke:#9467bd;stroke-width:0.5")
    print(f"  rational arc (radius 30 mm) offset by 5 mm: {len(ares.curve)} segment, radius "
          f"{_fmt(1 / ares.curve.segments[0].frame(0.5)['curvature'])} mm, error {ares.error:.2g} mm")
    lo, hi = chain.bbox()
    pic.text((lo[0] - 8, hi[1] + 12), f"offsets at +3 (blue), -3 (red), +8 (green) mm, tol {tol:g} mm", 3)
    pic.write(args.output, "kerf demo")
    print(f"  picture: {args.output}")
    return 0


EXIT_HELP = """exit status:
  0  complete: the output is written
  1  an incomplete offset (closed input left open pieces: the message names
     the chain and where the gap is) or a kernel failure: nothing is written
  2  bad usage, or an input file that cannot be read (the message names the
     file and the element): nothing is written
  3  the offset was written but missed its tolerance somewhere
"""

OFFSET_HELP = """Offset every chain of a drawing at signed distance d.

Closed chains, nested (a loop inside another is a hole; --fill for fill
rules), bound the region that is offset and trimmed.  For d > 0 open chains
become their outlines at distance d with round caps (--open, --cap), and the
region's offset and the outlines are one set, their union; for d < 0 open
chains are left out.  Chains whose ends lie within --close-tol are joined or
closed.  Text, images and other elements that are not geometry are listed in
one warning and not offset.

exit status:
  0  the offset is complete and written
  1  the offset is incomplete (closed input left open pieces; the message
     names the chain and where the gap is) or the kernel failed: nothing is
     written (--allow-partial writes what there is, with a warning)
  2  bad usage, or an input file that cannot be read (the message names the
     file and the element)
  3  the offset was written but missed its tolerance somewhere (the achieved
     error is printed)
"""


def build_parser():
    p = argparse.ArgumentParser(prog="kerf", description="kerf: offsets of curves and surfaces",
                                epilog=EXIT_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"kerf {__import__('kerf').__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="run the built-in example and write a picture")
    d.add_argument("-o", "--output", default="kerf-demo.svg")
    d.add_argument("--tol", type=_positive, default=1e-3, help="absolute tolerance (default 1e-3 mm)")
    d.set_defaults(func=cmd_demo)
    i = sub.add_parser("info", help="summarise the geometry of a JSON, SVG or DXF file: chains, layers, gaps")
    i.add_argument("file")
    i.add_argument("--layers", default=None, metavar="NAME,...", help="only these layers")
    i.add_argument("--close-tol", type=_nonneg, default=None, metavar="LEN",
                   help="join and close chains within LEN first (as kerf offset does)")
    i.set_defaults(func=cmd_info)
    e = sub.add_parser("eval", help="evaluate a curve at parameters")
    e.add_argument("file")
    e.add_argument("-t", type=float, nargs="+", required=True, help="parameters")
    e.add_argument("--deriv", type=int, default=0, help="also print derivatives up to this order")
    e.add_argument("--loop", type=int, default=0, help="which curve of a file with several")
    e.add_argument("--json", action="store_true", help="print JSON")
    e.set_defaults(func=cmd_eval)
    o = sub.add_parser("offset", help="offset a drawing at signed distance d (trimmed)",
                       description=OFFSET_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    o.add_argument("file", nargs="+",
                   help="the drawing: .json, .svg or .dxf; - for standard input. Several files or a folder: a "
                        "batch, each file offset alike into the folder -o names (--jobs processes)")
    o.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="a batch's processes (default: the machine's cores)")
    o.add_argument("-d", type=_signed, required=True,
                   help="signed distance: d > 0 grows closed shapes and outlines open chains, d < 0 shrinks "
                        "closed shapes (open chains are left out); with --raw or --open one-sided, the side "
                        "of an open chain is to the right of travel for d > 0")
    o.add_argument("--tol", type=_positive, default=1e-3, help="absolute tolerance (default 1e-3 mm)")
    o.add_argument("--method", default="auto", choices=list(OFFSET_METHODS))
    o.add_argument("--check", action="store_true", help="also run the independent error check (--raw)")
    o.add_argument("--trim", dest="raw", action="store_false", default=False,
                   help="trim loops and overlaps: the default")
    o.add_argument("--raw", "--no-trim", dest="raw", action="store_true",
                   help="write each chain's raw, untrimmed offset")
    o.add_argument("--open", default="outline", choices=["outline", "one-sided", "skip"],
                   help="open chains: outline (d > 0: the closed outline at distance d with --cap ends, joined "
                        "with the region's offset; d < 0: left out), one-sided (offset on the side of d, "
                        "trimmed), skip (left out). Default outline")
    o.add_argument("--join", default="round", choices=["round", "miter", "mitre", "bevel"], help="joins at corners")
    o.add_argument("--miter-limit", type=_ratio, default=4.0, metavar="L",
                   help="miter length / |d| beyond which a miter becomes a bevel (default 4)")
    o.add_argument("--fillet", type=_nonneg, default=0.0, metavar="R",
                   help="round the corners trimming leaves with arcs of radius R (default 0: sharp)")
    o.add_argument("--fill", default="nesting", choices=["nesting", "svg", "nonzero", "evenodd"],
                   help="how closed curves bound the region: by nesting (the default: a loop inside another "
                        "is a hole, as CAM tools read drawings), by the SVG file's own fill rules (svg: each "
                        "shape's fill-rule, the shapes painted together), or by one rule (nonzero, evenodd)")
    o.add_argument("--cap", default="round", choices=["butt", "round", "square"],
                   help="end caps of the outlines of open chains (default round)")
    o.add_argument("--close-tol", type=_nonneg, default=None, metavar="LEN",
                   help="join chains whose ends lie within LEN and close those that return to their start "
                        "within LEN (default 1e-6 of the drawing's size; kerf info lists the gaps)")
    o.add_argument("--layers", default=None, metavar="NAME,...",
                   help="offset only these layers (DXF layers, SVG top-level groups; kerf info lists them); "
                        "with --by-layer also their order")
    o.add_argument("--by-layer", action="store_true",
                   help="offset each layer as its own region (layers are operations: cut, engrave), kept as a "
                        "layer in SVG and DXF output and as a commented run of passes in G-code, cut in the "
                        "file's order or --layers' (default: all layers one region)")
    o.add_argument("--allow-partial", action="store_true",
                   help="write an incomplete offset (open pieces where closed input should give closed "
                        "loops) with a warning, instead of failing with exit status 1")
    o.add_argument("-o", "--output", required=True,
                   help="output file: .json, .svg, .dxf, or G-code (.gcode, .nc, .ngc); - for standard output "
                        "(with --format; kerf's report then goes to standard error)")
    o.add_argument("--format", default=None, choices=["json", "svg", "dxf", "gcode"],
                   help="the output's format, when its name gives none (-o -)")
    o.add_argument("--input-format", default=None, choices=["json", "svg", "dxf"],
                   help="the input's format, when its name gives none (default: by the content, for FILE -)")
    o.add_argument("--origin", default=None, choices=["as-drawn", "lower-left", "center"],
                   help="which point of the output's box goes to --place: the drawing's own origin, the "
                        "lower-left corner or the centre (default: lower-left for G-code, so the toolpath "
                        "lies in positive X/Y; as-drawn for the other formats)")
    o.add_argument("--place", type=_point, default=None, metavar="X,Y",
                   help="where --origin's point goes (lengths; default 0,0)")
    o.add_argument("--show-input", action="store_true", help="SVG: draw the input (black) underneath")
    o.add_argument("--show-raw", action="store_true", help="SVG: draw the raw untrimmed offset (dashed red)")
    o.add_argument("--show-cusps", action="store_true", help="SVG: mark the cusps of the raw offset (green)")
    g = o.add_argument_group("G-code (output .gcode, .nc, .ngc)")
    g.add_argument("--feed", type=_positive, default=600.0, help="cutting feed, length per minute (default 600: mm/min)")
    g.add_argument("--plunge-feed", type=_positive, default=200.0, help="plunge feed, length per minute (default 200: mm/min)")
    g.add_argument("--safe-z", type=_positive, default=5.0, help="travel height (default 5 mm)")
    g.add_argument("--depth", type=_positive, default=1.0, help="total cut depth (default 1 mm)")
    g.add_argument("--step-down", type=_positive, default=None, help="depth per pass (default: one pass)")
    g.add_argument("--direction", default="climb", choices=["climb", "conventional"])
    g.add_argument("--lead", type=_nonneg, default=0.0, metavar="R",
                   help="tangent arc lead-in/lead-out of radius R (default 0: none)")
    g.add_argument("--pocket", type=_positive, default=None, metavar="STEPOVER",
                   help="clear the pocket: |d| is the tool radius, rings every STEPOVER inwards")
    g.add_argument("--spindle", type=_rpm, default=None, metavar="RPM", help="emit M3 S<RPM> / M5")
    g.add_argument("--plotter", action="store_true", help="pen plotter: M3/M5 pen down/up instead of Z moves")
    o.set_defaults(func=cmd_offset, subparser=o, run_one=run_one)
    c = sub.add_parser("cusps", help="list the cusps and self-intersections of the offset at d")
    c.add_argument("file")
    c.add_argument("-d", type=_signed, required=True)
    c.add_argument("--tol", type=_positive, default=1e-6)
    c.set_defaults(func=cmd_cusps)
    so = sub.add_parser("surface-offset", help="offset a surface: a mesh (.obj/.ply/.off/.stl) or NURBS (.json)")
    so.add_argument("file")
    so.add_argument("-d", type=_signed, required=True, help="signed distance along n = S_u x S_v / |S_u x S_v|")
    so.add_argument("--tol", type=_positive, default=1e-3, help="tolerance: chordal for meshes, offset error for .json")
    so.add_argument("--method", default="lsq", choices=["lsq", "net"], help="approximation for .json output")
    so.add_argument("-o", "--output", required=True)
    so.set_defaults(func=cmd_surface_offset)
    pl = sub.add_parser("plot", help="draw a file (offset first with -d) on a pen plotter through kerf-plot")
    pl.add_argument("file", help=".svg, .dxf, .json or G-code (.gcode/.nc/.ngc)")
    pl.add_argument("-d", type=_signed, default=None, help="offset by this signed distance first")
    pl.add_argument("--tol", type=_positive, default=1e-3, help="offset tolerance (default 1e-3)")
    pl.add_argument("--join", default="round", choices=["round", "miter", "mitre", "bevel"])
    pl.add_argument("-c", "--config", help="kerf-plot machine configuration")
    pl.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a configuration key")
    pl.add_argument("--backend", choices=["gpiod", "sim"], help="default: gpiod when built")
    pl.add_argument("--origin", default=None, choices=["as-drawn", "lower-left", "center"],
                    help="which point of the drawing's box goes to --place (default lower-left, so the "
                         "drawing lies in the machine's positive X/Y; G-code input: as-drawn)")
    pl.add_argument("--place", type=_point, default=None, metavar="X,Y",
                    help="where --origin's point goes (lengths; one value for both; default 0,0)")
    pl.add_argument("--dry-run", action="store_true", help="plan only: time, pen lifts, distances")
    pl.add_argument("--preview", help="SVG of the planned moves")
    pl.add_argument("--trace", help="simulation: every edge with its time")
    pl.add_argument("--plan", help="one line per planned block")
    pl.add_argument("-q", "--quiet", action="store_true")
    pl.set_defaults(func=cmd_plot)
    s = sub.add_parser("split", help="split a curve at a parameter")
    s.add_argument("file")
    s.add_argument("-t", type=float, required=True)
    s.add_argument("--loop", type=int, default=0)
    s.add_argument("-o", "--output", required=True)
    s.set_defaults(func=cmd_split)
    return p


_NEGATIVE = re.compile(r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*(mm|cm|in|pt|px)?|-inf(inity)?|-nan", re.IGNORECASE)


def _negative_values(argv):
    """argv with a negative number that follows an option joined to it
    (-d -1e-1 -> -d=-1e-1, -d -3mm -> -d=-3mm): argparse takes only plain
    negative decimals for values, and read -1e-1 as an option."""
    out = []
    for tok in argv:
        prev = out[-1] if out else ""
        if _NEGATIVE.fullmatch(tok) and prev.startswith("-") and "=" not in prev and not _NEGATIVE.fullmatch(prev):
            out[-1] = f"{prev}={tok}"
        else:
            out.append(tok)
    return out


def _exit_status(e):
    """The exit status of an error (kerf --help): 2 bad usage or input that
    cannot be read, 1 an incomplete offset or a kernel failure."""
    # (kerf's bad-argument errors are ValueErrors; an incomplete offset,
    # ConvergenceError and KerfMemoryError are not)
    return 2 if isinstance(e, (ValueError, OSError, RecursionError, OverflowError)) else 1


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(_negative_values(sys.argv[1:] if argv is None else list(argv)))
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("kerf: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of the output went away (kerf info ... | head): quietly,
        # with the status of a process SIGPIPE ended, and no second error
        # when Python flushes standard output at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except Exception as e:  # one handler: every failure is a message and a status, never a traceback
        where = getattr(args, "file", "") or ""
        text = str(e) if isinstance(e, (kio.FormatError, KerfError)) else f"{type(e).__name__}: {e}"
        if isinstance(e, OSError) and e.strerror:
            text = f"{e.filename + ': ' if e.filename else ''}{e.strerror}"
        if where and not isinstance(e, kio.FormatError) and not text.startswith(str(where)):
            text = f"{where}: {text}"
        print(f"kerf: {text}", file=sys.stderr)
        return _exit_status(e)


def run_one(source, target, flags):
    """``kerf offset SOURCE -o TARGET FLAGS`` in this process, what it says
    captured: the worker of kerf offset's batch mode and of kerf.batch
    (kerf.pool.map_files)."""
    from .pool import run_captured

    return run_captured(main, source, target, flags)


if __name__ == "__main__":
    sys.exit(main())
