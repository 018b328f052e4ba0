#!/usr/bin/python3
"""A slice of the GMLS fluid field through a body, from run.h5 (docs/gmls_stokes_validation.md).

Reads /fields/frame_NNNNNN/{points, velocity, pressure, point_kind} that `susp run` writes with
output.fields = 1 on the gmls backend (docs/output.md), keeps the cloud points within a slab of
half-width `--slab` (default: half the mean spacing) about the plane `--axis = --at`, and draws
two panels: the pressure (linear interpolation on the Delaunay triangulation of the slab points,
fluid and boundary points alike, without the triangles inside a body: a body's section is taken
as the polygon of its surface points in the slab, each point given to the nearest particle centre
of the frame: convex bodies) and the in-plane velocity (arrows
at the slab points, coloured by their length). Body and wall points are marked.

Usage: scripts/plot_gmls_slice.py RUN_DIR OUT.png [--axis x|y|z] [--at X] [--frame N]
                                  [--slab W] [--title TEXT]
Needs python3-h5py, python3-matplotlib, python3-numpy (scripts/setup-deps.sh).
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("png")
    ap.add_argument("--axis", default="x", choices="xyz")
    ap.add_argument("--at", type=float, default=None, help="plane position (default: the centre)")
    ap.add_argument("--frame", type=int, default=0)
    ap.add_argument("--slab", type=float, default=None)
    ap.add_argument("--title", default=None)
    a = ap.parse_args()

    with h5py.File(f"{a.run}/run.h5", "r") as f:
        g = f[f"fields/frame_{a.frame:06d}"]
        x = g["points"][...]
        u = g["velocity"][...]
        p = g["pressure"][...].ravel()
        kind = g["point_kind"][...].ravel().astype(int)
        pf = f"particles/frame_{a.frame:06d}/position"
        centres = f[pf][...] if pf in f else None
    k = "xyz".index(a.axis)
    i, j = [c for c in range(3) if c != k]
    lo, hi = x.min(axis=0), x.max(axis=0)
    at = 0.5 * (lo[k] + hi[k]) if a.at is None else a.at
    nfluid = max(int(np.sum(kind == 0)), 1)
    h = (np.prod(hi - lo) / nfluid) ** (1.0 / 3.0)
    slab = 0.5 * h if a.slab is None else a.slab
    sel = np.abs(x[:, k] - at) <= slab
    if sel.sum() < 3:
        raise SystemExit(f"plot_gmls_slice: only {sel.sum()} points within {slab:g} of the plane")
    xs, us, ps, ks = x[sel], u[sel], p[sel], kind[sel]
    names = "xyz"

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.8), constrained_layout=True)
    tri = mtri.Triangulation(xs[:, i], xs[:, j])
    # no triangles inside a body: a triangle whose three corners are surface points of the same
    # body lies inside that body's section (exact for convex sections); each surface point
    # belongs to the nearest particle centre of the frame (one body if run.h5 has no positions)
    owner = np.zeros(len(xs), dtype=int)
    if centres is not None and len(centres) > 1:
        d = np.linalg.norm(xs[:, None, :] - centres[None, :, :], axis=2)
        owner = np.argmin(d, axis=1)
    t = tri.triangles
    same = (owner[t[:, 0]] == owner[t[:, 1]]) & (owner[t[:, 1]] == owner[t[:, 2]])
    tri.set_mask(np.all(ks[t] == 2, axis=1) & same)
    cs = ax[0].tricontourf(tri, ps, levels=30, cmap="RdBu_r")
    fig.colorbar(cs, ax=ax[0], label="pressure p")
    ax[0].set_title(f"pressure on the slab |{names[k]} - {at:.3g}| <= {slab:.3g}")
    speed = np.hypot(us[:, i], us[:, j])
    q = ax[1].quiver(xs[:, i], xs[:, j], us[:, i], us[:, j], speed, cmap="viridis",
                     angles="xy", scale_units="xy", scale=None, width=0.003)
    fig.colorbar(q, ax=ax[1], label="in-plane speed")
    ax[1].set_title(f"velocity (u_{names[i]}, u_{names[j]})")
    for axx in ax:
        for kk, mk, lab in ((1, "s", "wall points"), (2, "o", "body points")):
            m = ks == kk
            if m.any():
                axx.plot(xs[m, i], xs[m, j], mk, ms=2.5, mfc="none", mec="k", mew=0.5, label=lab)
        axx.set_aspect("equal")
        axx.set_xlabel(names[i])
        axx.set_ylabel(names[j])
    ax[1].legend(loc="upper right", fontsize=7)
    if a.title:
        fig.suptitle(a.title)
    fig.savefig(a.png, dpi=130)
    print(f"plot_gmls_slice: {sel.sum()} of {len(x)} points in the slab, wrote {a.png}")


if __name__ == "__main__":
    main()
