#!/usr/bin/env python3
"""Independent high-precision reference data for the L1 (peak-to-peak) norm of
stable LTI systems.

    H(s) = D + C (sI - A)^{-1} B,   h(t) = D delta(t) + C e^{At} B
    entry_norms[i][j] = |D_ij| + int_0^inf |(C e^{At} B)_ij| dt
    row_norms[i]      = sum_j entry_norms[i][j]
    l1_norm           = max_i row_norms[i]

Method (independent of any matrix-exponential time stepper):
  * everything is done in mpmath with mp.dps = 50, starting from the *exact*
    binary64 values stored in the JSON (mpf(float) is exact);
  * A = V diag(lambda) V^{-1} via mp.eig; numerically coincident eigenvalues
    of a semisimple eigenvalue are grouped and their spectral projectors
    summed, giving the residues R_k = C P_k B so that
    C e^{At} B = sum_k R_k e^{lambda_k t}.  The partial-fraction expansion is
    verified against C (sI-A)^{-1} B at n+3 complex points (rel. err < 1e-30)
    and against mp.expm at a few times.  The only defective case (a 2x2
    Jordan block, zeta = 1) uses the exact form e^{lambda t}(c0 + c1 t);
  * every sign change of h_ij on [0, T] is located: h and h' are sampled on
    a graded grid (step = 0.05 / max|lambda_k| over the modes that are still
    non-negligible, i.e. > 1e-32 of the dominant one, at that time) in
    binary64 with a rigorous-ish error bound; samples whose sign is not
    certain in double are re-evaluated in mpmath.  Brackets are formed from
    sign changes of h, and additionally from every sign change of h' (a local
    extremum between two samples is located and h evaluated there, so a pair
    of close roots between two samples is not missed).  Each root is refined
    by a safeguarded Newton/bisection iteration in mpmath;
  * |h| is integrated exactly between consecutive roots with the closed-form
    antiderivative F(t) = sum_k R_k/lambda_k e^{lambda_k t}, a second order
    Taylor correction of F is applied at each Newton-refined root;
  * T is chosen such that the analytic tail bound
    sum_k |R_k| e^{Re(lambda_k) T} / |Re(lambda_k)| is < 1e-26 of the integral.
  * H-infinity norm: dense frequency grid (log grid + fine grids around every
    |Im lambda| and |lambda|) in numpy, local maximisation (scipy bounded
    Brent) and a final parabolic refinement evaluated in mpmath.
  * Hankel singular values: controllability/observability Gramians from the
    Lyapunov equations, solved in mpmath (Kronecker/vec for n <= 6, modal
    formula X_ij = -(W B B^H W^H)_ij/(lambda_i + conj(lambda_j)) otherwise),
    sqrt(eig(P Q)).
  * Cross-checks: closed forms (first order, second order, two-exponential
    entries of the H1-shaped system), scipy.integrate.quad_vec of
    |C expm(At) B| (double precision, completely different code path),
    scipy's Lyapunov solver for the Gramians.

Run:  /usr/bin/python3 tests/reference/generate_l1_reference.py
"""

import json
import math
import os
import sys
import time

import numpy as np
import scipy.integrate as sint
import scipy.linalg as sla
import scipy.optimize as sopt
from mpmath import mp, mpf, mpc

DPS = 50
mp.dps = DPS

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
OUT_L1 = os.path.join(REPO, "tests", "lti", "data", "l1_reference.json")

GRID_C = 0.05          # sampling step = GRID_C / max|lambda| of the active modes
ACTIVE_THR = 1e-32     # a mode is inactive once it is < ACTIVE_THR * dominant mode
TAIL_REL = 1e-26       # tail bound relative to the integral
DBL_ERR = 1e-13        # conservative relative error factor of the binary64 sampling
MAX_GRID = 4_000_000


# --------------------------------------------------------------------------
# small helpers
# --------------------------------------------------------------------------
def to_float(x):
    """Correctly rounded binary64 of an mpf (float(mpf) truncates)."""
    x = mp.re(x) if isinstance(x, mpc) else x
    if x == 0:
        return 0.0
    return float(mp.nstr(x, 40, strip_zeros=False))


def mpmat(M):
    """Exact conversion of a nested list of doubles (or mp numbers)."""
    return mp.matrix([[x if isinstance(x, (mpf, mpc)) else mpf(float(x)) for x in row] for row in M])


def mp_to_list(M):
    return [[to_float(M[i, j]) for j in range(M.cols)] for i in range(M.rows)]


def sgn(x):
    return 1 if x > 0 else (-1 if x < 0 else 0)


def mp_max_abs(M):
    return max([abs(M[i, j]) for i in range(M.rows) for j in range(M.cols)] + [mpf(0)])


def mp_solve(M, Bm):
    """M^{-1} Bm for a matrix right-hand side (column by column LU solves)."""
    X = mp.zeros(M.rows, Bm.cols)
    for j in range(Bm.cols):
        b = mp.matrix([Bm[i, j] for i in range(Bm.rows)])
        x = mp.lu_solve(M, b)
        for i in range(M.rows):
            X[i, j] = x[i]
    return X


def mat_is_zero(M):
    return all(M[i, j] == 0 for i in range(M.rows) for j in range(M.cols))


