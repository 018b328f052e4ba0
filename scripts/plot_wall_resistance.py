#!/usr/bin/python3
"""Figures for docs/lubrication_wall.md: the exact sphere-wall resistance functions against
their near-wall and far-field forms.

The exact functions are summed here again, independently of fcm/lubrication/wall_exact.c,
from the same published equations (Brenner 1961 eq. 2.19; O'Neill 1964 eqs. 13-27; Dean &
O'Neill 1963 eqs. 18-30; Jeffery 1915), with numpy/scipy (banded solve), so the figure is
also a cross-check of the C code: the script prints both at a few gaps when given the C
values on stdin is not needed; it prints its own values for comparison with the test output.

Usage: /usr/bin/python3 scripts/plot_wall_resistance.py [outdir]   (default docs/figures)
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.linalg import solve_banded  # noqa: E402

SQ2 = math.sqrt(2.0)
ZETA3 = 1.2020569031595942
# order-one constants of the near-wall forms (fcm/lubrication/wall.h)
C_N, C_TT, C_RT, C_RR = 0.971281, 0.954294, -0.192953, 0.370892


def brenner(al):
    n = np.arange(1, int(90 / al) + 3, dtype=np.longdouble)
    al = np.longdouble(al)
    m = 2 * n + 1
    num = 2 * np.sinh(m * al) + m * np.sinh(2 * al)
    den = 4 * np.sinh(0.5 * m * al) ** 2 - (m * np.sinh(al)) ** 2
    ok = (2 * n - 1) * al < 90
    t = n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (num / den - 1)
    return float(4 / 3 * np.sinh(al) * np.sum(t[ok]))


def jeffery(al):
    n = np.arange(1, int(30 / al) + 3, dtype=np.longdouble)
    al = np.longdouble(al)
    return float(np.sum((np.sinh(al) / np.sinh(n * al)) ** 3))


def parallel(al, rot):
    """O'Neill (rot = False: F*, G*) or Dean & O'Neill (rot = True: F, G)."""
    N = int(40 / al) + 40
    n = np.arange(0, N + 3, dtype=float)
    k = (n + 0.5) / np.tanh((n + 0.5) * al) - 1 / np.tanh(al)
    lam = -(np.exp(-(n - 0.5) * al) / (2 * n - 1) - np.exp(-(n + 1.5) * al) / (2 * n + 3)) / SQ2
    i = np.arange(1, N + 1, dtype=float)
    ca = (2 * i - 1) * k[0:N] - (2 * i - 3) * k[1 : N + 1]
    cb = (2 * i + 5) * k[1 : N + 1] - (2 * i + 3) * k[2 : N + 2]
    lower = ca * (i - 1) / (2 * i - 1)
    diag = -ca * i / (2 * i + 1) - cb * (i + 1) / (2 * i + 1)
    upper = cb * (i + 2) / (2 * i + 3)
    ch = lambda x: 1 / np.tanh(x)  # noqa: E731
    sh = np.sinh
    if not rot:
        b = SQ2 * (2 * ch((i + 0.5) * al) - ch((i - 0.5) * al) - ch((i + 1.5) * al))
    else:
        m = 2 * i + 1
        b = m**2 * (math.exp(al) / (2 * i - 1) + math.exp(-al) / (2 * i + 3)) / sh((i + 0.5) * al)
        b = b - (2 * i - 1) / sh((i - 0.5) * al) - (2 * i + 3) / sh((i + 1.5) * al)
        b = -SQ2 * np.exp(-(i + 0.5) * al) / (m * math.sinh(al)) * b
    ab = np.zeros((3, N))
    ab[0, 1:] = upper[:-1]
    ab[1] = diag
    ab[2, :-1] = lower[1:]
    A = np.zeros(N + 3)
    A[1 : N + 1] = solve_banded((1, 1), ab, b)
    nn = n[: N + 1]
    Am = np.concatenate(([0.0], A[0:N]))
    A0, Ap = A[0 : N + 1], A[1 : N + 2]
    B = np.where(nn >= 1, (nn - 1) * Am - (2 * nn + 1) * A0 + (nn + 2) * Ap, 0.0)
    D = -0.5 * (nn - 1) * nn * Am + 0.5 * (nn + 1) * (nn + 2) * Ap
    kk = k[: N + 1]
    C = np.where(nn >= 1, -2 * kk * ((nn - 1) * Am / (2 * nn - 1) - A0 + (nn + 2) * Ap / (2 * nn + 3)), 0.0)
    E = kk * ((nn - 1) * nn * Am / (2 * nn - 1) - (nn + 1) * (nn + 2) * Ap / (2 * nn + 3))
    x0 = (nn + 0.5) * al
    sa, ct = math.sinh(al), 1 / math.tanh(al)
    if not rot:
        E = E + 2 * SQ2 * np.exp(-x0) / np.sinh(x0)
    else:
        ll = lam[: N + 1]
        E = E + (SQ2 * (2 * nn + 1) * np.exp(-x0) - ll / sa) / np.sinh(x0)
        C = C + np.where(nn >= 1, 4 * ll / (sa * np.sinh(x0)), 0.0)
    e = np.exp(-(2 * nn + 1) * al)
    sF = np.sum(E + nn * (nn + 1) * C)
    sG = np.sum((2 + e) * (nn * (nn + 1) * (2 * A0 + C * ct) - (2 * nn + 1 - ct) * E)
                + (2 - e) * (nn * (nn + 1) * B * ct - (2 * nn + 1 - ct) * D))
    if not rot:
        return SQ2 / 6 * sa * sF, sa**2 / (12 * SQ2) * sG
    return -SQ2 / 6 * sa**2 * sF, (1 - sa**3 / (4 * SQ2) * sG) / 3


def exact(d):
    al = math.acosh(1.0 + d)
    ftt, frt = parallel(al, False)
    _, frr = parallel(al, True)
    return np.array([brenner(al), ftt, frt, frr, jeffery(al)])


def near(d):
    lg = math.log(d)
    return np.array([1 / d - 0.2 * lg + C_N, -8 / 15 * lg + C_TT, -0.1 * lg + C_RT,
                     -0.4 * lg + C_RR, ZETA3 + 0.5 * d * lg])


def far(d):
    s = 1 / (1 + d)
    return np.array([1 / (1 - 9 / 8 * s + 0.5 * s**3),
                     1 / (1 - 9 / 16 * s + s**3 / 8 - 45 / 256 * s**4 - s**5 / 16),
                     3 / 32 * s**4, 1 + 5 / 16 * s**3, 1 + s**3 / 8])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs", "figures")
    os.makedirs(out, exist_ok=True)
    ds = np.logspace(-5, 1.5, 80)
    ex = np.array([exact(d) for d in ds])
    ne = np.array([near(d) for d in ds])
    fa = np.array([far(d) for d in ds])
    for d in (1e-3, 0.1, 1.0):
        print("delta %g: f_n f_tt f_rt f_rr f_nr =" % d, " ".join("%.9g" % v for v in exact(d)))
    names = [r"$f_n$ (Brenner)", r"$f_{tt}$ (O'Neill)", r"$f_{rt}$ (O'Neill $G^*$)",
             r"$f_{rr}$ (Dean-O'Neill, corr.)", r"$f_{nr}$ (Jeffery)"]
    fig, axs = plt.subplots(2, 3, figsize=(14, 8.5))
    for k in range(5):
        ax = axs.flat[k]
        ax.loglog(ds, np.abs(ex[:, k]), "k-", lw=2, label="exact series")
        m = ds < 0.3
        ax.loglog(ds[m], np.abs(ne[m, k]), "b--", label="near-wall form")
        m = ds > 0.5
        ax.loglog(ds[m], np.abs(fa[m, k]), "r:", lw=2, label="reflections (far field)")
        ax.set_title(names[k])
        ax.set_xlabel(r"gap $\delta = (h - a)/a$")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    ax = axs.flat[5]
    m = ds < 0.1
    for k, c in zip(range(4), "kbgr"):
        ax.loglog(ds[m], np.abs(ex[m, k] - ne[m, k]), c + "-", label=names[k].split(" ")[0])
    ax.loglog(ds[m], ds[m] * np.log(1 / ds[m]), "k:", label=r"$\delta \ln(1/\delta)$")
    ax.set_title("|exact - near-wall form|")
    ax.set_xlabel(r"$\delta$")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "wall_resistance.png")
    fig.savefig(path, dpi=90)
    print("wrote", path)


if __name__ == "__main__":
    main()
