"""A small SVG writer for pictures of kerf geometry.

Coordinates are model units (millimetres), y up; the document flips y so the
picture looks like the model.  Integral segments of degree 1-3 are written
exactly as SVG line, quadratic and cubic commands; other segments (rational,
or degree above 3) as a polyline of `samples` points, an approximation for
display only.
"""

from __future__ import annotations

import os

import numpy as np

__all__ = ["Picture"]


def _fmt(v):
    return f"{float(v):.6g}"


class Picture:
    """Collects styled elements, then writes one SVG file."""

    def __init__(self, samples=64):
        self.samples = samples
        self.items = []
        self.lo = np.array([np.inf, np.inf])
        self.hi = np.array([-np.inf, -np.inf])

    def _grow(self, pts):
        pts = np.asarray(pts, dtype=np.float64)[:, :2]
        self.lo = np.minimum(self.lo, pts.min(axis=0))
        self.hi = np.maximum(self.hi, pts.max(axis=0))

    @staticmethod
    def _xy(p):
        return f"{_fmt(p[0])},{_fmt(-p[1])}"

    def _segment_d(self, seg, first):
        p = seg.points
        d = f"M {self._xy(p[0])} " if first else ""
        if seg.weights is None and seg.degree == 1:
            return d + f"L {self._xy(p[1])} "
        if seg.weights is None and seg.degree == 2:
            return d + f"Q {self._xy(p[1])} {self._xy(p[2])} "
        if seg.weights is None and seg.degree == 3:
            return d + f"C {self._xy(p[1])} {self._xy(p[2])} {self._xy(p[3])} "
        pts = seg.eval(np.linspace(0.0, 1.0, self.samples + 1))
        return d + "L " + " ".join(self._xy(q) for q in pts[1:]) + " "

    def curve(self, curve, style):
        """A chain (kerf.Curve) as one path."""
        d = ""
        for i, seg in enumerate(curve.segments):
            d += self._segment_d(seg, i == 0)
            self._grow(seg.points)
        if curve.closed:
            d += "Z"
        self.items.append(f'<path d="{d.strip()}" style="{style}"/>')

    def segment(self, seg, style):
        self._grow(seg.points)
        self.items.append(f'<path d="{self._segment_d(seg, True).strip()}" style="{style}"/>')

    def polyline(self, pts, style, closed=False):
        pts = np.asarray(pts, dtype=np.float64)
        self._grow(pts)
        tag = "polygon" if closed else "polyline"
        coords = " ".join(self._xy(p) for p in pts)
        self.items.append(f'<{tag} points="{coords}" style="{style}"/>')

    def dot(self, p, r, style):
        self._grow(np.array([p]))
        self.items.append(f'<circle cx="{_fmt(p[0])}" cy="{_fmt(-p[1])}" r="{_fmt(r)}" style="{style}"/>')

    def rect(self, lo, hi, style):
        self._grow(np.array([lo, hi]))
        self.items.append(
            f'<rect x="{_fmt(lo[0])}" y="{_fmt(-hi[1])}" width="{_fmt(hi[0] - lo[0])}" '
            f'height="{_fmt(hi[1] - lo[1])}" style="{style}"/>'
        )

    def text(self, p, s, size):
        self._grow(np.array([p]))
        self.items.append(
            f'<text x="{_fmt(p[0])}" y="{_fmt(-p[1])}" font-family="sans-serif" '
            f'font-size="{_fmt(size)}">{s}</text>'
        )

    def write(self, path, title="kerf"):
        """Write the picture (atomically: nothing partly written on failure)."""
        span = self.hi - self.lo
        m = 0.05 * float(max(span.max(), 1e-9))
        x0, y0 = self.lo[0] - m, -(self.hi[1] + m)
        w, h = span[0] + 2 * m, span[1] + 2 * m
        body = "\n  ".join(self.items)
        svg = (
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{_fmt(w)}mm" height="{_fmt(h)}mm" '
            f'viewBox="{_fmt(x0)} {_fmt(y0)} {_fmt(w)} {_fmt(h)}">\n'
            f"  <title>{title}</title>\n"
            "  <!-- units: millimetres; written by kerf -->\n"
            f"  {body}\n</svg>\n"
        )
        tmp = f"{path}.tmp{os.getpid()}"
        try:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(svg)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
