#!/usr/bin/env python3
"""Pictures for docs/algorithms/offset-surfaces.md (PNG, matplotlib):

  surface-params.png   the parameter planes of the explicit quadratics of
                       seed 002's Figure 13.15: self-intersection pre-images
                       (solid) and ridges k = -1/d (dashed)
  surface-offset.png   the offset at d = 0.6 of the elliptic paraboloid
                       z = (1.75 x^2 + 2 y^2)/2 near its vertex (mesh), with the traced
                       self-intersection curves (red) and the ridges (black)

    python3 tools/docs/surface_pictures.py
"""

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import kerf  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parents[2] / "docs" / "algorithms" / "img"


def quadric(a, b):
    lin, sq = [-1.0, 0.0, 1.0], [1.0, -1.0, 1.0]
    return kerf.Patch([[[lin[i], lin[j], 0.5 * (a * sq[i] + b * sq[j])] for j in range(3)] for i in range(3)])


def xy(uv):
    return 2 * np.asarray(uv) - 1


def params_figure():
    cases = [(-2, 2, 0.6, "hyperbolic paraboloid"), (1.75, 2, 0.55, "elliptic paraboloid"),
             (1.75, 2, 0.6, "elliptic paraboloid"), (0, 2, 0.6, "parabolic cylinder")]
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.8))
    for ax, (a, b, d, name) in zip(axes, cases):
        q = quadric(a, b)
        for c in q.self_intersections(d):
            for key in ("st", "uv"):
                p = xy(c[key])
                ax.plot(p[:, 0], p[:, 1], "-", color="tab:red", lw=1.5)
        for r in q.ridges(d, grid=128):
            p = xy(r["uv"])
            ax.plot(p[:, 0], p[:, 1], "--", color="black", lw=1)
        ax.set_title(f"{name}\nalpha {a}, beta {b}, d {d}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-1, 1)
        ax.set_ylim(-1, 1)
        ax.grid(alpha=0.3)
    fig.suptitle("pre-images of self-intersection curves (red) and ridges k = -1/d (dashed)", fontsize=10)
    fig.tight_layout()
    fig.savefig(OUT / "surface-params.png", dpi=110)


def offset_figure():
    q = quadric(1.75, 2.0)
    d = 0.6
    m = q.offset_mesh(d, 2e-3)
    fig = plt.figure(figsize=(7, 5.5))
    ax = fig.add_subplot(projection="3d")
    v, t = m["vertices"], m["triangles"]
    # the region around the swallowtail: triangles whose patch parameters are near the vertex
    uv = m["uv"][t].mean(axis=1)
    t = t[(np.abs(2 * uv[:, 0] - 1) < 0.45) & (np.abs(2 * uv[:, 1] - 1) < 0.45)]
    ax.plot_trisurf(v[:, 0], v[:, 1], v[:, 2], triangles=t, color="tab:blue", alpha=0.3, linewidth=0.1,
                    edgecolor="tab:blue")
    for c in q.self_intersections(d):
        p = c["points"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color="tab:red", lw=2.5)
    for r in q.ridges(d, grid=128):
        p = r["offset_points"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color="black", lw=1)
    sel = v[np.unique(t)]
    lo, hi = sel.min(axis=0), sel.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_title("offset of z = (1.75 x^2 + 2 y^2)/2 at d = 0.6: self-intersections (red), ridges (black)",
                 fontsize=9)
    ax.view_init(elev=12, azim=-55)
    fig.tight_layout()
    fig.savefig(OUT / "surface-offset.png", dpi=110)


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    params_figure()
    offset_figure()
    print(f"wrote {OUT / 'surface-params.png'} and {OUT / 'surface-offset.png'}")