# --------------------------------------------------------------------------
# modal decomposition
# --------------------------------------------------------------------------
class ModalDecomposition:
    """C e^{At} B = sum_k R_k e^{lambda_k t}  (A diagonalisable, real)."""

    def __init__(self, A, B, C):
        n = A.rows
        self.n, self.m, self.p = n, B.cols, C.rows
        E, V = mp.eig(A)
        W = mp.inverse(V)
        self.V, self.W = V, W
        self.cond_V = mp.norm(V, 1) * mp.norm(W, 1)
        lam = [E[k] for k in range(n)]
        lam_scale = max(abs(l) for l in lam)
        tol = mpf(10) ** (-(2 * DPS) // 3) * (1 + lam_scale) * self.cond_V
        # cluster numerically coincident eigenvalues (semisimple multiple ones)
        used = [False] * n
        clusters = []
        for i in range(n):
            if used[i]:
                continue
            cl = [i]
            used[i] = True
            for j in range(i + 1, n):
                if not used[j] and abs(lam[j] - lam[i]) < tol:
                    cl.append(j)
                    used[j] = True
            clusters.append(cl)
        CV = C * V
        WB = W * B
        poles, res = [], []
        for cl in clusters:
            l = sum(lam[k] for k in cl) / len(cl)
            R = mp.zeros(self.p, self.m)
            for k in cl:
                for i in range(self.p):
                    for j in range(self.m):
                        R[i, j] += CV[i, k] * WB[k, j]
            poles.append(l)
            res.append(R)
        self.multiplicity = [len(cl) for cl in clusters]
        self.poles_all, self.res_all = poles, res
        # real / conjugate-pair classification
        im_tol = mpf(10) ** (-30) * (1 + lam_scale)
        self.modes = []   # (lam, coef matrix, is_real); pairs stored once with coef 2R
        for l, R in zip(poles, res):
            if abs(mp.im(l)) <= im_tol:
                Rr = mp.matrix(self.p, self.m)
                for i in range(self.p):
                    for j in range(self.m):
                        Rr[i, j] = mp.re(R[i, j])
                self.modes.append((mp.re(l), Rr, True))
            elif mp.im(l) > 0:
                # find partner
                partner = [k for k, l2 in enumerate(poles) if abs(l2 - mp.conj(l)) <= im_tol * 10 ** 5]
                if len(partner) != 1:
                    raise RuntimeError("complex eigenvalue without conjugate partner")
                self.modes.append((l, 2 * R, False))
            else:
                partner = [k for k, l2 in enumerate(poles) if abs(l2 - mp.conj(l)) <= im_tol * 10 ** 5]
                if len(partner) != 1:
                    raise RuntimeError("complex eigenvalue without conjugate partner")
        self.A, self.B, self.C = A, B, C

    def max_residue(self):
        return max(mp_max_abs(R) for (_, R, _) in self.modes)

    def transfer(self, s):
        H = mp.zeros(self.p, self.m)
        for l, R in zip(self.poles_all, self.res_all):
            H += R * (1 / (s - l))
        return H

    def validate(self):
        """Partial fractions vs resolvent at n+3 points, and vs mp.expm."""
        n = self.n
        scale = max(abs(l) for l in self.poles_all)
        worst = mpf(0)
        for q in range(n + 3):
            s = scale * mpc(0.3 + 0.17 * q, (-1) ** q * (0.1 + 0.37 * q))
            X = mp_solve(s * mp.eye(n) - self.A, self.B)
            Href = self.C * X
            Hpf = self.transfer(s)
            err = mp_max_abs(Href - Hpf) / (mp_max_abs(Href) + mpf(10) ** -40)
            worst = max(worst, err)
        # time domain
        werr = mpf(0)
        rscale = sum(mp_max_abs(R) for R in self.res_all)
        for t in [mpf(0), mpf(0.7) / scale, mpf(3.1) / min(abs(mp.re(l)) for l in self.poles_all)]:
            Eref = self.C * mp.expm(self.A * t) * self.B
            Epf = mp.zeros(self.p, self.m)
            for l, R in zip(self.poles_all, self.res_all):
                Epf += R * mp.exp(l * t)
            err = mp_max_abs(Eref - Epf) / (mp_max_abs(Eref) + rscale)
            werr = max(werr, err)
        return worst, werr

    def entry_modes(self, i, j, drop):
        out = []
        for l, R, real in self.modes:
            c = R[i, j]
            if abs(c) > drop:
                out.append((l, c, real))
        return out


# --------------------------------------------------------------------------
# integral of |sum_k c_k e^{lambda_k t}| over [0, inf)
# --------------------------------------------------------------------------
class ExpSum:
    """h(t) = sum_real c e^{lam t} + sum_pairs Re(c e^{lam t})."""

    def __init__(self, modes):
        self.modes = modes
        self.mpm = []
        for l, c, real in modes:
            if real:
                self.mpm.append((True, mpf(l), mpf(0), mpf(c), mpf(0), c * l, mpf(0), c / l, mpf(0)))
            else:
                cl = c * l
                cF = c / l
                self.mpm.append((False, mp.re(l), mp.im(l), mp.re(c), mp.im(c),
                                 mp.re(cl), mp.im(cl), mp.re(cF), mp.im(cF)))
        self.lam = np.array([complex(l) for l, _, _ in modes])
        # for real modes coefficient c (real), for pairs the doubled residue -> h = Re(E @ c)
        self.c = np.array([complex(c) for _, c, _ in modes])
        self.m = np.abs(self.c)
        self.alpha = -self.lam.real
        self.absl = np.abs(self.lam)
        self.lmax = self.absl.max()
        if np.any(self.alpha <= 0):
            raise RuntimeError("unstable mode")

    # ---- evaluation ----
    def mp_eval(self, t):
        h = hp = F = mpf(0)
        for real, lr, li, cr, ci, clr, cli, cFr, cFi in self.mpm:
            if real:
                e = mp.exp(lr * t)
                h += cr * e
                hp += clr * e
                F += cFr * e
            else:
                e = mp.exp(lr * t)
                co, si = mp.cos_sin(li * t)
                h += e * (cr * co - ci * si)
                hp += e * (clr * co - cli * si)
                F += e * (cFr * co - cFi * si)
        return h, hp, F

    def d_eval(self, t):
        t = np.asarray(t, dtype=float)
        out_h = np.empty(t.shape)
        out_hp = np.empty(t.shape)
        out_S = np.empty(t.shape)
        out_Sp = np.empty(t.shape)
        chunk = max(1, 2_000_000 // max(1, len(self.lam)))
        cl = self.c * self.lam
        for s in range(0, t.size, chunk):
            tt = t[s:s + chunk]
            E = np.exp(np.outer(tt, self.lam))
            out_h[s:s + chunk] = (E @ self.c).real
            out_hp[s:s + chunk] = (E @ cl).real
            Ea = np.exp(-np.outer(tt, self.alpha))
            out_S[s:s + chunk] = Ea @ self.m
            out_Sp[s:s + chunk] = Ea @ (self.m * self.absl)
        return out_h, out_hp, out_S, out_Sp

    def d_h(self, t):
        return float((np.exp(t * self.lam) @ self.c).real)

    def d_hp(self, t):
        return float((np.exp(t * self.lam) @ (self.c * self.lam)).real)

    def err_factor(self, t):
        return DBL_ERR * (4 + len(self.lam) + self.lmax * np.asarray(t))

    # ---- tail ----
    def tail_bound(self, T):
        return float(np.sum(self.m * np.exp(-self.alpha * T) / self.alpha))

    def choose_T(self, tol_abs):
        if self.tail_bound(0.0) <= tol_abs:
            return 0.0
        hi = max(np.log(len(self.m) * self.m / (self.alpha * tol_abs)).max() / self.alpha.min(), 1e-12)
        hi = max(hi, 1e-12)
        while self.tail_bound(hi) > tol_abs:
            hi *= 2
        lo = 0.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if self.tail_bound(mid) > tol_abs:
                lo = mid
            else:
                hi = mid
        return hi

    # ---- grid ----
    def build_grid(self, T):
        K = len(self.m)
        d = np.full(K, np.inf)
        for k in range(K):
            for j in range(K):
                if self.alpha[j] < self.alpha[k] * (1 - 1e-12):
                    tk = math.log(self.m[k] / (ACTIVE_THR * self.m[j])) / (self.alpha[k] - self.alpha[j])
                    d[k] = min(d[k], max(tk, 0.0))
        bps = sorted(set([0.0, T] + [x for x in d if 0.0 < x < T]))
        pieces = []
        for s0, s1 in zip(bps[:-1], bps[1:]):
            active = d > s0 * (1 + 1e-15)
            step = GRID_C / self.absl[active].max()
            npts = int(math.ceil((s1 - s0) / step))
            pieces.append(np.linspace(s0, s1, npts + 1)[:-1])
        pieces.append(np.array([T]))
        grid = np.concatenate(pieces)
        if grid.size > MAX_GRID:
            raise RuntimeError("grid too large: %d" % grid.size)
        return grid

    # ---- root refinement ----
    def refine_root(self, a, b, sa):
        """root in (a, b) with sign(h(a)) = sa = -sign(h(b)).  Returns (t, F(t))."""
        ha, hb = self.d_h(a), self.d_h(b)
        ea = self.err_factor(a) * float(np.exp(-self.alpha * a) @ self.m)
        eb = self.err_factor(b) * float(np.exp(-self.alpha * b) @ self.m)
        if sgn(ha) == sa and sgn(hb) == -sa and abs(ha) > ea and abs(hb) > eb:
            try:
                t0 = sopt.brentq(self.d_h, a, b, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=200)
            except Exception:
                t0 = 0.5 * (a + b)
        else:
            t0 = 0.5 * (a + b)
        lo, hi = mpf(a), mpf(b)
        t = mpf(t0)
        if not (lo <= t <= hi):
            t = (lo + hi) / 2
        for it in range(400):
            h, hp, F = self.mp_eval(t)
            if h == 0:
                return t, F, it
            if sgn(h) == sa:
                lo = t
            else:
                hi = t
            delta = -h / hp if hp != 0 else None
            if delta is not None and abs(delta) <= mpf(10) ** -14 * (1 + abs(t)):
                return t + delta, F + h * delta + hp * delta ** 2 / 2, it
            if hi - lo <= mpf(10) ** (-(DPS - 6)) * (1 + abs(t)):
                return t, F, it
            tn = t + delta if delta is not None else None
            if tn is None or not (lo < tn < hi):
                tn = (lo + hi) / 2
            t = tn
        raise RuntimeError("root refinement did not converge")

    def find_extremum(self, a, b, spa):
        """a point in (a,b) where h' changes sign; spa = sign(h'(a))."""
        pa, pb = self.d_hp(a), self.d_hp(b)
        if sgn(pa) == spa and sgn(pb) == -spa:
            try:
                return sopt.brentq(self.d_hp, a, b, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=200)
            except Exception:
                pass
        lo, hi = mpf(a), mpf(b)
        for _ in range(80):
            mid = (lo + hi) / 2
            _, hp, _ = self.mp_eval(mid)
            if sgn(hp) == spa:
                lo = mid
            else:
                hi = mid
        return float((lo + hi) / 2)

    def trusted_sign_h(self, t, hd, Sd):
        if abs(hd) > self.err_factor(t) * Sd:
            return sgn(hd)
        h, _, _ = self.mp_eval(mpf(t))
        self.n_mp_samples += 1
        return sgn(h)

    def trusted_sign_hp(self, t, hpd, Spd):
        if abs(hpd) > self.err_factor(t) * Spd:
            return sgn(hpd)
        _, hp, _ = self.mp_eval(mpf(t))
        self.n_mp_samples += 1
        return sgn(hp)

    # ---- main ----
    def integrate_abs(self):
        self.n_mp_samples = 0
        U = float(np.sum(self.m / self.alpha))
        T = self.choose_T(1e-28 * U)
        grid = self.build_grid(T)
        hd, hpd, Sd, Spd = self.d_eval(grid)
        # crude double estimate of the integral to check the tail criterion
        est = float(np.trapz(np.abs(hd), grid))
        if self.tail_bound(T) > TAIL_REL * est:
            T = self.choose_T(0.01 * TAIL_REL * est)
            grid = self.build_grid(T)
            hd, hpd, Sd, Spd = self.d_eval(grid)
        err = self.err_factor(grid)
        sh = np.sign(hd).astype(int)
        unsure = np.abs(hd) <= err * Sd
        for idx in np.nonzero(unsure)[0]:
            h, _, _ = self.mp_eval(mpf(grid[idx]))
            self.n_mp_samples += 1
            sh[idx] = sgn(h)
        shp = np.sign(hpd).astype(int)
        unsure_p = np.abs(hpd) <= err * Spd
        # only needed where h keeps its sign over the interval
        need = np.zeros(grid.size, dtype=bool)
        same = (sh[:-1] == sh[1:]) & (sh[:-1] != 0)
        need[:-1] |= same
        need[1:] |= same
        for idx in np.nonzero(unsure_p & need)[0]:
            _, hp, _ = self.mp_eval(mpf(grid[idx]))
            self.n_mp_samples += 1
            shp[idx] = sgn(hp)

        brackets = []      # (a, b, sign at a)
        exact_zeros = [float(grid[i]) for i in np.nonzero(sh == 0)[0]]
        # sign changes of h
        nz = np.nonzero(sh != 0)[0]
        for i0, i1 in zip(nz[:-1], nz[1:]):
            if sh[i0] != sh[i1]:
                brackets.append((float(grid[i0]), float(grid[i1]), int(sh[i0])))
        # extrema between two samples of equal sign
        n_ext_checked = 0
        n_ext_pairs = 0
        cand = np.nonzero(same & (shp[:-1] * shp[1:] < 0))[0]
        for i in cand:
            a, b = float(grid[i]), float(grid[i + 1])
            te = self.find_extremum(a, b, int(shp[i]))
            n_ext_checked += 1
            if not (a < te < b):
                continue
            Se = float(np.exp(-self.alpha * te) @ self.m)
            s_ext = self.trusted_sign_h(te, self.d_h(te), Se)
            if s_ext == 0:
                exact_zeros.append(te)
            elif s_ext != sh[i]:
                n_ext_pairs += 1
                brackets.append((a, te, int(sh[i])))
                brackets.append((te, b, int(s_ext)))
        # refine
        pts = []
        n_it = 0
        for a, b, sa in brackets:
            t, F, it = self.refine_root(a, b, sa)
            n_it += it
            pts.append((t, F))
        for z in exact_zeros:
            pts.append((mpf(z), self.mp_eval(mpf(z))[2]))
        F0 = self.mp_eval(mpf(0))[2]
        FT = self.mp_eval(mpf(T))[2]
        pts.append((mpf(0), F0))
        pts.append((mpf(T), FT))
        pts.sort(key=lambda x: x[0])
        # remove duplicates (e.g. a root exactly at 0)
        clean = [pts[0]]
        for t, F in pts[1:]:
            if t > clean[-1][0]:
                clean.append((t, F))
        I = mpf(0)
        signs = []
        for (t0, F0_), (t1, F1_) in zip(clean[:-1], clean[1:]):
            dF = F1_ - F0_
            I += abs(dF)
            signs.append(sgn(dF))
        negl = mpf(10) ** -40 * I
        sig = [sg for sg, (a_, b_) in zip(signs, zip(clean[:-1], clean[1:])) if abs(b_[1] - a_[1]) > negl]
        non_alt = sum(1 for s0, s1 in zip(sig[:-1], sig[1:]) if s0 == s1 and s0 != 0)
        tail = self.tail_bound(T)
        if I > 0 and tail > TAIL_REL * 10 * float(I):
            raise RuntimeError("tail criterion violated")
        interior = [c[0] for c in clean[1:-1] if c[0] > mpf(10) ** -20 / self.lmax]
        info = dict(T=T, grid=int(grid.size), roots=len(interior),
                    mp_samples=self.n_mp_samples, ext_checked=n_ext_checked, ext_pairs=n_ext_pairs,
                    non_alternating=non_alt, tail=tail, tail_rel=(tail / float(I) if I > 0 else 0.0),
                    newton_its=n_it, integral=I,
                    roots_list=[c[0] for c in clean[1:-1]])
        return I, info


# --------------------------------------------------------------------------
# special exact forms
# --------------------------------------------------------------------------
def l1_jordan2(A, B, C):
    """2x2 A with a double (defective) eigenvalue: h = e^{l t}(c0 + c1 t)."""
    tr = A[0, 0] + A[1, 1]
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    if tr * tr / 4 - det != 0:
        raise RuntimeError("not a double eigenvalue")
    l = tr / 2
    N = A - l * mp.eye(2)
    p, m = C.rows, B.cols
    CB = C * B
    CNB = C * N * B
    out = mp.zeros(p, m)
    nroots = [[0] * m for _ in range(p)]
    for i in range(p):
        for j in range(m):
            c0, c1 = CB[i, j], CNB[i, j]
            G = lambda t: mp.exp(l * t) * ((c0 + c1 * t) / l - c1 / l ** 2)
            if c1 == 0:
                out[i, j] = abs(c0 / l)
            else:
                ts = -c0 / c1
                if ts <= 0:
                    out[i, j] = abs(G(0))
                else:
                    out[i, j] = abs(G(ts) - G(0)) + abs(G(ts))
                    nroots[i][j] = 1
    return out, nroots, l


def l1_two_exp(p, w, q, a):
    """int_0^inf |p e^{-w t} + q e^{-a t}| dt (w, a > 0, w != a), exact."""
    G = lambda t: -p / w * mp.exp(-w * t) - q / a * mp.exp(-a * t)
    h0 = p + q
    # root: p e^{-wt} = -q e^{-at}  ->  e^{(a-w)t} = -q/p
    roots = []
    if p != 0 and q != 0 and (-q / p) > 0:
        ts = mp.log(-q / p) / (a - w)
        if ts > 0:
            roots.append(ts)
    pts = [mpf(0)] + roots
    I = mpf(0)
    for t0, t1 in zip(pts, pts[1:] + [None]):
        g1 = mpf(0) if t1 is None else G(t1)
        I += abs(g1 - G(t0))
    return I


# --------------------------------------------------------------------------
# norms of a full system
# --------------------------------------------------------------------------
def l1_norms(A, B, C, D, verbose=False):
    """A, B, C, D mp matrices.  Returns dict with mp entry norms etc."""
    n, m, p = A.rows, B.cols, C.rows
    info = {}
    entries = mp.zeros(p, m)
    roots = [[0] * m for _ in range(p)]
    method = "modal"
    if mat_is_zero(B) or mat_is_zero(C):
        method = "zero_dynamics"
        info["validation"] = (mpf(0), mpf(0))
    elif n == 2 and (A[0, 0] + A[1, 1]) ** 2 / 4 - (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) == 0:
        method = "jordan2"
        entries, roots, _ = l1_jordan2(A, B, C)
        info["validation"] = (mpf(0), mpf(0))
    else:
        md = ModalDecomposition(A, B, C)
        v = md.validate()
        info["validation"] = v
        info["cond_V"] = md.cond_V
        info["multiplicity"] = md.multiplicity
        if v[0] > mpf(10) ** -30 or v[1] > mpf(10) ** -28:
            raise RuntimeError("modal decomposition validation failed: %s" % (v,))
        drop = mpf(10) ** -40 * md.max_residue()
        stats = []
        root_lists = {}
        for i in range(p):
            for j in range(m):
                modes = md.entry_modes(i, j, drop)
                if not modes:
                    continue
                es = ExpSum(modes)
                I, st = es.integrate_abs()
                entries[i, j] = I
                roots[i][j] = st["roots"]
                root_lists[(i, j)] = st.pop("roots_list")
                stats.append(st)
        info["stats"] = stats
        info["root_lists"] = root_lists
        info["T"] = max([s["T"] for s in stats] + [0.0])
    for i in range(p):
        for j in range(m):
            entries[i, j] += abs(D[i, j])
    rows = [sum(entries[i, j] for j in range(m)) for i in range(p)]
    return dict(entries=entries, rows=rows, l1=max(rows), roots=roots, method=method, info=info)


# --------------------------------------------------------------------------
# H-infinity norm
# --------------------------------------------------------------------------
def hinf_norm(A, B, C, D):
    An, Bn, Cn, Dn = (np.array(mp_to_list(X)) for X in (A, B, C, D))
    n = An.shape[0]
    SD = mp.svd_r(D, compute_uv=False)
    sD_mp = max(SD[k] for k in range(SD.rows))
    sD = float(sD_mp)
    if not np.any(Bn) or not np.any(Cn):
        return sD_mp, None, sD
    ev = np.linalg.eigvals(An)

    def sig(w):
        H = Dn + Cn @ np.linalg.solve(1j * w * np.eye(n) - An, Bn)
        return np.linalg.svd(H, compute_uv=False)[0]

    lo = 1e-4 * np.abs(ev).min()
    hi = 1e4 * np.abs(ev).max()
    grid = [np.array([0.0]), np.logspace(np.log10(lo), np.log10(hi), 6000)]
    for l in ev:
        for c in {abs(l.imag), abs(l)}:
            if c > 0:
                wdt = max(abs(l.real), 1e-6 * c)
                grid.append(np.linspace(max(0.0, c - 20 * wdt), c + 20 * wdt, 801))
    grid = np.unique(np.concatenate(grid))
    vals = np.array([sig(w) for w in grid])
    # candidate local maxima
    cands = [k for k in range(len(grid))
             if (k == 0 or vals[k] >= vals[k - 1]) and (k == len(grid) - 1 or vals[k] >= vals[k + 1])]
    cands = sorted(cands, key=lambda k: -vals[k])[:8]
    best = []
    for k in cands:
        a = grid[max(k - 1, 0)]
        b = grid[min(k + 1, len(grid) - 1)]
        if b > a:
            r = sopt.minimize_scalar(lambda w: -sig(w), bounds=(a, b), method="bounded",
                                     options={"xatol": 1e-13 * max(b, 1e-300)})
            wk, vk = (r.x, -r.fun) if -r.fun >= vals[k] else (grid[k], vals[k])
        else:
            wk, vk = grid[k], vals[k]
        best.append((vk, wk, b - a))
    best.sort(key=lambda x: -x[0])
    In = mp.eye(n)

    def sig_mp(w):
        H = D + C * mp_solve(mpc(0, w) * In - A, B)
        S = mp.svd_c(H, compute_uv=False)
        return max(S[k] for k in range(S.rows))

    results = []
    for vk, wk, width in best[:3]:
        w = mpf(wk)
        f0 = sig_mp(w)
        delta = mpf(max(width, 1e-12)) * mpf(10) ** -4
        for _ in range(4):
            if w - delta < 0:
                # maximum at (or extremely close to) w = 0: sigma is even in w
                fp = sig_mp(w + delta)
                if fp <= f0 and w == 0:
                    break
                fm = sig_mp(abs(w - delta))
            else:
                fp = sig_mp(w + delta)
                fm = sig_mp(w - delta)
            den = fp - 2 * f0 + fm
            if den >= 0:
                break
            wn = w - delta * (fp - fm) / (2 * den)
            if wn < 0:
                wn = mpf(0)
            fn = sig_mp(wn)
            if fn < f0:
                delta /= 10
                continue
            w, f0 = wn, fn
            delta /= 100
        results.append((f0, w))
    results.sort(key=lambda x: -x[0])
    f, w = results[0]
    f_dbl = best[0][0]
    if sD_mp > f:
        return sD_mp, mp.inf, sD
    return f, w, f_dbl


# --------------------------------------------------------------------------
# Gramians / Hankel singular values
# --------------------------------------------------------------------------
def lyap_kron(A, Qrhs):
    """solve A X + X A^T + Qrhs = 0 via vec."""
    n = A.rows
    M = mp.zeros(n * n, n * n)
    for i in range(n):
        for j in range(n):
            r = i + n * j          # column-major index of X[i,j]
            for k in range(n):
                M[r, k + n * j] += A[i, k]      # (A X)_{ij} = sum_k A_ik X_kj
                M[r, i + n * k] += A[j, k]      # (X A^T)_{ij} = sum_k X_ik A_jk
    rhs = mp.matrix(n * n, 1)
    for i in range(n):
        for j in range(n):
            rhs[i + n * j] = -Qrhs[i, j]
    x = mp.lu_solve(M, rhs)
    X = mp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            X[i, j] = x[i + n * j]
    return X


def lyap_modal(A, Bm):
    """solve A X + X A^T + Bm Bm^T = 0 via eigen-decomposition (A diagonalisable)."""
    n = A.rows
    E, V = mp.eig(A)
    W = mp.inverse(V)
    WB = W * Bm
    Mx = WB * WB.H
    X = mp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            X[i, j] = -Mx[i, j] / (E[i] + mp.conj(E[j]))
    P = V * X * V.H
    Pr = mp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            Pr[i, j] = mp.re(P[i, j])
    return Pr


def gramians(A, B, C):
    n = A.rows
    if n <= 6:
        P = lyap_kron(A, B * B.T)
        Q = lyap_kron(A.T, C.T * C)
    else:
        P = lyap_modal(A, B)
        Q = lyap_modal(A.T, C.T)
    rP = mp_max_abs(A * P + P * A.T + B * B.T) / (mp_max_abs(P) * mp_max_abs(A) + mpf(10) ** -60)
    rQ = mp_max_abs(A.T * Q + Q * A + C.T * C) / (mp_max_abs(Q) * mp_max_abs(A) + mpf(10) ** -60)
    return P, Q, max(rP, rQ)


def hankel_sv(A, B, C):
    P, Q, res = gramians(A, B, C)
    if mat_is_zero(P) or mat_is_zero(Q):
        return [mpf(0)] * A.rows, res
    PQ = P * Q
    ev = [PQ[0, 0]] if PQ.rows == 1 else mp.eig(PQ, left=False, right=False)
    hsv = sorted([mp.sqrt(max(mp.re(e), 0)) for e in ev], reverse=True)
    return hsv, res


# --------------------------------------------------------------------------
# double precision cross-check (different code path: expm + adaptive quadrature)
# --------------------------------------------------------------------------
def quad_check(A, B, C, D, res):
    An, Bn, Cn, Dn = (np.array(mp_to_list(X)) for X in (A, B, C, D))
    p, m = Dn.shape
    if not np.any(Bn) or not np.any(Cn):
        return np.abs(Dn), 0.0
    T = res["info"].get("T", 0.0)
    if T <= 0.0:
        T = 80.0 / np.abs(np.linalg.eigvals(An).real).min()
    roots = sorted(set(float(r) for lst in res["info"].get("root_lists", {}).values() for r in lst))
    pts = [r for r in roots if 0 < r < T]

    def f(t):
        return np.abs(Cn @ sla.expm(An * t) @ Bn).ravel()

    if len(pts) > 20000:
        return None, None
    val, err = sint.quad_vec(f, 0.0, T, epsabs=1e-14, epsrel=1e-12, points=pts if pts else None,
                             limit=max(2000, 4 * len(pts) + 100))
    return val.reshape(p, m) + np.abs(Dn), err


def h1_piecewise_quad(sysd, res):
    """scipy.integrate.quad of |h_ij| with h from scipy expm, split at the roots; max rel. diff."""
    An, Bn, Cn = (np.array(sysd[k]) for k in "ABC")
    T = res["info"]["T"]
    worst = 0.0
    for (i, j), rl in res["info"]["root_lists"].items():
        pts = [0.0] + [float(r) for r in rl if 0 < float(r) < T] + [T]
        f = lambda t: abs((Cn @ sla.expm(An * t) @ Bn)[i, j])
        tot = sum(sint.quad(f, a, b, epsabs=0, epsrel=1e-13, limit=200)[0] for a, b in zip(pts[:-1], pts[1:]))
        worst = max(worst, abs(tot - float(res["entries"][i, j])) / float(res["entries"][i, j]))
    return worst


# --------------------------------------------------------------------------
# system catalogue
# --------------------------------------------------------------------------
def blkdiag(*blocks):
    n = sum(len(b) for b in blocks)
    M = [[0.0] * n for _ in range(n)]
    o = 0
    for b in blocks:
        for i in range(len(b)):
            for j in range(len(b)):
                M[o + i][o + j] = float(b[i][j])
        o += len(b)
    return M


def rand_stable(seed, n, m, p, n_pairs, re_lo, re_hi, im_lo, im_hi, with_D, force_ends=False):
    rng = np.random.default_rng(seed)
    n_real = n - 2 * n_pairs
    k = n_real + n_pairs
    re = np.exp(rng.uniform(np.log(re_lo), np.log(re_hi), k))
    if force_ends:           # slowest mode real (-re_lo), fastest a complex pair (-re_hi)
        re[0] = re_hi
        re[n_pairs] = re_lo
    blocks = []
    for q in range(n_pairs):
        s = re[q]
        w = rng.uniform(im_lo, im_hi)
        blocks.append([[-s, w], [-w, -s]])
    for q in range(n_real):
        blocks.append([[-re[n_pairs + q]]])
    Lam = np.array(blkdiag(*blocks))
    while True:
        T = rng.standard_normal((n, n))
        if np.linalg.cond(T) < 50:
            break
    A = T @ Lam @ np.linalg.inv(T)
    B = np.round(rng.standard_normal((n, m)), 3)
    C = np.round(rng.standard_normal((p, n)), 3)
    D = np.round(rng.standard_normal((p, m)), 3) if with_D else np.zeros((p, m))
    ev = np.linalg.eigvals(A)
    assert np.all(ev.real < 0)
    return A.tolist(), B.tolist(), C.tolist(), D.tolist()


def systems():
    S = []

    def add(name, desc, A, B, C, D, **extra):
        d = dict(name=name, description=desc, A=[[float(x) for x in r] for r in A],
                 B=[[float(x) for x in r] for r in B], C=[[float(x) for x in r] for r in C],
                 D=[[float(x) for x in r] for r in D])
        d["_extra"] = extra
        S.append(d)

    add("first_order_a0p5", "1/(s+0.5): exact L1 norm 2", [[-0.5]], [[1]], [[1]], [[0]],
        closed=("first", 0.5))
    add("first_order_a37", "1/(s+37): exact L1 norm 1/37", [[-37.0]], [[1]], [[1]], [[0]],
        closed=("first", 37.0))
    for zeta, z2 in [(0.05, 0.3), (0.1, 0.6), (0.3, 1.8), (0.7, 4.2), (1.0, 6.0), (2.0, 12.0)]:
        tag = ("%g" % zeta).replace(".", "p")
        add("second_order_zeta%s" % tag,
            "wn^2/(s^2+2 zeta wn s+wn^2), wn=3, zeta=%g, companion form%s" %
            (zeta, " (double pole, Jordan block: exact t e^{-3t} form)" if zeta == 1.0 else ""),
            [[0, 1], [-9.0, -z2]], [[0], [9.0]], [[1, 0]], [[0]], closed=("second", zeta, 3.0))
    add("feedthrough_only_2x3", "pure feedthrough: n=1, B=0, D 2x3 nonzero; L1 = max row sum of |D|",
        [[-1.0]], [[0, 0, 0]], [[1.0], [-2.0]], [[0.5, -1.25, 2.0], [-3.0, 0.0, 0.75]])
    add("lightly_damped_4",
        "two lightly damped modes (wn=1, zeta=0.02 and wn=4, zeta=0.15), numerator zeros; ~1e3 sign changes",
        blkdiag([[0, 1], [-1, -0.04]], [[0, 1], [-16, -1.2]]), [[0], [1], [0], [1]],
        [[1.0, -0.5, 10.0, 2.0]], [[0]])
    add("stiff_siso_3", "stiff upper-triangular SISO, eigenvalues -0.01, -1, -1000 with coupling",
        [[-0.01, 0.2, 1.0], [0, -1.0, 30.0], [0, 0, -1000.0]], [[1.0], [-2.0], [500.0]],
        [[0.05, 1.0, -0.01]], [[0]])
    add("stiff_mimo_4", "stiff 2x2 MIMO, eigenvalues ~ -0.01, -1, -30, -1000 with coupling (one sub-diagonal entry)",
        [[-0.01, 0.5, 0.0, 2.0], [0.001, -1.0, 3.0, 0.0], [0, 0, -30.0, 40.0], [0, 0, 0, -1000.0]],
        [[1.0, 0.0], [0.0, 1.0], [-1.0, 2.0], [300.0, -100.0]],
        [[1.0, 0.0, 0.5, 0.01], [0.0, -2.0, 1.0, 0.0]], [[0, 0], [0, 0]])
    nn = [[-0.5, 40, -25, 60, -10, 80],
          [0, -1.2, 55, -30, 90, -15],
          [0, 0, -2.0, 70, -45, 20],
          [0, 0, 0, -3.1, 35, -100],
          [0, 0, 0, 0, -4.5, 65],
          [0, 0, 0, 0, 0, -6.0]]
    add("nonnormal_6", "strongly non-normal 6-state upper-triangular A (eigenvalues -0.5..-6, off-diagonals 10-100), 2x2",
        nn, [[0, 1], [0, 1], [0, 1], [0, 1], [0, 1], [1, 1]],
        [[1, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, -1]], [[0, 0], [0, 0]])
    add("feedthrough_siso_3", "3-state SISO with complex pair and D = -0.8",
        [[-1.0, 2.0, 0.0], [-3.0, -0.5, 1.0], [0.0, 0.0, -4.0]], [[0.0], [1.0], [2.0]],
        [[1.0, -1.0, 0.5]], [[-0.8]])
    add("feedthrough_mimo_2x2", "3-state 2x2 MIMO with D = [[0.5,-0.2],[0,1.1]]",
        [[-2.0, 1.0, 0.0], [0.0, -0.7, 3.0], [0.0, -3.0, -0.7]], [[1.0, 0.0], [0.0, 1.0], [1.0, -1.0]],
        [[1.0, 2.0, 0.0], [0.0, -1.0, 1.0]], [[0.5, -0.2], [0.0, 1.1]])
    # H1-shaped
    Gm = [[-3.1, 0.2, 0.4], [0.1, -2.2, 0.05], [0.3, -0.1, -1.4]]
    Am = [8.0, 10.0, 5.0]
    a = 12.0
    A = [[0.0] * 6 for _ in range(6)]
    B = [[0.0] * 3 for _ in range(6)]
    C = [[0.0] * 6 for _ in range(3)]
    for i in range(3):
        A[i][i] = -a
        A[3 + i][3 + i] = -Am[i]
        B[i][i] = 1.0
        C[i][3 + i] = 1.0
        for j in range(3):
            A[3 + i][j] = Gm[i][j] * (-a)       # G C_f (binary64 product)
            B[3 + i][j] = Gm[i][j] * 1.0        # G D_f
    add("h1_shaped_3x3",
        "H1(s)=(sI-Am)^-1 G (I-C(s)), Am=-diag(8,10,5), C(s)=12/(s+12) I, series realisation (6 states, eigenvalue -12 triple)",
        A, B, C, [[0] * 3 for _ in range(3)], closed=("h1", Gm, Am, a))
    S_r = []
    A, B, C, D = rand_stable(1001, 12, 3, 3, 4, 0.05, 20.0, 0.5, 5.0, False, force_ends=True)
    add("random_mimo_12_3x3", "random 12-state 3x3, 4 complex pairs, Re(eig) in [-20,-0.05] (seed 1001), D=0", A, B, C, D)
    A, B, C, D = rand_stable(1002, 12, 3, 2, 3, 0.05, 20.0, 0.5, 5.0, True, force_ends=True)
    add("random_mimo_12_D_2x3", "random 12-state, 2 outputs x 3 inputs, 3 complex pairs, D != 0 (seed 1002)", A, B, C, D)
    for k, (n, npair, withD) in enumerate([(2, 1, False), (3, 1, False), (5, 2, False), (6, 1, True), (8, 3, False)]):
        A, B, C, D = rand_stable(2000 + k, n, 1, 1, npair, 0.1, 10.0, 0.3, 4.0, withD)
        add("random_siso_%d" % n, "random stable SISO, %d states, %d complex pair(s)%s (seed %d)" %
            (n, npair, ", D != 0" if withD else "", 2000 + k), A, B, C, D)
    return S


# --------------------------------------------------------------------------
# closed-form self checks
# --------------------------------------------------------------------------
def closed_form(sysd, Amp, Bmp, Cmp):
    ex = sysd["_extra"].get("closed")
    if ex is None:
        return None
    if ex[0] == "first":
        nominal = 1 / mpf(ex[1])
        stored = abs(Bmp[0, 0] * Cmp[0, 0]) / (-Amp[0, 0])
        return [("entry(0,0)", nominal, stored)]
    if ex[0] == "second":
        zeta, wn = mpf(ex[1]), mpf(ex[2])

        def cf(z):
            if z >= 1:
                return mpf(1)
            return mp.coth(mp.pi * z / (2 * mp.sqrt(1 - z ** 2)))
        nominal = cf(zeta)
        beta = -Amp[1, 0]
        alpha = -Amp[1, 1]
        gain = Bmp[1, 0] * Cmp[0, 0] / beta
        z_eff = alpha / (2 * mp.sqrt(beta))
        stored = abs(gain) * cf(z_eff)
        return [("entry(0,0)", nominal, stored)]
    if ex[0] == "h1":
        Gm, Am, a = ex[1], ex[2], mpf(ex[3])
        out = []
        for i in range(3):
            w = mpf(Am[i])
            for j in range(3):
                g = mpf(Gm[i][j])
                # nominal: G_ij (a e^{-at} - w e^{-wt})/(a - w)
                nominal = l1_two_exp(-g * w / (a - w), w, g * a / (a - w), a)
                # from stored doubles: g1 e^{-wt} + g2 (e^{-wt} - e^{-at})/(a-w)
                g1 = Bmp[3 + i, j]
                g2 = Amp[3 + i, j]
                stored = l1_two_exp(g1 + g2 / (a - w), w, -g2 / (a - w), a)
                out.append(("entry(%d,%d)" % (i, j), nominal, stored))
        return out
    return None


def hinf_closed_form(sysd):
    ex = sysd["_extra"].get("closed")
    if ex is None:
        return None
    if ex[0] == "first":
        return 1 / mpf(ex[1])
    if ex[0] == "second":
        z = mpf(ex[1])
        return 1 / (2 * z * mp.sqrt(1 - z ** 2)) if z < 1 / mp.sqrt(2) else mpf(1)
    return None


def close_root_selftest():
    """h(t) = e^{-0.1 t} (cos t - cos(delta)), delta = 1e-4: roots 2 pi k +- delta, i.e. pairs of roots
    2e-4 apart, far below the sampling step (~0.05).  The pairs can only be found through the
    sign changes of h'.  Exact value from the analytic roots."""
    delta = mpf("1e-4")
    cd = mp.cos(delta)
    dec = mpf(-0.1)          # the binary64 -0.1, used consistently below
    lam = mpc(dec, 1)
    es = ExpSum([(lam, mpc(1), False), (dec, -cd, True)])
    val, st = es.integrate_abs()
    F = lambda t: mp.re(mp.exp(lam * t) / lam) - cd * mp.exp(dec * t) / dec
    dd = mp.acos(cd)
    roots = [dd]
    k = 1
    while True:
        t1, t2 = 2 * mp.pi * k - dd, 2 * mp.pi * k + dd
        if t1 > 1500:
            break
        roots += [t1, t2]
        k += 1
    pts = [mpf(0)] + roots
    exact = sum(abs(F(b) - F(a)) for a, b in zip(pts[:-1], pts[1:])) + abs(F(pts[-1]))
    lobes = sum(abs(F(roots[2 * i]) - F(roots[2 * i - 1])) for i in range(1, (len(roots) + 1) // 2))
    return val, exact, lobes, st


def rel(a, b):
    a, b = mpf(a), mpf(b)
    d = abs(a - b)
    s = max(abs(a), abs(b))
    return d / s if s > 0 else d


# --------------------------------------------------------------------------
# JSON output with one matrix row per line
# --------------------------------------------------------------------------
def dump_json(obj, indent=0):
    sp = "  " * indent
    if isinstance(obj, dict):
        items = []
        for k, v in obj.items():
            items.append("%s  %s: %s" % (sp, json.dumps(k), dump_json(v, indent + 1)))
        return "{\n" + ",\n".join(items) + "\n" + sp + "}"
    if isinstance(obj, list):
        if all(not isinstance(x, (list, dict)) for x in obj):
            return "[" + ", ".join(dump_json(x) for x in obj) + "]"
        if all(isinstance(x, list) and all(not isinstance(y, (list, dict)) for y in x) for x in obj):
            if len(obj) <= 1:
                return "[" + ", ".join(dump_json(x) for x in obj) + "]"
            return "[\n" + ",\n".join(sp + "  " + dump_json(x) for x in obj) + "\n" + sp + "]"
        return "[\n" + ",\n".join(sp + "  " + dump_json(x, indent + 1) for x in obj) + "\n" + sp + "]"
    if isinstance(obj, float):
        if math.isinf(obj) or math.isnan(obj):
            raise ValueError("non-finite number in JSON")
        return repr(obj)
    return json.dumps(obj)


METHOD = (
    "mpmath (mp.dps=50) from the exact binary64 matrices: eigendecomposition A = V diag(lambda) V^-1 "
    "(mp.eig; numerically coincident eigenvalues of semisimple multiple eigenvalues are grouped and their "
    "spectral projectors summed; the only defective case, the 2x2 Jordan block of zeta=1, uses the exact "
    "form e^{lambda t}(c0+c1 t)), residues R_k = C P_k B verified against C(sI-A)^-1 B at n+3 complex points "
    "(rel. err < 1e-30) and mp.expm; each h_ij(t) = sum_k R_k,ij e^{lambda_k t} is sampled (binary64 with "
    "error bound, uncertain signs re-evaluated in mpmath) on a graded grid with step 0.05/max|lambda| over "
    "the non-negligible modes, sign changes of h and of h' (local extrema, to catch close root pairs) "
    "are bracketed and refined by safeguarded Newton in mpmath; |h| is integrated exactly piecewise "
    "with the antiderivative sum_k R_k/lambda_k e^{lambda_k t}; the horizon T is chosen so that the "
    "analytic tail bound sum_k |R_k| e^{Re(lambda_k) T}/|Re(lambda_k)| is < 1e-26 of the integral. "
    "Cross-checked against closed forms (1/a, coth(pi zeta/(2 sqrt(1-zeta^2))), two-exponential entries of "
    "the H1-shaped system) and scipy quad_vec of |C expm(At) B|. hinf_norm: dense frequency grid + bounded "
    "Brent + parabolic refinement evaluated in mpmath. hankel_singular_values: sqrt(eig(P Q)) with the "
    "Gramians from the Lyapunov equations solved in mpmath (Kronecker for n<=6, modal formula otherwise), "
    "checked against scipy.linalg.solve_continuous_lyapunov."
)


def mp_str(x, d=30):
    return mp.nstr(x, d, strip_zeros=False)


def main():
    t_start = time.time()
    out_systems = []
    checks = []
    table = []
    all_ok = True
    for sysd in systems():
        t0 = time.time()
        A, B, C, D = (mpmat(sysd[k]) for k in "ABCD")
        res = l1_norms(A, B, C, D)
        t_l1 = time.time() - t0
        hinf, w_peak, hinf_dbl = hinf_norm(A, B, C, D)
        hsv, lyap_res = hankel_sv(A, B, C)
        # scipy Gramian check
        An, Bn, Cn = (np.array(sysd[k]) for k in "ABC")
        if np.any(Bn) and np.any(Cn):
            Pn = sla.solve_continuous_lyapunov(An, -Bn @ Bn.T)
            Qn = sla.solve_continuous_lyapunov(An.T, -Cn.T @ Cn)
            hsv_np = np.sort(np.sqrt(np.abs(np.linalg.eigvals(Pn @ Qn))))[::-1]
            hsv_diff = float(np.max(np.abs(hsv_np ** 2 - np.array([float(x) ** 2 for x in hsv]))) / float(hsv[0]) ** 2)
        else:
            hsv_diff = 0.0
        # quad check
        qv, qerr = quad_check(A, B, C, D, res)
        if qv is not None:
            ent = np.array([[float(res["entries"][i, j]) for j in range(B.cols)] for i in range(C.rows)])
            qdiff = float(np.max(np.abs(qv - ent)) / max(float(res["l1"]), 1e-300))
        else:
            qdiff = float("nan")
        # H1-shaped: explicit per-entry scipy.integrate.quad on the piecewise split at the roots
        quad_h1 = None
        if sysd["_extra"].get("closed", (None,))[0] == "h1":
            quad_h1 = h1_piecewise_quad(sysd, res)
            all_ok &= quad_h1 < 1e-12
        # closed forms
        cf = closed_form(sysd, A, B, C)
        cf_rows = []
        if cf:
            for label, nominal, stored in cf:
                i, j = [int(x) for x in label[6:-1].split(",")]
                val = res["entries"][i, j] - abs(D[i, j])
                r_nom = rel(val, nominal)
                r_sto = rel(val, stored)
                ok = r_nom < 1e-14 and r_sto < 1e-25
                all_ok &= ok
                cf_rows.append((label, val, nominal, r_nom, r_sto, ok))
        hcf = hinf_closed_form(sysd)
        if hcf is not None:
            r_h = rel(hinf, hcf)
            ok_hcf = r_h < 1e-14
            all_ok &= ok_hcf
            cf_rows.append(("hinf", hinf, hcf, r_h, r_h, ok_hcf))
        ok_q = (qv is None) or qdiff < 1e-9
        ok_h = (hinf_dbl is None) or abs(float(hinf) - float(hinf_dbl)) <= 1e-9 * float(hinf)
        ok_g = hsv_diff < 1e-11
        all_ok &= ok_q and ok_h and ok_g
        stats = res["info"].get("stats", [])
        nroots = sum(sum(r) for r in res["roots"])
        valid = res["info"]["validation"]
        rec = dict(
            name=sysd["name"], description=sysd["description"],
            n_states=A.rows, n_inputs=B.cols, n_outputs=C.rows,
            A=sysd["A"], B=sysd["B"], C=sysd["C"], D=sysd["D"],
            l1_norm=to_float(res["l1"]),
            row_norms=[to_float(x) for x in res["rows"]],
            entry_norms=mp_to_list(res["entries"]),
            hinf_norm=to_float(hinf),
            hankel_singular_values=[to_float(x) for x in hsv],
            l1_norm_hp=mp_str(res["l1"], 25),
            hinf_frequency=(None if w_peak is None or w_peak == mp.inf else to_float(w_peak)),
            sign_changes=res["roots"],
            l1_method=res["method"],
        )
        out_systems.append(rec)
        table.append((sysd["name"], A.rows, C.rows, B.cols, res["l1"], hinf, nroots,
                      res["info"].get("T", 0.0), time.time() - t0))
        checks.append(dict(name=sysd["name"], cf=cf_rows, qdiff=qdiff, hsv_diff=hsv_diff, quad_h1=quad_h1,
                           hinf_diff=(None if hinf_dbl is None else abs(float(hinf) - float(hinf_dbl)) / float(hinf)),
                           valid=valid, cond=res["info"].get("cond_V"),
                           mp_samples=sum(s["mp_samples"] for s in stats),
                           ext_pairs=sum(s["ext_pairs"] for s in stats),
                           non_alt=sum(s["non_alternating"] for s in stats),
                           max_tail=max([s["tail_rel"] for s in stats] + [0.0]),
                           lyap_res=lyap_res, t_l1=t_l1))
        print("  %-24s l1=%s  (%.1fs)" % (sysd["name"], mp_str(res["l1"], 20), time.time() - t0), flush=True)

    # synthetic close-root-pair test (not part of the JSON)
    v_cr, e_cr, lobes_cr, st_cr = close_root_selftest()
    r_cr = rel(v_cr, e_cr)
    ok_cr = r_cr < 1e-25 and st_cr["ext_pairs"] > 0
    all_ok &= ok_cr

    doc = {"generator": "tests/reference/generate_l1_reference.py", "method": METHOD, "systems": out_systems}
    os.makedirs(os.path.dirname(OUT_L1), exist_ok=True)
    with open(OUT_L1, "w") as f:
        f.write(dump_json(doc) + "\n")
    # sanity: round trip
    with open(OUT_L1) as f:
        back = json.load(f)
    for rec, b in zip(out_systems, back["systems"]):
        assert rec["l1_norm"] == b["l1_norm"] and rec["A"] == b["A"]

    print()
    print("%-24s %3s %3s %3s  %-26s %-22s %6s %10s %6s" %
          ("system", "n", "p", "m", "l1_norm (25 digits)", "hinf_norm", "roots", "T", "time"))
    for name, n, p, m, l1, hinf, nr, T, dt in table:
        print("%-24s %3d %3d %3d  %-26s %-22s %6d %10.1f %6.2f" %
              (name, n, p, m, mp_str(l1, 25), mp_str(hinf, 17), nr, T, dt))
    print()
    print("Self-checks")
    for c in checks:
        for label, val, nominal, r_nom, r_sto, ok in c["cf"]:
            print("  closed form %-22s %-10s value %s  closed %s  rel.diff nominal %.1e  stored-doubles %.1e  %s" %
                  (c["name"], label, mp_str(val, 20), mp_str(nominal, 20), float(r_nom), float(r_sto),
                   "OK" if ok else "FAIL"))
    for c in checks:
        if c["quad_h1"] is not None:
            print("  %s: per-entry scipy.integrate.quad of |C expm(At) B|_ij split at the roots: max rel.diff %.1e  %s"
                  % (c["name"], c["quad_h1"], "OK" if c["quad_h1"] < 1e-12 else "FAIL"))
    print()
    print("  close-root-pair test  e^{-t/10}(cos t - cos 1e-4): value %s exact %s rel.diff %.1e; "
          "%d root pairs 2e-4 apart found via h' (their lobes contribute %.2e relative)  %s" %
          (mp_str(v_cr, 25), mp_str(e_cr, 25), float(r_cr), st_cr["ext_pairs"], float(lobes_cr / e_cr),
           "OK" if ok_cr else "FAIL"))
    print()
    print("  %-24s %9s %9s %9s %9s %9s %8s %6s %6s %6s %9s" %
          ("system", "pf-valid", "expm-val", "cond(V)", "quad_vec", "hinf-dbl", "hsv-dbl", "mpsmp",
           "pairs", "nonalt", "tail/I"))
    for c in checks:
        v = c["valid"]
        print("  %-24s %9.1e %9.1e %9.1e %9.1e %9s %8.1e %6d %6d %6d %9.1e" %
              (c["name"], float(v[0]), float(v[1]), float(c["cond"] or 0), c["qdiff"],
               "-" if c["hinf_diff"] is None else "%.1e" % c["hinf_diff"], c["hsv_diff"], c["mp_samples"],
               c["ext_pairs"], c["non_alt"], c["max_tail"]))
    print()
    print("wrote %s  (%d systems) in %.1f s" % (os.path.relpath(OUT_L1, REPO), len(out_systems), time.time() - t_start))
    print("ALL SELF-CHECKS PASSED" if all_ok else "SOME SELF-CHECKS FAILED")
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
