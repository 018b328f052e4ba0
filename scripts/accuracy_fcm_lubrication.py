#!/usr/bin/python3
"""Accuracy against cost of lubrication in the FCM solve (issue 12).

Runs build/fcm/study_lubrication (fcm/lubrication/bench/study_lubrication.c) and writes the
tables of docs/accuracy_cost_fcm_lubrication.md (Markdown on stdout) and its figures
docs/figures/lubrication_*.png. Raw results go to a JSON file (default
/tmp/susp_accuracy_lubrication.json) so that `--replot` redraws without running anything.

Studies (each parameter varied alone from the defaults: cut-off 0.8, 400 table nodes, 200
series terms, lubrication_tol 1e-6, stresslet_tol 1e-6, 3 points per radius):
  pair   two spheres (lambda = 1; the cut-off also at 0.5) in a 12^3 periodic box, gaps
         1e-1..1e-4: error of the relative velocity against the exact two-sphere mobility
         (squeeze, sliding) and of the relative angular velocity (rotation); worst over gaps.
  three  three spheres in a bent chain (gaps 1e-2, 1e-3), random forces and torques: V, Omega
         against the finest run (5 points per radius, tolerances 1e-10, 800 nodes).
  chain  GMRES iterations against the gap (both gaps 1e-1..1e-5).
  shear  two free spheres (lambda = 1) in simple shear, gaps 1e-3..4: Batchelor & Green's A, B
         from the FCM solve and the exact functions, boxes 12^3, 16^3, 24^3.
  phi    random packings of 100 spheres (common/packing.c, min gap 1e-3) at phi = 0.1..0.5:
         iterations, pairs, seconds against the same solve without lubrication (both without
         the stresslet warm start: one cold solve each); and at phi = 0.4 with minimum gaps
         1e-2, 1e-3, 1e-4.

usage: /usr/bin/python3 scripts/accuracy_fcm_lubrication.py [--replot] [--json FILE]
                                                              [--only pair,three,chain,phi,shear]
Run niced on a shared machine; about 10-20 min in all on one loaded core.
"""
import json
import os
import subprocess
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"), "fcm", "study_lubrication")
FIG = os.path.join(ROOT, "docs", "figures")

# (label, option key, values, default value)
SWEEPS = [
    ("cut-off xi_c", "fcm.lubrication_cutoff", ["0.2", "0.4", "0.8", "1.2"], "0.8"),
    ("table nodes", "fcm.lubrication_table_nodes", ["50", "100", "400", "800"], "400"),
    ("series terms", "fcm.lubrication_series_terms", ["30", "60", "100", "200"], "200"),
    ("GMRES tol", "fcm.lubrication_tol", ["1e-2", "1e-4", "1e-6", "1e-8"], "1e-6"),
    ("stresslet tol", "fcm.stresslet_tol", ["1e-2", "1e-4", "1e-6", "1e-8"], "1e-6"),
    ("a/h", "fcm.points_per_radius", ["2", "3", "4"], "3"),
]
REF3 = ["fcm.points_per_radius=5", "fcm.lubrication_tol=1e-10", "fcm.stresslet_tol=1e-10",
        "fcm.lubrication_table_nodes=800"]


def study(*args):
    cmd = ["nice", "-n", "10", BIN] + list(args)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(l) for l in out.splitlines() if l.startswith("{")]


def default_tag(kind, key, v, dflt):
    """The all-defaults run stands for every sweep's default value (one run)."""
    return f"{kind} {SWEEPS[0][1]}={SWEEPS[0][3]}" if v == dflt else f"{kind} {key}={v}"


# ACC_QUICK=1: the pair sweep without these (each pair run is ~2-3 min on the loaded machine)
QUICK_SKIP = {("fcm.lubrication_table_nodes", "100"), ("fcm.lubrication_series_terms", "100"),
              ("fcm.lubrication_tol", "1e-8"), ("fcm.stresslet_tol", "1e-8")}


def run_pair(res):
    quick = os.environ.get("ACC_QUICK") == "1"
    for label, key, values, dflt in SWEEPS:
        for v in values:
            tag = default_tag("pair", key, v, dflt)
            if tag in res or (quick and (key, v) in QUICK_SKIP):
                continue
            k, w = (SWEEPS[0][1], SWEEPS[0][3]) if v == dflt else (key, v)
            lams = "1,0.5" if k == "fcm.lubrication_cutoff" and float(w) <= 1.2 else "1"
            res[tag] = study("pair", f"lambdas={lams}", f"{k}={w}")
            print(tag, "done", file=sys.stderr, flush=True)
            save(res)


