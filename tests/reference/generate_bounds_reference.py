#!/usr/bin/env python3
"""Independent high-precision reference values for the L1 adaptive-control design
quantities evaluated by the `bounds` tool.

Input (exactly the `bounds` CLI file format):
    A_m (m x m Hurwitz), G (m x m invertible), K_D, lambda_min in (0,1], Gamma,
    Q (m x m symmetric positive definite), theta_b, sigma_b, d_theta, d_sigma.

With lambda_w = lambda_min, a = lambda_w K_D, C(s) = a/(s+a) I:
    H1(s)         = (sI - A_m)^{-1} G (I - C(s)),   h1_l1_norm = ||H1||_L1
    condition     = h1_l1_norm * theta_b < 1
    P             : A_m^T P + P A_m = -Q
    Theta_paper   = 4 (1 + theta_b^2 + sigma_b^2 + lmax(P)/lmin(Q) (theta_b d_theta + sigma_b d_sigma))
    Theta_mimo    = m [(1 - lambda_min)^2 + 4 theta_b^2 + 4 sigma_b^2]
                    + 4 m lmax(P)/lmin(Q) (theta_b d_theta + sigma_b d_sigma)
    bound35       = sqrt(Theta_mimo / (lmin(P) Gamma))          (bound35_paper: Theta_paper)
    c_l1_norm                      = ||C||_L1
    c_over_lambda_l1_norm          = ||C / lambda_w||_L1
    c_phi_inv_over_lambda_l1_norm  = ||C(s) Phi^{-1}(s) / lambda_w||_L1,  Phi^{-1}(s) = G^{-1}(sI - A_m)
        (biproper: A=-aI, B=I, C=-a G^{-1}(aI + A_m), D = a G^{-1}; the feedthrough counts)
    gamma1   = c_l1_norm / (1 - condition_value) * sqrt(Theta_mimo / lmin(P))
    gamma2   = c_over_lambda_l1_norm * theta_b * gamma1 + c_phi_inv_over_lambda_l1_norm * sqrt(Theta_mimo / lmin(P))
    bound42_x = gamma1 / sqrt(Gamma),  bound42_u = gamma2 / sqrt(Gamma)
    (and the *_paper variants with Theta_paper); null when the condition fails.

All L1 norms use the machinery of generate_l1_reference.py (mpmath, exact piecewise
integration between the roots of each impulse-response entry); they are
cross-checked against closed forms (diagonal A_m: every H1 entry is a
two-exponential; C and C Phi^{-1} are first order per channel) and, for
non-diagonal A_m, against scipy quad_vec.  P is solved in mpmath via the
Kronecker/vec form and checked against scipy.  a = lambda_min*K_D is formed exactly
in mpmath from the two binary64 inputs (differs from the binary64 product by
at most half an ulp).

Run:  /usr/bin/python3 tests/reference/generate_bounds_reference.py
"""

import json
import os
import sys
import time

import numpy as np
import scipy.linalg as sla

sys.dont_write_bytecode = True  # do not leave __pycache__ next to the generators
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate_l1_reference as L  # noqa: E402
from generate_l1_reference import mp, mpf, to_float, dump_json, rel  # noqa: E402

REPO = L.REPO
DATA = os.path.join(REPO, "tests", "analysis", "data")
OUT = os.path.join(DATA, "bounds_reference.json")

G_PAPER = [[-3.1, 0.2, 0.4], [0.1, -2.2, 0.05], [0.3, -0.1, -1.4]]


def diag(v):
    return [[float(v[i]) if i == j else 0.0 for j in range(len(v))] for i in range(len(v))]


