#!/usr/bin/python3
"""Draw docs/figures/architecture.png: the layers and folders of susp and how a call flows
from a case file to a backend. Run: /usr/bin/python3 scripts/plot_architecture.py"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "docs", "figures", "architecture.png")


def box(ax, x, y, w, h, title, body, color):
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                fc=color, ec="0.25", lw=1.2))
    ax.text(x + 0.12, y + h - 0.12, title, ha="left", va="top", fontsize=10.5, weight="bold",
            family="monospace")
    ax.text(x + 0.12, y + h - 0.48, body, ha="left", va="top", fontsize=8.2, family="monospace",
            linespacing=1.35)


def arrow(ax, p, q, text="", dx=0.0, dy=0.0, ha="center"):
    ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=14, lw=1.3, color="0.15"))
    if text:
        ax.text((p[0] + q[0]) / 2 + dx, (p[1] + q[1]) / 2 + dy, text, fontsize=7.8, style="italic",
                color="0.15", va="center", ha=ha)


fig, ax = plt.subplots(figsize=(12, 8.6))
ax.set_xlim(0, 12)
ax.set_ylim(0, 8.6)
ax.axis("off")

box(ax, 0.2, 6.55, 3.3, 1.45, "cases/*.ini  --set",
    "[scene] backend = fcm\n[scene] effects = ...\n[domain] [flow] [particles]\n[contact] [time] [output]",
    "#f3f3f3")
box(ax, 4.0, 6.2, 3.9, 1.8, "app/  (the susp program)",
    "main.c       subcommand dispatch\napp_setup.c  options -> scene ->\n             registry row -> check\ncmd_run.c    setup, time loop\nrun_io.c     outputs, checkpoints",
    "#fde9c9")
box(ax, 8.4, 6.2, 3.4, 1.8, "common/backend_registry.c",
    "THE backend list (X-macro)\nself | fcm periodic |\nfcm channel | gmls | toy\nlibrary susp_registry,\nlinked after the backends",
    "#f9d4d4")

box(ax, 0.2, 2.35, 7.7, 3.45, "common/  (the shared layer, library susp_common)",
    "options.c    typed key tables, case file + --set, unused-key warnings\n"
    "scene.c      effects list, domain, flow, particles, contact, time\n"
    "backend.c    FRONT END: susp_backend_check / setup / mobility /\n"
    "             write_fields / warm_start_get / warm_start_set / destroy\n"
    "             (argument checks, timers backend.<phase>, not converged -> exit 3)\n"
    "             + the free-draining self backend\n"
    "integrate.c  loads (contact + external) -> front end mobility -> AB3 update\n"
    "contact.c neighbor.c packing.c diagnostics.c output.c h5io.c checkpoint.c\n"
    "error.c      one macro list of error codes (exit 0/1/2/3)",
    "#dbe8f7")

box(ax, 8.4, 3.75, 3.4, 2.05, "fcm/  (library susp_fcm)",
    "fcm_backend(): periodic box\n  (FFTW) and channel\n  (Fourier x Chebyshev)\nstresslet PCG, envelopes,\nresistance functions",
    "#dff2dc")
box(ax, 8.4, 2.35, 3.4, 1.2, "gmls/  (library susp_gmls)",
    "GMLS operators; Stokes\nbackend: not built yet", "#eeeeee")

box(ax, 0.2, 0.25, 5.2, 1.7, "tests/",
    "unit/ validation/ stability/ mpi/ slow/ cli/\nconformance/  one ctest per registry row,\n"
    "  1 and 2 ranks; toy_backend.c (test only)", "#ece3f5")
box(ax, 5.8, 0.25, 6.0, 1.7, "outputs",
    "run.h5 + run.xdmf   particles, diagnostics\nfields.xdmf         backend grid fields\n"
    "summary.json        effects, timers, solver\ncheckpoint.h5       state + backend warm start",
    "#f3f3f3")

arrow(ax, (3.5, 7.2), (4.0, 7.2), "read", dy=0.16)
arrow(ax, (7.9, 7.3), (8.4, 7.3), "select", dy=0.16)
arrow(ax, (5.9, 6.2), (5.9, 5.8), "scene; calls the front end", dx=0.1, ha="left")
arrow(ax, (7.9, 4.7), (8.4, 4.7), "ops", dy=0.16)
arrow(ax, (10.1, 6.2), (10.1, 5.8), "getters", dx=0.1, ha="left")
arrow(ax, (2.8, 2.35), (2.8, 1.95), "link", dx=0.1, ha="left")
arrow(ax, (7.0, 2.35), (8.2, 1.95), "write", dx=0.15, ha="left")

ax.text(6.0, 8.5, "susp: one shared layer, backends behind one front end and one registry",
        ha="center", va="top", fontsize=12.5, weight="bold")
fig.tight_layout()
fig.savefig(OUT, dpi=110)
print("wrote", os.path.normpath(OUT))