def run_three(res):
    if "three ref" not in res:
        res["three ref"] = study("three", "repeats=1", *REF3)
    for label, key, values, dflt in SWEEPS:
        for v in values:
            tag = default_tag("three", key, v, dflt)
            if tag not in res:
                k, w = (SWEEPS[0][1], SWEEPS[0][3]) if v == dflt else (key, v)
                res[tag] = study("three", "repeats=3", f"{k}={w}")
                print(tag, "done", file=sys.stderr, flush=True)
                save(res)


def run_chain_phi(res):
    if "chain" not in res:
        res["chain"] = study("chain", "fcm.lubrication_series_terms=200")
    for phi in ("0.1", "0.2", "0.3", "0.4", "0.5"):
        tag = f"phi {phi}"
        if tag not in res:
            res[tag] = study("packing", "n=100", f"phi={phi}", "min_gap=1e-3", "compare=1",
                             "fcm.stresslet_warm_start=false")
            print(tag, "done", file=sys.stderr, flush=True)
            save(res)
    for g in ("1e-2", "1e-4"):
        tag = f"gap {g}"
        if tag not in res:
            res[tag] = study("packing", "n=100", "phi=0.4", f"min_gap={g}", "compare=1",
                             "fcm.stresslet_warm_start=false")
            save(res)


def run_shear(res):
    # box sizes for the periodic-image scaling; 60 series terms in the backend and 100 in the
    # reference keep each run to ~1 min (the A, B errors change by < 2e-4 relative at 200)
    for L in ("12", "16", "24"):
        tag = f"shear {L}"
        if tag not in res:
            res[tag] = study("shear", "lambdas=1", f"box={L}",
                             "fcm.lubrication_series_terms=60", "ref_terms=100")
            save(res)


JSON = "/tmp/susp_accuracy_lubrication.json"


def save(res):
    with open(JSON, "w") as f:
        json.dump(res, f, indent=1)


def lookup(res, kind, key, v):
    for label, k, values, dflt in SWEEPS:
        if k == key:
            return res.get(default_tag(kind, key, v, dflt))
    return None


def pair_rows(res, key, v):
    rows = lookup(res, "pair", key, v) or []
    out = {}
    for r in rows:
        k = (r["lambda"], r["mode"])
        e = out.setdefault(k, {"err": [], "t": [], "it": [], "setup": r["setup_s"]})
        e["err"].append(r["rel_error"])
        e["t"].append(r["solve_s"])
        e["it"].append(r["gmres"])
    return out


def three_err(res, key, v):
    ref = res["three ref"][0]
    r = lookup(res, "three", key, v)[0]
    Vr, Wr = np.array(ref["V"]), np.array(ref["W"])
    eV = np.abs(np.array(r["V"]) - Vr).max() / np.abs(Vr).max()
    eW = np.abs(np.array(r["W"]) - Wr).max() / np.abs(Wr).max()
    return eV, eW, r


