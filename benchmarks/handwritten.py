"""Hand-written best-practice CasADi formulations of shipped problems, for benchmarks/run.py.

Hermite-Simpson (separated form) with node and midpoint controls, nlpsol + Ipopt, exact
Hessian; two graph styles: 'sx' (everything inlined in SX) and 'mx' (an SX interval Function
mapped over the mesh inside an MX graph). Same math as configs/cart_pole.yaml (Kelly 2017),
configs/goddard.yaml (COPS 3.0), configs/four_bar.yaml and configs/golf_swing.yaml.

The two closed chains (four_bar, golf_swing) are written from their problem files by hand:
centre-of-mass positions of the rigid bodies as SX of q, M = sum m J'J + I Jw'Jw, the bias
force sum m J' (Jdot qd) + grad V, and the index-1 DAE with Baumgarte stabilisation
    [[M, Jc'], [Jc, 0]] [qdd; -lam] = [B u - bias; -Jcdot qd - 2 alpha Jc qd - beta^2 Phi]
solved inside the SX dynamics Function by Cholesky elimination (M, then the Schur
complement). Phi(q) = 0 and Jc qd = 0 are imposed at every mesh node; to keep that
consistent with the collocation each interval's end state gets the projection slacks of Posa,
Kuindersma & Tedrake (2016): x_{k+1} = xc_{k+1} + [Jc' gamma_k; Jc' nu_k] (Jc at x_{k+1}),
with xc_{k+1} the collocated (Simpson) end state, which is also the one in the Hermite
interpolation row. The guess is projected onto Phi = 0, Jc qd = 0 (min-norm Gauss-Newton)
before it is clipped into the bounds, so th2/th3 (four-bar) only pick the assembly branch.
"""
from __future__ import annotations

import casadi as ca
import numpy as np


def cart_pole():
    m1, m2, l, g = 1.0, 0.3, 0.5, 9.81
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("u")
    s, c = ca.sin(x[1]), ca.cos(x[1])
    xdd = (l * m2 * s * x[3] ** 2 + u + m2 * g * c * s) / (m1 + m2 * (1 - c ** 2))
    thdd = -(l * m2 * c * s * x[3] ** 2 + u * c + (m1 + m2) * g * s) / (l * m1 + l * m2 * (1 - c ** 2))
    f = ca.Function("f", [x, u], [ca.vertcat(x[2], x[3], xdd, thdd)])
    L = ca.Function("L", [x, u], [u ** 2])
    return dict(f=f, L=L, nx=4, T=2.0, free_tf=False, x0=[0, 0, 0, 0], xf=[1, np.pi, 0, 0],
                xlb=[-2, -np.inf, -np.inf, -np.inf], xub=[2, np.inf, np.inf, np.inf],
                ulb=-20, uub=20, sense=1.0, terminal=None)


def goddard():
    Dc, Hc, c, g = 310.0, 500.0, 0.5, 1.0
    x = ca.SX.sym("x", 3)
    u = ca.SX.sym("u")
    h, v, m = x[0], x[1], x[2]
    D = Dc * v ** 2 * ca.exp(-Hc * (h - 1))
    f = ca.Function("f", [x, u], [ca.vertcat(v, (u - D) / m - g / h ** 2, -u / c)])
    L = ca.Function("L", [x, u], [ca.SX(0)])
    return dict(f=f, L=L, nx=3, T=0.2, free_tf=True, x0=[1, 0, 1], xf=[None, None, 0.6],
                xlb=[1, 0, 0.6], xub=[np.inf, np.inf, 1], ulb=0, uub=3.5, sense=-1.0,
                terminal=0, tf_bounds=(0.01, 1.0))


# --- closed chains: constrained Lagrangian mechanics written by hand ------------------------

def rot(th, r):
    """World offset of the body-frame point r on a body at angle th."""
    return ca.vertcat(r[0] * ca.cos(th) - r[1] * ca.sin(th),
                      r[0] * ca.sin(th) + r[1] * ca.cos(th))


