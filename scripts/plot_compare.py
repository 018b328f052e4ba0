#!/usr/bin/python3
"""Plot a compare.json of `susp compare` (issue 14): per-body difference against the gap to the
nearest neighbour or wall, one panel per quantity (velocity, angular velocity, stresslet), one
marker set per pair of runs. Usage: scripts/plot_compare.py DIR/compare.json [OUT.png]
(default: compare.png next to the JSON). Differences are rel_i = |q_A,i - q_B,i| / scale (scale:
the largest |q| of the pair over the bodies; docs/cross_validation.md)."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(path) or ".", "compare.png")
    with open(path) as f:
        d = json.load(f)
    gaps = [b["gap_over_radius"] for b in d["bodies"]]
    quantities = ["velocity", "angular_velocity", "stresslet"]
    present = [q for q in quantities if any(p.get(q) for p in d["pairs"])]
    if not present:
        sys.exit("compare.json has no pairs to plot")
    fig, axes = plt.subplots(1, len(present), figsize=(4.5 * len(present), 3.8), squeeze=False)
    for ax, q in zip(axes[0], present):
        for p in d["pairs"]:
            s = p.get(q)
            if not s:
                continue
            pts = [(g, r) for g, r in zip(gaps, s["rel"]) if g is not None and r is not None and r > 0]
            if not pts:
                continue
            label = f'{p["a"]} vs {p["b"]}' + ("" if p["same_problem"] else " (different problems)")
            ax.loglog([x for x, _ in pts], [y for _, y in pts], "o", ms=4, label=label)
        ax.set_xlabel("gap / radius (nearest body, image or wall)")
        ax.set_ylabel(f"|difference| / scale: {q}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(os.path.basename(d["case"]) + f' ({d["particles"]} bodies)', fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
