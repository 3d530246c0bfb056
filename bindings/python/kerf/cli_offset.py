"""``kerf offset``: one drawing, a batch of them, or a pipe (kerf.cli
builds the parser and dispatches here).  The drawing is read as a Drawing
(kerf.drawing), offset as one region or layer by layer, placed (--origin,
--place), and written in the format of its output."""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from . import io as kio
from .cli_common import _fmt, _progress, _read, say_warnings

def _close_for_filling(dr):
    """Open chains closed by a line back to their start, as SVG fills open
    subpaths (in place); a single straight segment fills nothing and is
    left out."""
    from .curves import Bezier, Curve

    keep = []
    for i, c in enumerate(dr.chains):
        if not c.closed:
            segs = list(c.segments)
            if len(segs) == 1 and segs[0].degree == 1:
                continue
            a, b = segs[-1].points[-1], segs[0].points[0]
            if float(np.linalg.norm(a - b)) > 0:
                segs.append(Bezier([a, b]))
            dr.chains[i] = Curve(segs, closed=True)
        keep.append(i)
    dr.keep(keep)


def _fills_for(args, dr):
    """(fill rules, paths) for offset_drawing from --fill, or (None, None)."""
    if args.fill == "nesting":
        return None, None
    is_svg = dr.format == ".svg"
    if args.fill == "svg" and not is_svg:
        raise kio.FormatError(f"{args.file}: --fill svg needs SVG input (the file's own fill rules)")
    _close_for_filling(dr)
    if args.fill == "svg":
        fills = dr.fills or [(i, "nonzero") for i in range(len(dr.chains))]
    else:
        fills = [(p, args.fill) for p, _ in dr.fills] if dr.fills else [(0, args.fill)] * len(dr.chains)
    rules, npaths = sorted({r for _, r in fills}), len({p for p, _ in fills})
    print(f"  fill: {' and '.join(rules)} ({npaths} path{'s' if npaths != 1 else ''})")
    return [r for _, r in fills], [p for p, _ in fills]


# Results listed one per line at most this many (then a summary line): a
# drawing of 20 000 shapes printed 20 000 lines.
LIST_MAX = 20


def _offset_raw(args, chains):
    """--raw: every chain offset on its own, untrimmed."""
    results, worst = [], 0.0
    for i, chain in enumerate(_progress(chains, len(chains), "offset")):
        r = chain.offset(args.d, tol=args.tol, method=args.method)
        line = (f"  [{i}] {len(r.curve)} segments, {r.curve.control_points} control points, "
                f"achieved error {r.error:.3g} (tol {args.tol:g}, method {args.method})")
        if args.check:
            line += f", independent check {chain.offset_error(args.d, r.curve):.3g}"
        if i < LIST_MAX:
            print(line)
        worst = max(worst, r.error)
        results.append(r.curve)
    if len(results) > LIST_MAX:
        print(f"  ... {len(results) - LIST_MAX} more; in all {sum(len(r) for r in results)} segments, "
              f"the largest achieved error {worst:.3g}")
    return results


def _layer_order(args, dr):
    """The drawing's layers in the order they are cut: --layers' order, else
    the file's (None: a drawing without layers)."""
    present = list(dict.fromkeys(dr.layers))
    if args.layers:
        return [n for n in dict.fromkeys(n for n in args.layers.split(",") if n) if n in present]
    return present


def _offset_trimmed(args, dr):
    """The trimmed offset of the drawing: (results, a layer per result).  All
    layers as one region (None for every result), or with --by-layer each
    layer as its own region (as vpype and Inkscape keep them), in
    _layer_order."""
    from .drawing import offset_drawing

    fill, paths = _fills_for(args, dr)
    results, layer_of = [], []
    order = _layer_order(args, dr) if args.by_layer else [None]
    for name in order:
        idx = [i for i, lay in enumerate(dr.layers) if lay == name or not args.by_layer]
        pick = (lambda v: [v[i] for i in idx]) if len(order) > 1 else (lambda v: v)
        chains = pick(dr.chains)
        prog = (lambda groups: _progress(groups, len(groups), "offset")) if len(chains) >= 20 else None
        got = offset_drawing(chains, args.d, tol=args.tol, join=args.join, miter_limit=args.miter_limit,
                             method=args.method, open=args.open, cap=args.cap, fillet=args.fillet,
                             fill=None if fill is None else pick(fill), paths=None if paths is None else pick(paths),
                             allow_partial=args.allow_partial, labels=pick(dr.labels), progress=prog)
        results += got
        layer_of += [name] * len(got)
    n_open = sum(1 for c in dr.chains if not c.closed)
    what = {"outline": "outlined" if args.d > 0 else "left out (d < 0: a line has no inside)",
            "one-sided": "offset on the side of d", "skip": "left out"}[args.open]
    if n_open:
        print(f"  open chains: {n_open}, {what}")
    print(f"  trimmed: {len(results)} loop{'s' if len(results) != 1 else ''} "
          f"(join {args.join}, tol {args.tol:g}" + (f", fillet {args.fillet:g}" if args.fillet else "") + ")")
    if len(order) > 1 or order != [None]:
        counts = [(n, layer_of.count(n)) for n in order]
        print("  layers: " + ", ".join(f"{n} ({k} loop{'s' if k != 1 else ''})" for n, k in counts))
    for i, r in enumerate(results[:LIST_MAX]):
        print(f"  [{i}] {len(r)} segments, {r.control_points} control points, {'closed' if r.closed else 'open'}")
    if len(results) > LIST_MAX:
        print(f"  ... {len(results) - LIST_MAX} more; in all {sum(len(r) for r in results)} segments, "
              f"{sum(r.control_points for r in results)} control points, "
              f"{sum(1 for r in results if r.closed)} closed")
    return results, layer_of