def mechanics_terms(q, qd, u, bodies, gravity, Phi, B, alpha, beta):
    """M(q), the applied minus bias force F = B u - C qd - grad V, Jc, Jc qd and the
    constraint right-hand side b = -Jcdot qd - 2 alpha Jc qd - beta^2 Phi of rigid bodies
    [(mass, inertia, com position(q), angle(q))] with holonomic constraints Phi(q) = 0."""
    n = q.numel()
    M = ca.SX(n, n)
    bias = ca.SX(n, 1)
    g = ca.DM(gravity)
    for m, I, r, th in bodies:
        J, Jw = ca.jacobian(r, q), ca.jacobian(th, q)
        M += m * ca.mtimes(J.T, J) + I * ca.mtimes(Jw.T, Jw)
        # Coriolis/centrifugal (J' Jdot qd; angles are linear in q, so Jw' Jwdot qd = 0)
        # and gravity (-m J' g)
        bias += ca.mtimes(J.T, m * ca.jtimes(ca.mtimes(J, qd), q, qd) - m * g)
    Jc = ca.jacobian(Phi, q)
    Jcqd = ca.mtimes(Jc, qd)
    F = ca.mtimes(B, u) - bias
    b = -ca.jtimes(Jcqd, q, qd) - 2 * alpha * Jcqd - beta ** 2 * Phi
    return M, F, Jc, Jcqd, b


def kkt_solve(M, F, Jc, b):
    """qdd, lam of [[M, Jc'], [Jc, 0]] [qdd; -lam] = [F; b] by elimination: M = R'R,
    Schur complement S = Jc M^-1 Jc' = W'W = L'L (cheaper in SX than ca.solve on the
    (n + c)-square KKT matrix: 850 vs 1160 instructions for the golf swing's f, 21.6k vs
    32.9k for its Hessian; same numbers)."""
    R = ca.chol(M)
    Minv = lambda v: ca.solve(R, ca.solve(R.T, v))  # noqa: E731  triangular substitutions
    a0 = Minv(F)
    W = ca.solve(R.T, Jc.T)
    Ls = ca.chol(ca.mtimes(W.T, W))
    lam = ca.solve(Ls, ca.solve(Ls.T, b - ca.mtimes(Jc, a0)))
    return a0 + Minv(ca.mtimes(Jc.T, lam)), lam


def constrained_mechanics(q, qd, u, bodies, gravity, Phi, B, alpha, beta):
    """x = [q; qd] -> [qd; qdd] for rigid bodies [(mass, inertia, com position(q), angle(q))]
    with holonomic constraints Phi(q) = 0 (Baumgarte alpha, beta) and generalized force B u.
    Also returns the invariants [Phi; Jc qd] and the projection directions [Jc' 0; 0 Jc']."""
    n, c = q.numel(), Phi.numel()
    M, F, Jc, Jcqd, b = mechanics_terms(q, qd, u, bodies, gravity, Phi, B, alpha, beta)
    qdd, _ = kkt_solve(M, F, Jc, b)
    x = ca.vertcat(q, qd)
    f = ca.Function("f", [x, u], [ca.vertcat(qd, qdd)])
    inv = ca.Function("inv", [x], [ca.vertcat(Phi, Jcqd)])
    Z = ca.SX(n, c)
    P = ca.Function("P", [x], [ca.blockcat([[Jc.T, Z], [Z, Jc.T]])])
    phiJ = ca.Function("phiJ", [q], [Phi, Jc])
    return f, inv, P, phiJ


def project_guess(phiJ, n, X, iters=30):
    """Move guessed states X (nx, K) onto Phi = 0 (min-norm Gauss-Newton) and Jc qd = 0."""
    X = np.array(X, dtype=float)
    for k in range(X.shape[1]):
        q = X[:n, k]
        for _ in range(iters):
            Phi, Jc = (np.array(a) for a in phiJ(q))
            if np.abs(Phi).max() < 1e-12:
                break
            q = q - np.linalg.pinv(Jc) @ Phi.ravel()
        Jc = np.array(phiJ(q)[1])
        X[:n, k] = q
        X[n:2 * n, k] -= np.linalg.pinv(Jc) @ (Jc @ X[n:2 * n, k])
    return X


