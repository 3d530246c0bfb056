"""docs/tutorial.md: its Python code blocks run, in order, in one namespace."""

import os
import pathlib
import re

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