def _check_output_path(path):
    """The output's directory exists and is writable, before any work."""
    if path == "-":
        return
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise kio.FormatError(f"{path}: the directory {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise kio.FormatError(f"{path}: the directory {folder} is not writable")


def _output_ext(args):
    """The output's format as an extension: --format, else the output's own."""
    from .sources import format_ext

    if args.format:
        return format_ext(args.format)
    ext = os.path.splitext(args.output)[1].lower()
    if args.output == "-" or ext not in kio.WRITE_FORMATS:
        what = "standard output" if args.output == "-" else f"{ext or '(no extension)'!r}"
        raise kio.FormatError(f"{args.output}: unknown output format {what} "
                              f"(kerf writes {', '.join(kio.WRITE_FORMATS)}; --format names one)")
    return ext


def _named(layer_of):
    """The layer per result for the writers, or None when the drawing has no
    layers."""
    return None if all(n is None for n in layer_of) else [n if n is not None else "0" for n in layer_of]


def _layer_passes(d, results, layer_of):
    """G-code passes: one per layer, in the order cut, each named."""
    passes = []
    for loop, name in zip(results, layer_of):
        if passes and passes[-1][2] == name:
            passes[-1][1].append(loop)
        else:
            passes.append((d, [loop], name))
    return passes or [(d, [], None)]


def _placed(args, results, passes, gcode):
    """(results, passes, shift, header notes) placed by --origin and --place
    (kerf.placement): G-code's default puts the toolpath's box at the
    origin, lower-left; the other formats' keeps the drawing's coordinates."""
    from .placement import describe, moved, shift_for

    origin = args.origin or ("lower-left" if gcode else "as-drawn")
    place = args.place or (0.0, 0.0)
    written = [c for _, loops in passes for c in loops] if passes else results
    shift = shift_for(written, origin, place)
    if shift != (0.0, 0.0):
        results = moved(results, shift)
        passes = [(d, moved(loops, shift)) for d, loops in passes]
        print(f"  placed: {origin} at ({_fmt(place[0])}, {_fmt(place[1])}), moved by "
              f"({_fmt(shift[0])}, {_fmt(shift[1])})")
    return results, passes, shift, [describe(origin, place, shift)]


def _offset_flags(args):
    """kerf offset's options of args as command-line arguments (those not at
    their defaults), for a batch's workers: --flag=value, so a negative or
    unit-carrying value reads back as it was parsed."""
    out = []
    for a in args.subparser._actions:
        if not a.option_strings or a.dest in ("help", "output", "jobs", "subparser", "func"):
            continue
        v = getattr(args, a.dest, None)
        if v == a.default or v is None:
            continue
        flag = a.option_strings[-1] if a.option_strings[-1].startswith("--") else a.option_strings[0]
        if isinstance(a, argparse._StoreTrueAction) or isinstance(a, argparse._StoreFalseAction):
            if (v is True) == isinstance(a, argparse._StoreTrueAction):
                out.append(flag)
            continue
        text = ",".join(repr(float(x)) for x in v) if isinstance(v, tuple) else (repr(v) if isinstance(v, float) else str(v))
        out.append(f"{flag}={text}")
    return out


def _offset_batch(args):
    """kerf offset on several files or folders: each offset as it would be
    alone, into the folder -o names, in --jobs processes; a line per file
    (or a progress bar), and the worst exit status."""
    from .pool import drawings_in, map_files

    sources = drawings_in(args.file)
    if not sources:
        raise kio.FormatError(f"{', '.join(args.file)}: no .json, .svg or .dxf drawing")
    if os.path.exists(args.output) and not os.path.isdir(args.output):
        raise kio.FormatError(f"{args.output}: a batch writes into a folder (-o DIR), and this is a file")
    ext = {"gcode": ".gcode"}.get(args.format, f".{args.format}") if args.format else None
    flags = _offset_flags(args)
    bar = None
    if sys.stderr.isatty():
        try:
            from tqdm import tqdm

            bar = tqdm(total=len(sources), unit="file", file=sys.stderr)
        except ImportError:
            pass
    worst = 0

    def done(r):
        nonlocal worst
        worst = max(worst, r.status)
        last = (r.report.strip().splitlines() or [""])[-1]
        if bar is not None:
            bar.update(1)
            if r.status:
                bar.write(f"{r.source}: exit {r.status}: {last}")
        else:
            print(f"{r.source} -> {r.target}: " + ("ok" if r.status == 0 else f"exit {r.status}: {last}"), flush=True)

    results = map_files(args.run_one, sources, args.output, flags, ext, args.jobs, done)
    if bar is not None:
        bar.close()
    bad = sum(1 for r in results if r.status not in (0, 3))
    print(f"batch: {len(results)} file{'s' if len(results) != 1 else ''} into {args.output}, "
          f"{len(results) - bad} written, {bad} failed (jobs {args.jobs or os.cpu_count()})")
    return worst


def cmd_offset(args):
    if len(args.file) > 1 or os.path.isdir(args.file[0]):
        return _offset_batch(args)
    args.file = args.file[0]
    args.target = args.output
    if args.output != "-":
        return _offset(args)
    # the output on standard output: what kerf says goes to standard error
    import contextlib

    args.target = getattr(sys.stdout, "buffer", sys.stdout)
    with contextlib.redirect_stdout(sys.stderr):
        return _offset(args)


def _offset(args):
    import warnings

    from ._errors import KerfWarning

    ext = _output_ext(args)
    _check_output_path(args.output)
    if not (args.tol > 0):
        raise kio.FormatError(f"--tol must be > 0, got {args.tol:g}")
    if args.d != 0 and not (args.tol < abs(args.d)):
        raise kio.FormatError(f"--tol {args.tol:g} is not smaller than |d| = {abs(args.d):g}: "
                              "the offset would be lost in the tolerance")
    gopts = None
    if ext in (".gcode", ".nc", ".ngc"):
        from .gcode import GcodeOptions

        try:
            gopts = GcodeOptions(feed=args.feed, plunge_feed=args.plunge_feed, safe_z=args.safe_z,
                                 depth=args.depth, step_down=args.step_down, direction=args.direction,
                                 lead=args.lead, spindle=args.spindle, plotter=args.plotter)
        except ValueError as e:
            raise kio.FormatError(f"G-code options: {e}") from None
    dr = _read(args)
    chains = dr.chains
    passes = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", KerfWarning)
        if args.pocket is not None:
            from .gcode import pocket_passes

            passes = pocket_passes(chains, abs(args.d), args.pocket, args.tol)
            results = [c for _, loops in passes for c in loops]
            layer_of = [None] * len(results)
            print(f"  pocket: {len(passes)} passes from d = {_fmt(-abs(args.d))} in steps of "
                  f"{_fmt(args.pocket)}, {len(results)} loops")
        elif args.raw:
            results, layer_of = _offset_raw(args, chains), list(dr.layers)
        else:
            results, layer_of = _offset_trimmed(args, dr)
    missed = say_warnings(caught)
    results, passes, shift, notes = _placed(args, results, passes, gopts is not None)
    if gopts is not None:
        from . import __version__
        from .gcode import write_gcode

        from .sources import writable

        with writable(args.target, ext) as (path, _):
            source = "standard input" if args.file == "-" else os.path.basename(args.file)
            st = write_gcode(path, passes or _layer_passes(args.d, results, layer_of), args.tol, gopts,
                             source=f"{source} d {_fmt(args.d)}", version=__version__, notes=notes)
        print(f"  G-code: {st['G1']} G1, {st['G2']} G2, {st['G3']} G3, {st['G0']} G0 moves over "
              f"{st['loops']} loops (fit within {st['deviation']:.3g} mm)")
    elif ext == ".svg":
        from .placement import moved

        layers = {"tol": args.tol}
        if args.show_input:
            layers["input"] = moved(chains, shift)
        if args.show_raw:
            layers["raw"] = moved([c.offset(args.d, tol=args.tol).curve for c in chains], shift)
        if args.show_cusps:
            pts = []
            for c in chains:
                for t in c.cusps(args.d):
                    f = c.frame(float(t))
                    pts.append(f["point"] + args.d * f["normal"] + np.asarray(shift))
            layers["cusps"] = pts
        kio.save_any(args.target, results, format=ext, layers=_named(layer_of), **layers)
    else:
        kio.save_any(args.target, results, format=ext, layers=_named(layer_of))
    if results:
        print(f"offset {args.file} by d = {_fmt(args.d)} -> {args.output}")
    else:
        print(f"offset {args.file} by d = {_fmt(args.d)}: the offset vanishes -> {args.output} (no loops)")
    return 3 if missed else 0