def cases():
    C = []

    def add(name, desc, A_m, G, K_D, lambda_min, Gamma, Q, theta_b, sigma_b, d_theta, d_sigma):
        inp = dict(A_m=[[float(x) for x in r] for r in A_m], G=[[float(x) for x in r] for r in G],
                   K_D=float(K_D), lambda_min=float(lambda_min), Gamma=float(Gamma),
                   Q=[[float(x) for x in r] for r in Q], theta_b=float(theta_b), sigma_b=float(sigma_b),
                   d_theta=float(d_theta), d_sigma=float(d_sigma))
        C.append(dict(name=name, description=desc, input=inp))

    add("scalar", "m=1: A_m=-2, G=1.5, K_D=20, lambda_min=0.5 (a=10 > omega=2)",
        [[-2.0]], [[1.5]], 20, 0.5, 400, [[2.0]], 0.3, 0.2, 0.1, 0.5)
    add("paper3", "paper-like 3 channels: A_m=-diag(8,10,5), a=0.6*20=12 > all omega_i",
        diag([-8, -10, -5]), G_PAPER, 20, 0.6, 400, diag([2, 5, 10]), 0.5, 0.3, 0.2, 1.0)
    add("nondiag_Am", "non-diagonal Hurwitz A_m (eigenvalues -5.13+-1.04i, -2.73), full G, non-diagonal Q, a=8",
        [[-4.0, 1.5, 0.0], [-1.0, -6.0, 2.0], [0.5, 0.0, -3.0]],
        [[2.0, 0.3, 0.0], [0.1, 1.5, -0.2], [0.0, 0.4, 1.2]], 10, 0.8, 1000,
        [[3.0, 0.5, 0.0], [0.5, 2.0, 0.2], [0.0, 0.2, 1.0]], 0.4, 0.1, 0.3, 0.2)
    add("condition_fails", "paper3 with theta_b=5: ||H1||_L1 theta_b > 1, gamma/bound42 are null",
        diag([-8, -10, -5]), G_PAPER, 20, 0.6, 400, diag([2, 5, 10]), 5.0, 0.3, 0.2, 1.0)
    add("omega_gt_a", "A_m=-diag(8,10,5), K_D=5, lambda_min=0.6: a=3 < all omega_i",
        diag([-8, -10, -5]), G_PAPER, 5, 0.6, 400, diag([2, 5, 10]), 0.5, 0.3, 0.2, 1.0)
    add("omega_lt_a", "A_m=-diag(2,3,1.5), K_D=20, lambda_min=0.75: a=15 > all omega_i",
        diag([-2, -3, -1.5]), G_PAPER, 20, 0.75, 250, diag([1, 1, 1]), 0.2, 0.4, 0.5, 0.25)
    add("omega_mixed", "A_m=-diag(8,10,5), K_D=10, lambda_min=0.7: a=7 between omega_i (5 < 7 < 8, 10)",
        diag([-8, -10, -5]), G_PAPER, 10, 0.7, 400, diag([2, 5, 10]), 0.5, 0.3, 0.2, 1.0)
    add("two_channel", "m=2, coupled A_m (complex eigenvalues -1.5+-1.96i), lambda_min=1",
        [[-1.0, 2.0], [-2.0, -2.0]], [[1.0, 0.5], [-0.25, 2.0]], 30, 1.0, 2000,
        [[1.0, 0.0], [0.0, 4.0]], 0.25, 0.5, 0.1, 0.3)
    return C


def blocks_h1(Am, G, a):
    m = Am.rows
    A = mp.zeros(2 * m, 2 * m)
    B = mp.zeros(2 * m, m)
    C = mp.zeros(m, 2 * m)
    D = mp.zeros(m, m)
    for i in range(m):
        A[i, i] = -a                       # A_f = -a I
        B[i, i] = 1                        # B_f = I
        C[i, m + i] = 1                    # y = x_m
        for j in range(m):
            A[m + i, j] = G[i, j] * (-a)   # G C_f, C_f = -a I
            A[m + i, m + j] = Am[i, j]
            B[m + i, j] = G[i, j]          # G D_f, D_f = I
    return A, B, C, D


def first_order_bank(a, Cm, Dm):
    """A = -aI, B = I, given C, D (m x m)."""
    m = Cm.rows
    return -a * mp.eye(m), mp.eye(m), Cm, Dm


def sym_eigs(M):
    if M.rows == 1:
        return [M[0, 0]]
    E = mp.eigsy(M, eigvals_only=True)
    return sorted(E[k] for k in range(E.rows))


def is_diagonal(M):
    return all(M[i, j] == 0 for i in range(M.rows) for j in range(M.cols) if i != j)


