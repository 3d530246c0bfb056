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

from typing import Any, Callable, Iterable, List, Optional, Sequence

from .pool import FileResult, drawings_in, map_files, targets_for

__all__ = ["FileResult", "offset_file", "offset_files", "targets_for", "drawings_in"]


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
    """offset_file with the command line's flags as they are."""
    from .cli import run_one

    return run_one(source, target, list(flags))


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
    return map_files(offset_argv, sources, out_dir, flags, ext, jobs, progress)
