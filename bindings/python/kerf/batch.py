"""Offsets of many files: one pure function per file, mapped over a pool.

``offset_file(src, dst, d, ...)`` reads one drawing, offsets it as ``kerf
offset`` does and writes dst; it returns a picklable ``FileResult`` and
raises nothing for a bad file (its status and message say what went wrong).
So any executor maps it: ``offset_files`` uses ``concurrent.futures``
processes; on a cluster the same function goes to Dask or Ray as it is
(docs/interchange.md, Batches):

    from dask.distributed import Client
    client = Client()                      # or Client("scheduler:8786")
    futures = client.map(kerf.batch.offset_file, sources, targets, d=0.5)
    results = client.gather(futures)
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import os
from typing import Any, Callable, Iterable, List, Optional, Sequence

__all__ = ["FileResult", "offset_file", "offset_files", "targets_for", "drawings_in"]


@dataclasses.dataclass(frozen=True)
class FileResult:
    """What became of one file: the exit status kerf offset gives it (0 done,
    3 written but a tolerance was missed, 1 an incomplete offset or kernel
    error, 2 a bad file), and what kerf said (its report and messages)."""

    source: str
    target: str
    status: int
    report: str

    @property
    def ok(self) -> bool:
        return self.status in (0, 3)


def _flag_args(options):
    """CLI arguments of keyword options: tol=1e-3 -> --tol 0.001, join="miter"
    -> --join miter, show_input=True -> --show-input."""
    args = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag, ",".join(str(v) for v in value)]
        else:
            args += [flag, str(value)]
    return args


def offset_file(source: str, target: str, d: Any, **options: Any) -> FileResult:
    """Offset one drawing as ``kerf offset SOURCE -d D -o TARGET`` does, with
    options as keyword arguments (tol=1e-3, join="miter", layers="cut",
    origin="lower-left", ...; lengths may carry units).  Never raises for
    a bad file: the result's status and report say what happened."""
    return offset_argv(source, target, ["-d", str(d)] + _flag_args(options))


def offset_argv(source: str, target: str, flags: Sequence[str]) -> FileResult:
    """offset_file with the command line's flags as they are (kerf offset's
    batch mode hands each worker its own)."""
    from .cli import main

    argv = ["offset", os.fspath(source), "-o", os.fspath(target)] + list(flags)
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            status = main(argv)
        except SystemExit as e:  # argparse's usage errors
            status = e.code if isinstance(e.code, int) else 2
    return FileResult(os.fspath(source), os.fspath(target), int(status or 0), out.getvalue())


def targets_for(sources: Sequence[str], out_dir: str, ext: Optional[str] = None) -> List[str]:
    """The output path of each source in out_dir: its name with ext (by
    default its own extension).  Names that would collide get the source's
    parent folder prefixed."""
    names = [os.path.splitext(os.path.basename(s))[0] for s in sources]
    out = []
    for s, n in zip(sources, names):
        if names.count(n) > 1:
            n = os.path.basename(os.path.dirname(os.path.abspath(s))) + "-" + n
        out.append(os.path.join(out_dir, n + (ext or os.path.splitext(s)[1].lower())))
    return out


def offset_files(sources: Iterable[str], out_dir: str, d: Any, ext: Optional[str] = None, jobs: Optional[int] = None,
                 progress: Optional[Callable[[FileResult], None]] = None, **options: Any) -> List[FileResult]:
    """offset_file over many sources into out_dir (created if missing), in
    jobs processes (default: the core count; 1 runs in this process), the
    results in the order of the sources; progress(result) is called as each
    file finishes."""
    return map_argv(sources, out_dir, ["-d", str(d)] + _flag_args(options), ext, jobs, progress)


def map_argv(sources: Iterable[str], out_dir: str, flags: Sequence[str], ext: Optional[str] = None,
             jobs: Optional[int] = None, progress: Optional[Callable[[FileResult], None]] = None) -> List[FileResult]:
    """offset_argv over the sources (offset_files with the flags as given)."""
    sources = [os.fspath(s) for s in sources]
    os.makedirs(out_dir, exist_ok=True)
    targets = targets_for(sources, out_dir, ext)
    jobs = jobs or os.cpu_count() or 1
    results: List[Optional[FileResult]] = [None] * len(sources)
    if jobs == 1 or len(sources) <= 1:
        for i, (s, t) in enumerate(zip(sources, targets)):
            results[i] = offset_argv(s, t, flags)
            if progress:
                progress(results[i])
        return [r for r in results if r is not None]
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(jobs) as ex:
        futures = {ex.submit(offset_argv, s, t, list(flags)): i for i, (s, t) in enumerate(zip(sources, targets))}
        for f in as_completed(futures):
            results[futures[f]] = f.result()
            if progress:
                progress(results[futures[f]])
    return [r for r in results if r is not None]


def drawings_in(paths: Iterable[str]) -> List[str]:
    """The drawings named: files as they are, folders searched (recursively)
    for .json, .svg and .dxf files, in sorted order."""
    out = []
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            for root, dirs, files in os.walk(p):
                dirs.sort()
                out += [os.path.join(root, f) for f in sorted(files)
                        if os.path.splitext(f)[1].lower() in (".json", ".svg", ".dxf")]
        else:
            out.append(p)
    return out
