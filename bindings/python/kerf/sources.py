"""Where a drawing comes from and goes to: a path, "-" (standard input or
output), or an open file object, text or binary.

The readers and writers of every format work on paths (ezdxf reads files,
the writers rename a finished temporary file into place), so a stream is
copied through a private temporary directory: in full before reading, and
only once written completely afterwards -- nothing is left half written.
Messages name the stream ("<stdin>", the file object's name), never the
temporary file.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

from ._errors import FormatError

__all__ = ["FORMATS", "format_ext", "sniff", "readable", "writable", "write_text_atomic"]

# --format / format= names, with the extension each stands for
FORMATS = {"json": ".json", "svg": ".svg", "dxf": ".dxf", "gcode": ".gcode", "nc": ".nc", "ngc": ".ngc"}


def format_ext(fmt):
    """".svg" for "svg" or ".svg" (any case); a ValueError naming the formats
    for anything else."""

    key = str(fmt).lower().lstrip(".")
    if key not in FORMATS:
        raise FormatError(f"unknown format {fmt!r} (kerf knows {', '.join(FORMATS)})")
    return FORMATS[key]


def sniff(data):
    """The extension the bytes of a drawing look like (".json", ".svg",
    ".dxf"), or None: JSON opens with { or [, SVG is XML, an ASCII DXF opens
    with a group code 0 (or a 999 comment), a binary one with its sentinel."""
    head = data[:4096].lstrip(b"\xef\xbb\xbf").lstrip()
    if head.startswith((b"{", b"[")):
        return ".json"
    if head.startswith(b"<"):
        return ".svg"
    if data.startswith(b"AutoCAD Binary DXF"):
        return ".dxf"
    lines = head.splitlines()
    if len(lines) >= 2 and lines[0].strip() in (b"0", b"999"):
        return ".dxf"
    return None


def _is_stream(source):
    return hasattr(source, "read") or hasattr(source, "write")


def _stream_name(source, default):
    name = getattr(source, "name", None)
    return name if isinstance(name, str) and name else default


def _renamed(e, tmp, name):
    """The exception e with the temporary path in its message replaced by name."""
    text = str(e).replace(tmp, name)
    e.args = (text,) + tuple(e.args[1:])
    if hasattr(e, "message"):
        e.message = text
    return e


@contextlib.contextmanager
def readable(source, format=None):
    """(path, name, ext) for the readers: a path as itself (ext from format,
    else from the path); "-" or a file object copied to a temporary file
    (ext from format, the stream's name, or the content: sniff)."""

    if not (source == "-" or _is_stream(source)):
        path = os.fspath(source)
        yield path, path, format_ext(format) if format else os.path.splitext(path)[1].lower()
        return
    if source == "-":
        name, data = "<stdin>", sys.stdin.buffer.read()
    else:
        name, data = _stream_name(source, "<stream>"), source.read()
    if isinstance(data, str):
        data = data.encode("utf-8")
    ext = format_ext(format) if format else (os.path.splitext(name)[1].lower() if not name.startswith("<") else "")
    ext = ext or sniff(data)
    if not ext:
        raise FormatError(f"{name}: cannot tell the format (not JSON, SVG or DXF by its first bytes): "
                          "give it (--format, format=)")
    with tempfile.TemporaryDirectory(prefix="kerf-") as tmpdir:
        path = os.path.join(tmpdir, "input" + ext)
        with open(path, "wb") as f:
            f.write(data)
        try:
            yield path, name, ext
        except Exception as e:
            raise _renamed(e, path, name)


@contextlib.contextmanager
def writable(target, format=None):
    """(path, ext) for the writers: a path as itself (ext from format, else
    from the path); "-" or a file object gets a temporary file whose bytes
    are copied to it once the block finished without an error."""
    if not (target == "-" or _is_stream(target)):
        path = os.fspath(target)
        yield path, format_ext(format) if format else os.path.splitext(path)[1].lower()
        return
    name = "<stdout>" if target == "-" else _stream_name(target, "<stream>")
    ext = format_ext(format) if format else os.path.splitext(name)[1].lower()
    with tempfile.TemporaryDirectory(prefix="kerf-") as tmpdir:
        path = os.path.join(tmpdir, "output" + ext)
        try:
            yield path, ext
        except Exception as e:
            raise _renamed(e, path, name)
        with open(path, "rb") as f:
            data = f.read()
    if target == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
    elif "b" in getattr(target, "mode", "") or _wants_bytes(target):
        target.write(data)
    else:
        target.write(data.decode("utf-8"))


def _wants_bytes(stream):
    import io

    return isinstance(stream, (io.BytesIO, io.BufferedIOBase, io.RawIOBase))


def write_text_atomic(path, text, encoding="utf-8"):
    """Write text to a temporary file beside path and rename it into place:
    a failure leaves nothing partly written (the writers of every format)."""
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding=encoding) as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