def tables(res):
    print("### Two spheres: worst relative error over gaps 1e-1..1e-4 (lambda = 1)\n")
    print("| parameter | value | squeeze | sliding | rotation | GMRES its | s / solve | "
          "set-up s |")
    print("|---|---|---|---|---|---|---|---|")
    for label, key, values, dflt in SWEEPS:
        for v in values:
            rows = pair_rows(res, key, v)
            if (1.0, "squeeze") not in rows:
                continue
            e = [max(rows[(1.0, m)]["err"]) for m in ("squeeze", "sliding", "rotation")]
            its = [i for m in ("squeeze", "sliding", "rotation") for i in rows[(1.0, m)]["it"]]
            t = np.mean([x for m in ("squeeze", "sliding", "rotation")
                         for x in rows[(1.0, m)]["t"]])
            mark = " (default)" if v == dflt else ""
            print(f"| {label} | {v}{mark} | {e[0]:.2e} | {e[1]:.2e} | {e[2]:.2e} | "
                  f"{min(its)}-{max(its)} | {t:.3f} | {rows[(1.0, 'squeeze')]['setup']:.1f} |")
    print()
    print("### Two spheres, squeeze error per gap (lambda = 1 and 0.5) against the cut-off\n")
    print("| lambda | xi_c | xi = 1e-1 | 1e-2 | 1e-3 | 1e-4 | sliding (worst) | rotation (worst) |")
    print("|---|---|---|---|---|---|---|---|")
    key = "fcm.lubrication_cutoff"
    for lam in (1.0, 0.5):
        for v in SWEEPS[0][2]:
            rows = pair_rows(res, key, v)
            if (lam, "squeeze") not in rows:
                continue
            sq = rows[(lam, "squeeze")]["err"]
            print(f"| {lam:g} | {v} | " + " | ".join(f"{x:.2e}" for x in sq) +
                  f" | {max(rows[(lam, 'sliding')]['err']):.2e} | "
                  f"{max(rows[(lam, 'rotation')]['err']):.2e} |")
    print()
    print("### Three spheres (gaps 1e-2, 1e-3): max error of V and Omega against the finest run\n")
    print("| parameter | value | V error | Omega error | GMRES its | s / solve | set-up s |")
    print("|---|---|---|---|---|---|---|")
    for label, key, values, dflt in SWEEPS:
        for v in values:
            if not lookup(res, "three", key, v):
                continue
            eV, eW, r = three_err(res, key, v)
            mark = " (default)" if v == dflt else ""
            print(f"| {label} | {v}{mark} | {eV:.2e} | {eW:.2e} | {r['gmres']} | "
                  f"{r['solve_s']:.3f} | {r['setup_s']:.1f} |")
    print()
    if "chain" in res:
        print("### GMRES iterations against the gap (three-sphere chain, both gaps equal)\n")
        print("| gap | " + " | ".join(f"{r['gap']:.0e}" for r in res["chain"]) + " |")
        print("|---|" + "---|" * len(res["chain"]))
        print("| GMRES its | " + " | ".join(str(r["gmres"]) for r in res["chain"]) + " |")
        print("| s / solve | " + " | ".join(f"{r['solve_s']:.3f}" for r in res["chain"]) + " |")
        print()
    print("### Random packings of 100 spheres: iterations per solve against phi and the "
          "minimum gap\n")
    print("| phi | min gap | pairs < xi_c | GMRES its | FCM solves | s / solve | s without "
          "lubrication (CG its) | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for tag in ("phi 0.1", "phi 0.2", "phi 0.3", "phi 0.4", "gap 1e-2", "gap 1e-4",
                "phi 0.5"):
        if tag not in res:
            continue
        r = res[tag][0]
        print(f"| {r['phi']:.3f} | {r['min_gap']:.1e} | {r['pairs']} | {r['gmres']} | "
              f"{r['gmres'] + 2} | {r['solve_s']:.3f} | {r['plain_solve_s']:.3f} "
              f"({r['plain_cg']}) | {r['solve_s'] / r['plain_solve_s']:.1f} |")
    print()