def evaluate(case, a_binary64=False):
    inp = case["input"]
    Am, G, Q = L.mpmat(inp["A_m"]), L.mpmat(inp["G"]), L.mpmat(inp["Q"])
    m = Am.rows
    K_D, lam = mpf(inp["K_D"]), mpf(inp["lambda_min"])
    Gamma = mpf(inp["Gamma"])
    th, sg, dth, dsg = (mpf(inp[k]) for k in ("theta_b", "sigma_b", "d_theta", "d_sigma"))
    # exact product of the two binary64 inputs (a_binary64: the rounded binary64 product instead)
    a = mpf(inp["lambda_min"] * inp["K_D"]) if a_binary64 else lam * K_D
    checks = []

    # input validation
    evA = mp.eig(Am, left=False, right=False) if m > 1 else [Am[0, 0]]
    assert all(mp.re(e) < 0 for e in evA), "A_m not Hurwitz"
    assert all(abs(e + a) > mpf(10) ** -20 for e in evA), "eig(A_m) = -a (Jordan block in H1)"
    assert all(Q[i, j] == Q[j, i] for i in range(m) for j in range(m)), "Q not symmetric"
    Ginv = mp.inverse(G)

    # H1
    A1, B1, C1, D1 = blocks_h1(Am, G, a)
    r1 = L.l1_norms(A1, B1, C1, D1)
    h1 = r1["l1"]
    if is_diagonal(Am):
        worst = mpf(0)
        for i in range(m):
            w = -Am[i, i]
            for j in range(m):
                g = G[i, j]
                cf = L.l1_two_exp(-g * w / (a - w), w, g * a / (a - w), a)
                worst = max(worst, rel(r1["entries"][i, j], cf))
        checks.append(("H1 entries vs two-exponential closed form", worst, worst < mpf(10) ** -25))
    qv, _ = L.quad_check(A1, B1, C1, D1, r1)
    ent = np.array([[float(r1["entries"][i, j]) for j in range(m)] for i in range(m)])
    qd = float(np.max(np.abs(qv - ent)) / float(h1))
    checks.append(("H1 entries vs scipy quad_vec(|C expm(At) B|), double", qd, qd < 1e-9))
    cond_val = h1 * th
    cond_met = bool(cond_val < 1)

    # Lyapunov
    P = L.lyap_kron(Am.T, Q)           # A_m^T P + P A_m + Q = 0
    P = (P + P.T) / 2
    resP = L.mp_max_abs(Am.T * P + P * Am + Q) / L.mp_max_abs(Q)
    Pn = sla.solve_continuous_lyapunov(np.array(inp["A_m"]).T, -np.array(inp["Q"]))
    dP = float(np.max(np.abs(Pn - np.array(L.mp_to_list(P)))) / float(L.mp_max_abs(P)))
    checks.append(("P: Lyapunov residual (mp)", resP, resP < mpf(10) ** -40))
    checks.append(("P vs scipy solve_continuous_lyapunov", dP, dP < 1e-12))
    eP = sym_eigs(P)
    eQ = sym_eigs(Q)
    lminP, lmaxP, lminQ = eP[0], eP[-1], eQ[0]
    assert lminQ > 0 and lminP > 0

    ratio = lmaxP / lminQ
    Theta_paper = 4 * (1 + th ** 2 + sg ** 2 + ratio * (th * dth + sg * dsg))
    Theta_mimo = m * ((1 - lam) ** 2 + 4 * th ** 2 + 4 * sg ** 2) + 4 * m * ratio * (th * dth + sg * dsg)
    bound35 = mp.sqrt(Theta_mimo / (lminP * Gamma))
    bound35_paper = mp.sqrt(Theta_paper / (lminP * Gamma))

    # C, C/lambda, C Phi^{-1}/lambda
    Ab, Bb, Cb, Db = first_order_bank(a, a * mp.eye(m), mp.zeros(m, m))
    c_l1 = L.l1_norms(Ab, Bb, Cb, Db)["l1"]
    Ab, Bb, Cb, Db = first_order_bank(a, (a / lam) * mp.eye(m), mp.zeros(m, m))
    c_lam = L.l1_norms(Ab, Bb, Cb, Db)["l1"]
    Ccp = -(a / lam) * Ginv * (a * mp.eye(m) + Am)
    Dcp = (a / lam) * Ginv
    Ab, Bb, Cb, Db = first_order_bank(a, Ccp, Dcp)
    rcp = L.l1_norms(Ab, Bb, Cb, Db)
    c_phi = rcp["l1"]
    # closed forms: each channel is first order, ||d + c/(s+a)||_L1 = |d| + |c|/a
    cf_c = mpf(1)
    cf_lam = 1 / lam
    X = Ginv * (a * mp.eye(m) + Am)
    # impulse response a G^-1 delta - a X e^{-at}, X = G^-1 (aI + A_m): entry = a|G^-1_ij| + |X_ij|
    cf_phi = max(sum(a * abs(Ginv[i, j]) + abs(X[i, j]) for j in range(m)) for i in range(m)) / lam
    if is_diagonal(Am):
        # equivalently (G^-1)_ij a (s + w_j)/(s + a):  |G^-1_ij| (a + |a - w_j|)
        cf2 = max(sum(abs(Ginv[i, j]) * (a + abs(a + Am[j, j])) for j in range(m)) for i in range(m)) / lam
        checks.append(("||C Phi^-1/lambda||_L1 vs diagonal closed form", rel(c_phi, cf2),
                       rel(c_phi, cf2) < mpf(10) ** -25))
    checks.append(("||C||_L1 vs 1", rel(c_l1, cf_c), rel(c_l1, cf_c) < mpf(10) ** -25))
    checks.append(("||C/lambda||_L1 vs 1/lambda", rel(c_lam, cf_lam), rel(c_lam, cf_lam) < mpf(10) ** -25))
    checks.append(("||C Phi^-1/lambda||_L1 vs closed form", rel(c_phi, cf_phi), rel(c_phi, cf_phi) < mpf(10) ** -25))
    # cross-check C Phi^{-1} against the transfer function a/(s+a) G^{-1}(sI - A_m) at a test point
    s0 = mp.mpc(0.37, 1.3) * (1 + a)
    Hss = Dcp + Ccp * (1 / (s0 + a))
    Htf = (a / (s0 + a)) * Ginv * (s0 * mp.eye(m) - Am) / lam
    dtf = L.mp_max_abs(Hss - Htf) / L.mp_max_abs(Htf)
    checks.append(("C Phi^-1 realisation vs transfer function", dtf, dtf < mpf(10) ** -40))

    exp = dict(h1_l1_norm=h1, condition_value=cond_val, condition_met=cond_met, P=P,
               lambda_min_P=lminP, lambda_max_P=lmaxP, lambda_min_Q=lminQ,
               Theta_paper=Theta_paper, Theta_mimo=Theta_mimo, bound35=bound35, bound35_paper=bound35_paper,
               c_l1_norm=c_l1, c_over_lambda_l1_norm=c_lam, c_phi_inv_over_lambda_l1_norm=c_phi)
    for tag, Th in (("", Theta_mimo), ("_paper", Theta_paper)):
        if cond_met:
            g1 = c_l1 / (1 - cond_val) * mp.sqrt(Th / lminP)
            g2 = c_lam * th * g1 + c_phi * mp.sqrt(Th / lminP)
            exp["gamma1" + tag], exp["gamma2" + tag] = g1, g2
            exp["bound42_x" + tag], exp["bound42_u" + tag] = g1 / mp.sqrt(Gamma), g2 / mp.sqrt(Gamma)
        else:
            for k in ("gamma1", "gamma2", "bound42_x", "bound42_u"):
                exp[k + tag] = None
    order = ["h1_l1_norm", "condition_value", "condition_met", "P", "lambda_min_P", "lambda_max_P",
             "lambda_min_Q", "Theta_paper", "Theta_mimo", "bound35", "bound35_paper", "c_l1_norm",
             "c_over_lambda_l1_norm", "c_phi_inv_over_lambda_l1_norm", "gamma1", "gamma2", "bound42_x",
             "bound42_u", "gamma1_paper", "gamma2_paper", "bound42_x_paper", "bound42_u_paper"]
    out = {}
    for k in order:
        v = exp[k]
        if v is None or isinstance(v, bool):
            out[k] = v
        elif isinstance(v, mp.matrix):
            out[k] = L.mp_to_list(v)
        else:
            out[k] = to_float(v)
    extra = dict(a=a, h1_entries=r1["entries"], h1_roots=r1["roots"], hp={k: exp[k] for k in order
                 if exp[k] is not None and not isinstance(exp[k], (bool, mp.matrix))})
    return out, checks, extra