def four_bar():
    """problems/four_bar.yaml: crank th1 (torque tau), coupler th2, rocker th3 (absolute
    angles), uniform rods of 1 kg/m, two loop-closure rows, rest to rest in 1.5 s, min int tau^2."""
    l1, l2, l3, dx, dy, rho, g = 1.0, 2.0, 1.5, 2.0, 0.0, 1.0, 9.81
    alpha = beta = 5.0
    m1, m2, m3 = rho * l1, rho * l2, rho * l3
    q, qd, u = ca.SX.sym("q", 3), ca.SX.sym("qd", 3), ca.SX.sym("tau")
    th1, th2, th3 = q[0], q[1], q[2]
    e = lambda th: ca.vertcat(ca.cos(th), ca.sin(th))  # noqa: E731
    bodies = [(m1, m1 * l1 ** 2 / 12, 0.5 * l1 * e(th1), th1),
              (m2, m2 * l2 ** 2 / 12, l1 * e(th1) + 0.5 * l2 * e(th2), th2),
              (m3, m3 * l3 ** 2 / 12, ca.vertcat(dx, dy) + 0.5 * l3 * e(th3), th3)]
    Phi = l1 * e(th1) + l2 * e(th2) - l3 * e(th3) - ca.vertcat(dx, dy)
    f, inv, P, phiJ = constrained_mechanics(q, qd, u, bodies, [0, -g], Phi,
                                            ca.DM([[1], [0], [0]]), alpha, beta)
    x, uu = ca.vertcat(q, qd), ca.SX.sym("u", 1)
    L = ca.Function("L", [x, uu], [uu ** 2])
    inf = np.inf
    return dict(f=f, L=L, nx=6, nu=1, T=1.5, free_tf=False,
                x0=[-np.pi / 2, None, None, 0, None, None],
                xf=[np.pi / 2, None, None, 0, None, None],
                xlb=[-inf] * 6, xub=[inf] * 6, ulb=-100, uub=100, sense=1.0, terminal=None,
                inv=inv, P=P,
                guess=[(-np.pi / 2, np.pi / 2), (1.18, 0.25), (2.54, 1.61), (0, 0), (0, 0), (0, 0)],
                project=lambda X: project_guess(phiJ, 3, X))


def golf_swing():
    """problems/golf_swing.yaml: planar two-handed downswing, relative coordinates
    q = [spine, left_shoulder, wrist, right_shoulder, right_elbow], the right hand's grip point
    on the shaft line (one constraint row), five joint torques, fixed 0.3 s, maximise the
    clubhead speed at impact with arm and club pointing down (3 pi / 2)."""
    H, BM = 1.80, 80.0
    g = 9.81 * np.sin(60 * np.pi / 180)
    w = 0.15
    La, ma = (0.186 + 0.146) * H, 0.050 * BM
    Lu, mu = 0.186 * H, 0.028 * BM
    Lf, mf = 0.146 * H, 0.022 * BM
    Lh, Lc, m_head, m_shaft = 0.108 * H, 1.10, 0.20, 0.10
    mc = m_head + m_shaft
    cc = (m_shaft * Lc / 2 + m_head * Lc) / mc
    Ic = m_shaft * (Lc ** 2 / 12 + (cc - Lc / 2) ** 2) + m_head * (Lc - cc) ** 2
    alpha = beta = 20.0          # configs/golf_swing.yaml
    q, qd, u = ca.SX.sym("q", 5), ca.SX.sym("qd", 5), ca.SX.sym("tau", 5)
    th_hub = q[0]
    th_arm = th_hub + q[1]
    th_club = th_arm + q[2]
    th_ua = th_hub + q[3]
    th_fa = th_ua + q[4]
    l_sh = rot(th_hub, [w, 0])
    r_sh = rot(th_hub, [-w, 0])
    wrist = l_sh + rot(th_arm, [La, 0])
    elbow = r_sh + rot(th_ua, [Lu, 0])
    grip = elbow + rot(th_fa, [Lf + 0.5 * Lh, 0])
    head = wrist + rot(th_club, [Lc, 0])
    bodies = [(10.0, 1.2, ca.SX.zeros(2), th_hub),   # hub: centre of mass on the fixed spine
              (ma, ma * (0.368 * La) ** 2, l_sh + rot(th_arm, [0.530 * La, 0]), th_arm),
              (mc, Ic, wrist + rot(th_club, [cc, 0]), th_club),
              (mu, mu * (0.322 * Lu) ** 2, r_sh + rot(th_ua, [0.436 * Lu, 0]), th_ua),
              (mf, mf * (0.468 * Lf) ** 2, elbow + rot(th_fa, [0.682 * Lf, 0]), th_fa)]
    d = grip - wrist
    Phi = -ca.sin(th_club) * d[0] + ca.cos(th_club) * d[1]   # grip on the shaft line
    f, inv, P, phiJ = constrained_mechanics(q, qd, u, bodies, [0, -g], Phi, ca.DM.eye(5),
                                            alpha, beta)
    x, uu = ca.vertcat(q, qd), ca.SX.sym("u", 5)
    grip_s = ca.cos(th_club) * d[0] + ca.sin(th_club) * d[1]
    path = ca.Function("path", [x, uu], [grip_s])
    vhead = ca.jtimes(head, q, qd)
    mayer = ca.Function("mayer", [x], [ca.sqrt(ca.dot(vhead, vhead))])
    final = ca.Function("final", [x], [ca.vertcat(th_club - 3 * np.pi / 2, th_arm - 3 * np.pi / 2)])
    inf = np.inf
    return dict(f=f, L=None, nx=10, nu=5, T=0.3, free_tf=False,
                x0=[-1.4, 3 * np.pi / 4 + 1.4, -np.pi / 2, None, None, 0, 0, 0, 0, None],
                xf=[None] * 10,
                xlb=[-1.5, -inf, -2.2, -inf, -2.8] + [-inf] * 5,
                xub=[0.6, inf, 0.6, inf, 0.0] + [inf] * 5,
                ulb=[-100, -100, -30, -60, -40], uub=[100, 100, 30, 60, 40],
                sense=-1.0, terminal=None, mayer=mayer, inv=inv, P=P,
                path=path, path_bounds=(0.04, 0.16),
                final=final, final_bounds=(0.0, 0.0),
                guess=[(-1.4, 0.3), (3 * np.pi / 4 + 1.4, 3 * np.pi / 2 - 0.3), (-np.pi / 2, 0),
                       (2.3, 4.4), (-2.2, -0.6), (0, 8), (0, 8), (0, 15), (0, 8), (0, 4)],
                project=lambda X: project_guess(phiJ, 5, X))


