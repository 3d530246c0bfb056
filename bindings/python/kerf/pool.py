"""The pool under kerf.batch and kerf offset's batch mode: the drawings a
list of paths names, their targets, one file's run with what it says
captured, and a worker mapped over many files in processes.  The worker is
handed in (kerf.batch.offset_argv, kerf.cli.run_one), so this module calls
neither the command line nor the batch API."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import os
from typing import Callable, Iterable, List, Optional, Sequence

__all__ = ["FileResult", "targets_for", "drawings_in", "run_captured", "map_files"]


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


def run_captured(main: Callable[[List[str]], int], source: str, target: str, flags: Sequence[str]) -> FileResult:
    """``kerf offset SOURCE -o TARGET FLAGS`` run by main (the command
    line's entry point), its output and messages captured into the result;
    argparse's usage errors are its exit status, not an exception."""
    argv = ["offset", os.fspath(source), "-o", os.fspath(target)] + list(flags)
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            status = main(argv)
        except SystemExit as e:
            status = e.code if isinstance(e.code, int) else 2
    return FileResult(os.fspath(source), os.fspath(target), int(status or 0), out.getvalue())


def map_files(worker: Callable[[str, str, List[str]], FileResult], sources: Iterable[str], out_dir: str,
              flags: Sequence[str], ext: Optional[str] = None, jobs: Optional[int] = None,
              progress: Optional[Callable[[FileResult], None]] = None) -> List[FileResult]:
    """worker(source, target, flags) over the sources into out_dir (created
    if missing), in jobs processes (default: the core count; 1 runs in this
    process; worker must pickle: a module's function), the results in the
    order of the sources; progress(result) as each file finishes."""
    sources = [os.fspath(s) for s in sources]
    os.makedirs(out_dir, exist_ok=True)
    targets = targets_for(sources, out_dir, ext)
    jobs = jobs or os.cpu_count() or 1
    results: List[Optional[FileResult]] = [None] * len(sources)
    if jobs == 1 or len(sources) <= 1:
        for i, (s, t) in enumerate(zip(sources, targets)):
            results[i] = worker(s, t, list(flags))
            if progress:
                progress(results[i])
        return [r for r in results if r is not None]
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(jobs) as ex:
        futures = {ex.submit(worker, s, t, list(flags)): i for i, (s, t) in enumerate(zip(sources, targets))}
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