def shear_tables(res):
    if "shear 12" not in res:
        return
    print("### Two free spheres in shear (lambda = 1): Batchelor & Green's A and B, FCM against "
          "exact, three box sizes\n")
    print("| xi | r | 1 - A exact | B exact | err 1 - A, L = 12 | 16 | 24 | err B, L = 12 | 16 | "
          "24 | GMRES |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = {L: {round(r["xi"], 6): r for r in res.get(f"shear {L}", [])} for L in (12, 16, 24)}
    for xi in sorted(rows[12]):
        r0 = rows[12][xi]
        e = lambda L, q: (abs(rows[L][xi][q + "_fcm"] - rows[L][xi][q + "_exact"]) /
                          abs((1 - rows[L][xi][q + "_exact"]) if q == "A" else
                              rows[L][xi][q + "_exact"])) if xi in rows[L] else float("nan")
        print(f"| {xi:g} | {r0['r']:.4f} | {1 - r0['A_exact']:.4e} | {r0['B_exact']:.4e} | " +
              " | ".join(f"{e(L, 'A'):.1e}" for L in (12, 16, 24)) + " | " +
              " | ".join(f"{e(L, 'B'):.1e}" for L in (12, 16, 24)) + f" | {r0['gmres']} |")
    print()


def plots(res):
    os.makedirs(FIG, exist_ok=True)
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.5))
    marks = "osD^v<"
    for j, mode in enumerate(("squeeze", "sliding", "rotation")):
        ax = axs[j]
        for i, (label, key, values, dflt) in enumerate(SWEEPS):
            xs, ys = [], []
            for v in values:
                rows = pair_rows(res, key, v)
                if (1.0, mode) in rows:
                    xs.append(np.mean(rows[(1.0, mode)]["t"]))
                    ys.append(max(rows[(1.0, mode)]["err"]))
            if xs:
                ax.loglog(xs, ys, marks[i] + "-", label=label)
                for x, y, v in zip(xs, ys, values):
                    ax.annotate(v, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_title(f"two spheres, lambda = 1: {mode}")
        ax.set_xlabel("seconds per mobility solve")
        ax.set_ylabel("worst relative error, gaps 1e-1..1e-4")
        ax.grid(True, which="both", alpha=0.3)
    axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "lubrication_pair_error_time.png"), dpi=110)
    plt.close(fig)

    if "three ref" in res:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for i, (label, key, values, dflt) in enumerate(SWEEPS):
            xs, ys, vs = [], [], []
            for v in values:
                if lookup(res, "three", key, v):
                    eV, eW, r = three_err(res, key, v)
                    xs.append(r["solve_s"])
                    ys.append(max(eV, eW, 1e-16))
                    vs.append(v)
            if xs:
                ax.loglog(xs, ys, marks[i] + "-", label=label)
                for x, y, v in zip(xs, ys, vs):
                    ax.annotate(v, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_title("three spheres (gaps 1e-2, 1e-3): vs finest run")
        ax.set_xlabel("seconds per mobility solve")
        ax.set_ylabel("max error of V, Omega (relative)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(FIG, "lubrication_three_error_time.png"), dpi=110)
        plt.close(fig)

    if "shear 24" in res:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        rr = res["shear 24"]
        xi = np.array([r["xi"] for r in rr])
        ax.loglog(xi, [1 - r["A_exact"] for r in rr], "k-", label="1 - A exact")
        ax.loglog(xi, [1 - r["A_fcm"] for r in rr], "ko", mfc="none", label="1 - A FCM (L = 24)")
        ax.loglog(xi, [r["B_exact"] for r in rr], "b-", label="B exact")
        ax.loglog(xi, [r["B_fcm"] for r in rr], "bs", mfc="none", label="B FCM (L = 24)")
        x = np.logspace(-3, 0.7, 50)
        r = 2 + x
        ax.loglog(x[x < 0.2], 4.077 * x[x < 0.2], "k:", label="B&G near field 4.077 xi")
        ax.loglog(x, 16 / (3 * r**5) + 10 / (3 * r**8), "b--", label="B&G far field B")
        ax.axvline(0.8, color="grey", lw=0.8)
        ax.set_xlabel("gap xi = r/a - 2 (cut-off 0.8: grey)")
        ax.set_title("free pair in simple shear, lambda = 1")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(FIG, "lubrication_shear_AB.png"), dpi=110)
        plt.close(fig)

    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    if "chain" in res:
        g = [r["gap"] for r in res["chain"]]
        axs[0].semilogx(g, [r["gmres"] for r in res["chain"]], "o-", label="three-sphere chain")
    pk = [res[t][0] for t in ("gap 1e-2", "phi 0.4", "gap 1e-4") if t in res]
    if pk:
        axs[0].semilogx([r["min_gap"] for r in pk], [r["gmres"] for r in pk], "s-",
                        label="100 spheres, phi = 0.4")
    axs[0].set_xlabel("minimum gap (of the mean radius)")
    axs[0].set_ylabel("GMRES iterations per solve")
    axs[0].set_ylim(bottom=0)
    axs[0].grid(True, which="both", alpha=0.3)
    axs[0].legend(fontsize=8)
    ph = [res[t][0] for t in ("phi 0.1", "phi 0.2", "phi 0.3", "phi 0.4", "phi 0.5") if t in res]
    if ph:
        axs[1].plot([r["phi"] for r in ph], [r["gmres"] for r in ph], "o-", label="GMRES its")
        axs[1].plot([r["phi"] for r in ph], [r["solve_s"] / r["plain_solve_s"] for r in ph],
                    "s--", label="time / solve without lubrication")
    axs[1].set_xlabel("phi (100 spheres, min gap 1e-3)")
    axs[1].set_ylim(bottom=0)
    axs[1].grid(True, alpha=0.3)
    axs[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "lubrication_iterations.png"), dpi=110)
    plt.close(fig)


def main():
    global JSON
    args = sys.argv[1:]
    replot = "--replot" in args
    if "--json" in args:
        JSON = args[args.index("--json") + 1]
    only = ["pair", "three", "chain", "phi", "shear"]
    if "--only" in args:
        only = args[args.index("--only") + 1].split(",")
    res = {}
    if os.path.exists(JSON):
        with open(JSON) as f:
            res = json.load(f)
    if not replot:
        if "chain" in only or "phi" in only:
            run_chain_phi(res)
        if "three" in only:
            run_three(res)
        if "pair" in only:
            run_pair(res)
        if "shear" in only:
            run_shear(res)
        save(res)
    tables(res)
    shear_tables(res)
    plots(res)


if __name__ == "__main__":
    main()