def build(p: dict, N: int, style: str):
    """The HS NLP (dict, lbx, ubx, lbg, ubg, x0) in the chosen graph style."""
    nx, nu, f, L = p["nx"], p.get("nu", 1), p["f"], p["L"]
    inv, P, path, final = p.get("inv"), p.get("P"), p.get("path"), p.get("final")
    ns = P.size2_out(0) if P is not None else 0          # projection slacks per interval
    sym = ca.SX.sym if style == "sx" else ca.MX.sym
    X = sym("X", nx, N + 1)
    U = sym("U", nu, N + 1)
    Xm = sym("Xm", nx, N)
    Um = sym("Um", nu, N)
    S = sym("S", ns, N)
    tf = sym("tf") if p["free_tf"] else p["T"]
    h = tf / N
    xk, xk1, xm = ca.SX.sym("xk", nx), ca.SX.sym("xk1", nx), ca.SX.sym("xm", nx)
    uk, uk1, um, hs = ca.SX.sym("uk", nu), ca.SX.sym("uk1", nu), ca.SX.sym("um", nu), ca.SX.sym("h")
    sk = ca.SX.sym("s", ns)
    fk, fk1, fm = f(xk, uk), f(xk1, uk1), f(xm, um)
    xe = xk1 - ca.mtimes(P(xk1), sk) if ns else xk1      # collocated end state
    interp = xm - 0.5 * (xk + xe) - hs / 8 * (fk - fk1)
    simpson = xe - xk - hs / 6 * (fk + 4 * fm + fk1)
    gk = [interp, simpson]
    if path is not None:
        gk += [path(xm, um), path(xk1, uk1)]
    if inv is not None:
        gk.append(inv(xk1))
    quad = hs / 6 * (L(xk, uk) + 4 * L(xm, um) + L(xk1, uk1)) if L is not None else ca.SX(0)
    I = ca.Function("I", [xk, uk, xm, um, xk1, uk1, sk, hs], [ca.vertcat(*gk), quad])
    if style == "sx":
        D, Q = [], 0
        for k in range(N):  # the inlined SX style loops here by construction
            d, q = I(X[:, k], U[:, k], Xm[:, k], Um[:, k], X[:, k + 1], U[:, k + 1], S[:, k], h)
            D.append(d)
            Q += q
        G = ca.vertcat(*D)
    else:
        d, q = I.map(N)(X[:, :N], U[:, :N], Xm, Um, X[:, 1:], U[:, 1:], S, h)
        G, Q = ca.vec(d), ca.sum2(q)
    g0 = ([path(X[:, 0], U[:, 0])] if path is not None else []) + \
         ([inv(X[:, 0])] if inv is not None else [])
    gN = [final(X[:, N])] if final is not None else []
    G = ca.vertcat(*g0, G, *gN)
    if p["terminal"] is not None:
        J = p["sense"] * X[p["terminal"], N]
    elif p.get("mayer") is not None:
        J = p["sense"] * (p["mayer"](X[:, N]) + (Q if L is not None else 0))
    else:
        J = Q
    w = [X, Xm, U, Um] + ([S] if ns else []) + ([tf] if p["free_tf"] else [])
    wv = ca.vertcat(*[ca.vec(a) for a in w])
    n = wv.numel()
    lbx, ubx = np.full(n, -np.inf), np.full(n, np.inf)
    sizes = [nx * (N + 1), nx * N, nu * (N + 1), nu * N, ns * N]
    off = np.cumsum([0] + sizes)
    view = lambda a, i, r: a[off[i]:off[i + 1]].reshape(-1, r)  # noqa: E731  one row per point
    for i, (lb, ub, r) in enumerate([(p["xlb"], p["xub"], nx), (p["xlb"], p["xub"], nx),
                                     (p["ulb"], p["uub"], nu), (p["ulb"], p["uub"], nu)]):
        view(lbx, i, r)[:] = lb
        view(ubx, i, r)[:] = ub
    for k, vals in ((0, p["x0"]), (N, p["xf"])):
        for i, v in enumerate(vals):
            if v is not None:
                lbx[off[0] + nx * k + i] = ubx[off[0] + nx * k + i] = v
    x0 = np.zeros(n)
    lin = np.linspace(0, 1, N + 1)
    mid = 0.5 * (lin[:-1] + lin[1:])
    for i in range(nx):
        if "guess" in p:
            a, b = p["guess"][i]
        else:
            a = p["x0"][i]
            b = p["xf"][i] if p["xf"][i] is not None else a
        view(x0, 0, nx)[:, i] = a + (b - a) * lin
        view(x0, 1, nx)[:, i] = a + (b - a) * mid
    if "project" in p:   # guessed configurations onto the constraint manifold
        for i in (0, 1):
            view(x0, i, nx)[:] = p["project"](view(x0, i, nx).T).T
    view(x0, 2, nu)[:] = 0.5 * (np.asarray(p["ulb"], float) + np.asarray(p["uub"], float))
    view(x0, 3, nu)[:] = 0.5 * (np.asarray(p["ulb"], float) + np.asarray(p["uub"], float))
    if p["free_tf"]:
        lbx[-1], ubx[-1] = p["tf_bounds"]
        x0[-1] = p["T"]
    x0 = np.clip(x0, lbx, ubx)
    # constraint bounds: [path_0, inv_0, N x (interp, simpson, path_m, path_k+1, inv_k+1), final]
    npath = path.size1_out(0) if path is not None else 0
    ninv = inv.size1_out(0) if inv is not None else 0
    pl, pu = p.get("path_bounds", (0, 0))
    blk_l = np.r_[np.zeros(2 * nx), np.full(2 * npath, pl), np.zeros(ninv)]
    blk_u = np.r_[np.zeros(2 * nx), np.full(2 * npath, pu), np.zeros(ninv)]
    nf = final.size1_out(0) if final is not None else 0
    fl, fu = p.get("final_bounds", (0, 0))
    lbg = np.r_[np.full(npath, pl), np.zeros(ninv), np.tile(blk_l, N), np.full(nf, fl)]
    ubg = np.r_[np.full(npath, pu), np.zeros(ninv), np.tile(blk_u, N), np.full(nf, fu)]
    assert lbg.size == G.numel()
    return {"x": wv, "f": J, "g": G}, lbx, ubx, lbg, ubg, x0


PROBLEMS = {"cart_pole": cart_pole, "goddard": goddard, "four_bar": four_bar,
            "golf_swing": golf_swing}