def main():
    t0 = time.time()
    os.makedirs(DATA, exist_ok=True)
    out_cases = []
    all_ok = True
    report = []
    for case in cases():
        tc = time.time()
        expd, checks, extra = evaluate(case)
        out_cases.append(dict(name=case["name"], description=case["description"], input=case["input"],
                              expected=expd))
        with open(os.path.join(DATA, "bounds_case_%s.json" % case["name"]), "w") as f:
            f.write(dump_json(case["input"]) + "\n")
        # sensitivity to forming a = lambda_min*K_D in binary64 instead of exactly
        exp64, _, _ = evaluate(case, a_binary64=True)
        d64 = 0.0
        for k, v in expd.items():
            if isinstance(v, float) and v != 0:
                d64 = max(d64, abs(exp64[k] - v) / abs(v))
        extra["a_binary64_reldiff"] = d64
        report.append((case, expd, checks, extra, time.time() - tc))
        all_ok &= all(c[2] for c in checks)
    doc = {"generator": "tests/reference/generate_bounds_reference.py",
           "method": ("mpmath (dps=50) from the exact binary64 inputs; a = lambda_min*K_D formed exactly; "
                      "L1 norms by exact piecewise integration of the impulse-response entries between their "
                      "roots (machinery of generate_l1_reference.py), H1 realised as the series connection "
                      "[[-aI,0],[-aG,A_m]], [[I],[G]], [[0,I]], 0; C Phi^{-1}/lambda as A=-aI, B=I, "
                      "C=-(a/lambda)G^{-1}(aI+A_m), D=(a/lambda)G^{-1} (feedthrough counted); P from the "
                      "Kronecker form of A_m^T P + P A_m = -Q; eigenvalues by mp.eigsy. Theta_mimo uses "
                      "(1 - lambda_min)^2 with lambda_min the input actuator-effectiveness bound. Cross-checked "
                      "against closed forms and scipy."),
           "cases": out_cases}
    with open(OUT, "w") as f:
        f.write(dump_json(doc) + "\n")
    json.load(open(OUT))

    keys = ["h1_l1_norm", "condition_value", "lambda_min_P", "lambda_max_P", "lambda_min_Q", "Theta_paper",
            "Theta_mimo", "bound35", "bound35_paper", "c_l1_norm", "c_over_lambda_l1_norm",
            "c_phi_inv_over_lambda_l1_norm", "gamma1", "gamma2", "bound42_x", "bound42_u", "gamma1_paper",
            "gamma2_paper", "bound42_x_paper", "bound42_u_paper"]
    for case, expd, checks, extra, dt in report:
        print("== %s: %s  (a = %s, %.1fs)" % (case["name"], case["description"], L.mp_str(extra["a"], 20), dt))
        for k in keys:
            v = extra["hp"].get(k)
            print("   %-32s %s" % (k, "null" if v is None else L.mp_str(v, 20)))
        print("   %-32s %s" % ("condition_met", expd["condition_met"]))
        print("   %-32s %s" % ("H1 sign changes per entry", extra["h1_roots"]))
        print("   %-32s %.1e (max rel. change of the expected doubles if a = fl(lambda_min*K_D))"
              % ("a_binary64 sensitivity", extra["a_binary64_reldiff"]))
        for label, val, ok in checks:
            print("   check %-52s %.1e  %s" % (label, float(val), "OK" if ok else "FAIL"))
    print()
    print("wrote %s and %d bounds_case_*.json in %.1f s" % (os.path.relpath(OUT, REPO), len(report), time.time() - t0))
    print("ALL SELF-CHECKS PASSED" if all_ok else "SOME SELF-CHECKS FAILED")
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
