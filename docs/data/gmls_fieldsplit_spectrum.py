#!/usr/bin/python3
"""Dense analysis of the field split on a dumped GMLS Stokes system (docs/gmls_solvers.md,
"Why the field split stalls on the enriched m = 3 scene"; issue 11).

Dump a system with the study program (one rank), then run this on the dump:
    STUDY_DUMP=/tmp/d_m3 build/gmls/bench_gmls_solver_study shear 8 3 stokes prec=ilut
    /usr/bin/python3 docs/data/gmls_fieldsplit_spectrum.py /tmp/d_m3.0
The dump holds "i j a_ij" rows and "b i field rhs x" lines (field 0 velocity, 1 pressure, 2 body,
3 multiplier). As the gmls backend does, the pressure of the first pressure unknown is pinned
(moved into the global unknowns g with the body rows and the multiplier), A is the rest:
K = [A B; C G]. Printed: the smallest singular values of A, A_uu, A_pp; the field shares of A's
smallest singular vectors; and for M_A = A (exact) and M_A = the exact lower field split
[A_uu 0; A_pu A_pp]: the eigenvalues of K P^-1 (P the Schur preconditioner of the bridge,
[M_A B; C G] inverted exactly through S = G - C M_A^-1 B) and full GMRES's iteration count
(no restart), and GMRES(100)'s residual after 300 iterations."""
import sys

import numpy as np


def load(fn):
    ent, info = [], []
    with open(fn) as fh:
        for line in fh:
            if line[0] == "b":
                _, i, f, r, x = line.split()
                info.append((int(f), float(r)))
            else:
                i, j, v = line.split()
                ent.append((int(i), int(j), float(v)))
    n = len(info)
    A = np.zeros((n, n))
    for i, j, v in ent:
        A[i, j] += v
    return A, np.array([t[0] for t in info]), np.array([t[1] for t in info])


def gmres(K, b, pinv, maxit, restart, tol=1e-8):
    """Right-preconditioned GMRES(restart); returns the relative residual after each step."""
    x, hist, bn = np.zeros_like(b), [], np.linalg.norm(b)
    while len(hist) < maxit:
        r = b - K @ x
        beta = np.linalg.norm(r)
        m = min(restart, maxit - len(hist))
        V, H = np.zeros((len(b), m + 1)), np.zeros((m + 1, m))
        V[:, 0] = r / beta
        for j in range(m):
            w = K @ pinv(V[:, j])
            for i in range(j + 1):  # modified Gram-Schmidt
                H[i, j] = V[:, i] @ w
                w -= H[i, j] * V[:, i]
            H[j + 1, j] = np.linalg.norm(w)
            V[:, j + 1] = w / H[j + 1, j]
            e = np.zeros(j + 2)
            e[0] = beta
            y = np.linalg.lstsq(H[: j + 2, : j + 1], e, rcond=None)[0]
            hist.append(np.linalg.norm(H[: j + 2, : j + 1] @ y - e) / bn)
            if hist[-1] < tol:
                break
        x = x + np.column_stack([pinv(V[:, k]) for k in range(j + 1)]) @ y
        if hist[-1] < tol:
            break
    return hist


def main(fn):
    K0, field, rhs = load(fn)
    u = np.where(field == 0)[0]
    p = np.where(field == 1)[0]
    g = np.concatenate([np.where(field >= 2)[0], p[:1]])  # body, multiplier, pinned pressure
    fi = np.concatenate([u, p[1:]])
    order = np.concatenate([fi, g])
    K, b = K0[np.ix_(order, order)], rhs[order]
    nf, nu = len(fi), len(u)
    A, B, C, G = K[:nf, :nf], K[:nf, nf:], K[nf:, :nf], K[nf:, nf:]
    Auu, App, Apu = A[:nu, :nu], A[nu:, nu:], A[nu:, :nu]
    Ua, sa, Vta = np.linalg.svd(A)
    print(f"{fn}: {len(b)} unknowns, A {nf} ({nu} velocity, {nf - nu} pressure)")
    print(f"  singular values of A: smallest {sa[-1]:.2e}, {sa[-2]:.2e}, {sa[-3]:.2e}; largest {sa[0]:.2e}")
    for k in (1, 2):
        v, w = Vta[-k], Ua[:, -k]
        print(f"  singular vector {k}: right (unknowns) pressure share {np.sum(v[nu:] ** 2):.3f}, "
              f"left (rows) velocity share {np.sum(w[:nu] ** 2):.3f}")
    for name, M in (("A_uu", Auu), ("A_pp", App)):
        s = np.linalg.svd(M, compute_uv=False)
        print(f"  singular values of {name}: {s[-1]:.2e} .. {s[0]:.2e}")
    lower = np.block([[Auu, np.zeros((nu, nf - nu))], [Apu, App]])
    for name, MA in (("exact A", A), ("lower field split", lower)):
        MAi = np.linalg.inv(MA)
        W = MAi @ B
        S = G - C @ W

        def pinv(r, MAi=MAi, W=W, S=S):
            y = MAi @ r[:nf]
            z = np.linalg.solve(S, r[nf:] - C @ y)
            return np.concatenate([y - W @ z, z])

        Pm = np.column_stack([pinv(e) for e in np.eye(len(b))])
        lam = np.linalg.eigvals(K @ Pm)
        full = gmres(K, b, pinv, maxit=400, restart=400)
        short = gmres(K, b, pinv, maxit=300, restart=100)
        print(f"  M_A = {name}: eigenvalues of K P^-1: smallest |l| {np.abs(lam).min():.2e}, largest "
              f"{np.abs(lam).max():.2e}, {np.sum(np.abs(lam - 1) > 0.5)} farther than 0.5 from 1; "
              f"full GMRES {len(full)} iterations ({full[-1]:.1e}); GMRES(100) after "
              f"{len(short)}: {short[-1]:.1e}")


if __name__ == "__main__":
    main(sys.argv[1])
