#!/usr/bin/python3
"""Figure of cross-validation study 3 (docs/cross_validation.md): relative error of the squeeze
mobility against the exact two-sphere value, against the gap, for FCM (closed form, solver),
FCM with lubrication and GMLS, from the study3.json files that scripts/crossval_two_spheres
writes. Usage: scripts/plot_crossval_two_spheres.py OUT.png STUDY3.json [STUDY3_L24.json]"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, files = sys.argv[1], sys.argv[2:]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, lam in zip(axes, (1.0, 0.5)):
        for k, path in enumerate(files):
            rows = [r for r in json.load(open(path)) if r["lambda"] == lam]
            L = rows[0]["box"]
            gaps = [r["gap"] for r in rows]

            def err(key):
                return [abs(r[key] / r["G_exact"] - 1) for r in rows]

            if k == 0:
                ax.loglog(gaps, err("G_fcm_closed_form"), "k--", label="FCM closed form (unbounded)")
            ax.loglog(gaps, err("G_fcm"), "o-" if k == 0 else "o:", label=f"FCM, L = {L:g}")
            ax.loglog(gaps, err("G_fcm_lub"), "s-" if k == 0 else "s:", label=f"FCM + lubrication, L = {L:g}")
            for r in rows:
                for g in r.get("gmls", []):
                    ax.loglog([r["gap"]], [abs(g["G"] / r["G_exact"] - 1)], "r^", ms=8,
                              label=f"GMLS, L = {g['box']:g}, a/h = {g['a_over_h']:g}")
        ax.axvline(0.8, color="0.6", lw=0.8)
        ax.text(0.82, 2e-5, "lubrication cut-off", fontsize=7, color="0.4")
        ax.set_xlabel("gap xi = (r - a1 - a2) / abar")
        ax.set_title(f"lambda = {lam:g}")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|G / G_exact - 1| (squeeze mobility)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
