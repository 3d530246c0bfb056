"""docs/tutorial.md: its Python code blocks run, in order, in one namespace."""

import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def blocks():
    text = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_tutorial_has_blocks():
    assert len(blocks()) >= 8


def test_tutorial_runs(tmp_path, capsys):
    for mod in ("svgelements", "ezdxf", "shapely", "matplotlib"):
        pytest.importorskip(mod)
    ns = {"__name__": "tutorial"}
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        for i, code in enumerate(blocks()):
            try:
                exec(compile(code, f"tutorial block {i + 1}", "exec"), ns)
            except Exception as e:  # name the block that broke
                raise AssertionError(f"docs/tutorial.md block {i + 1} failed: {e!r}\n{code}") from e
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "segments, error" in out and "Polygon" in out
    assert "time estimate" in out
    for f in ("part.svg", "toolpath.svg", "toolpath.dxf", "toolpath.json", "part.nc", "pocket.nc", "part.png",
              "plot.svg"):
        assert (tmp_path / f).stat().st_size > 0, f


def test_tutorial_pastes_into_a_repl(tmp_path):
    """The blocks pasted one after another into Python's interactive prompt
    (python -i reads piped input as the REPL does: an indented block needs
    a blank line before the next statement)."""
    for mod in ("svgelements", "ezdxf", "shapely", "matplotlib"):
        pytest.importorskip(mod)
    code = "\n".join(blocks())
    r = subprocess.run([sys.executable, "-q", "-i"], input=code, capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "MPLBACKEND": "Agg"}, timeout=600)
    assert "Error" not in r.stderr and "Traceback" not in r.stderr, r.stderr[-2000:]
    assert "segments, error" in r.stdout and "loop outside" in r.stdout
    # every printed count agrees with its noun ("1 loops inside" did not)
    nouns = "loops|segments|curves|passes|paths|moves|points|lifts|pieces"
    assert not re.search(rf"(?<![\d.])1 ({nouns})\b", r.stdout), r.stdout
    assert not re.search(r"(?<![\d.])([02-9]|\d\d+) (loop|segment|curve|pass|path|move|point|lift|piece)\b", r.stdout), r.stdout

