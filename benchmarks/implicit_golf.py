"""Experiment: the golf swing's Hermite-Simpson NLP with explicit dynamics (the hand-written
form of benchmarks/handwritten.py: qdd, lam from the KKT system by Cholesky in SX) against
implicit dynamics (qdd, lam decision variables at every collocation point, with
M qdd - Jc^T lam - F = 0 and Jc qdd + Jcdot qd + Baumgarte terms = 0 as constraints).

    python benchmarks/implicit_golf.py N exp|imp jit|none    one solve, a JSON line
    python benchmarks/implicit_golf.py instr                  SX sizes of one interval

Measured numbers: benchmarks/RESULTS.md, "Implicit dynamics (experiment)". Not part of ocp.
"""
import sys, time, json
import casadi as ca
import numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent))
import handwritten as hw   # the hand-written builders (explicit variant)


def mechanics_parts(q, qd, u, bodies, gravity, Phi, B, alpha, beta):
    """The hand-written golf model's implicit residual res(x, u, [qdd; lam]) and, for the
    initial guess only, its explicit [qdd; lam] (hw.kkt_solve)."""
    n, c = q.numel(), Phi.numel()
    M, F, Jc, _, b = hw.mechanics_terms(q, qd, u, bodies, gravity, Phi, B, alpha, beta)
    qdd, lam = ca.SX.sym("qdd", n), ca.SX.sym("lam", c)
    x, a = ca.vertcat(q, qd), ca.vertcat(qdd, lam)
    res = ca.Function("res", [x, u, a], [ca.vertcat(ca.mtimes(M, qdd) - ca.mtimes(Jc.T, lam) - F,
                                                   ca.mtimes(Jc, qdd) - b)])
    aex = ca.Function("aex", [x, u], [ca.vertcat(*hw.kkt_solve(M, F, Jc, b))])
    return res, aex


def golf_parts():
    """Re-create the golf swing model to get res/aex (same numbers as hw.golf_swing)."""
    captured = {}
    orig = hw.constrained_mechanics
    def spy(*args):
        captured["args"] = args
        return orig(*args)
    hw.constrained_mechanics = spy
    p = hw.golf_swing()
    hw.constrained_mechanics = orig
    res, aex = mechanics_parts(*captured["args"])
    p["res"], p["aex"], p["n"], p["c"] = res, aex, 5, 1
    return p


def interval_functions(p, implicit):
    nx, nu, f = p["nx"], p["nu"], p["f"]
    inv, P, path = p["inv"], p["P"], p["path"]
    ns = P.size2_out(0)
    n, c = p["n"], p["c"]; na = n + c
    xk, xk1, xm = ca.SX.sym("xk", nx), ca.SX.sym("xk1", nx), ca.SX.sym("xm", nx)
    uk, uk1, um, hs = ca.SX.sym("uk", nu), ca.SX.sym("uk1", nu), ca.SX.sym("um", nu), ca.SX.sym("h")
    sk = ca.SX.sym("s", ns)
    ak, am, ak1 = ca.SX.sym("ak", na), ca.SX.sym("am", na), ca.SX.sym("ak1", na)
    if implicit:
        fx = lambda x, a: ca.vertcat(x[n:], a[:n])
        fk, fm, fk1 = fx(xk, ak), fx(xm, am), fx(xk1, ak1)
    else:
        fk, fk1, fm = f(xk, uk), f(xk1, uk1), f(xm, um)
    xe = xk1 - ca.mtimes(P(xk1), sk)
    interp = xm - 0.5 * (xk + xe) - hs / 8 * (fk - fk1)
    simpson = xe - xk - hs / 6 * (fk + 4 * fm + fk1)
    gk = [interp, simpson, path(xm, um), path(xk1, uk1), inv(xk1)]
    if implicit:
        gk += [p["res"](xm, um, am), p["res"](xk1, uk1, ak1)]
    args = [xk, uk, xm, um, xk1, uk1, sk] + ([ak, am, ak1] if implicit else []) + [hs]
    I = ca.Function("I", args, [ca.vertcat(*gk)])
    return I, args


def build(p, N, implicit):
    nx, nu = p["nx"], p["nu"]
    inv, P, path, final = p["inv"], p["P"], p["path"], p["final"]
    ns = P.size2_out(0); n, c = p["n"], p["c"]; na = n + c
    X = ca.MX.sym("X", nx, N + 1); U = ca.MX.sym("U", nu, N + 1)
    Xm = ca.MX.sym("Xm", nx, N); Um = ca.MX.sym("Um", nu, N); S = ca.MX.sym("S", ns, N)
    A = ca.MX.sym("A", na, N + 1); Am = ca.MX.sym("Am", na, N)
    h = p["T"] / N
    I, _ = interval_functions(p, implicit)
    ins = [X[:, :N], U[:, :N], Xm, Um, X[:, 1:], U[:, 1:], S]
    if implicit:
        ins += [A[:, :N], Am, A[:, 1:]]
    d = I.map(N)(*ins, h)
    G = ca.vec(d)
    g0 = [path(X[:, 0], U[:, 0]), inv(X[:, 0])]
    if implicit:
        g0.append(p["res"](X[:, 0], U[:, 0], A[:, 0]))
    G = ca.vertcat(*g0, G, final(X[:, N]))
    J = p["sense"] * p["mayer"](X[:, N])
    w = [X, Xm, U, Um, S] + ([A, Am] if implicit else [])
    wv = ca.vertcat(*[ca.vec(a) for a in w])
    nw = wv.numel()
    lbx, ubx = np.full(nw, -np.inf), np.full(nw, np.inf)
    sizes = [nx * (N + 1), nx * N, nu * (N + 1), nu * N, ns * N] + ([na * (N + 1), na * N] if implicit else [])
    off = np.cumsum([0] + sizes)
    view = lambda a, i, r: a[off[i]:off[i + 1]].reshape(-1, r)
    for i, (lb, ub, r) in enumerate([(p["xlb"], p["xub"], nx), (p["xlb"], p["xub"], nx),
                                     (p["ulb"], p["uub"], nu), (p["ulb"], p["uub"], nu)]):
        view(lbx, i, r)[:] = lb; view(ubx, i, r)[:] = ub
    for k, vals in ((0, p["x0"]), (N, p["xf"])):
        for i, v in enumerate(vals):
            if v is not None:
                lbx[off[0] + nx * k + i] = ubx[off[0] + nx * k + i] = v
    x0 = np.zeros(nw)
    lin = np.linspace(0, 1, N + 1); mid = 0.5 * (lin[:-1] + lin[1:])
    for i in range(nx):
        a, b = p["guess"][i]
        view(x0, 0, nx)[:, i] = a + (b - a) * lin
        view(x0, 1, nx)[:, i] = a + (b - a) * mid
    for i in (0, 1):
        view(x0, i, nx)[:] = p["project"](view(x0, i, nx).T).T
    umid = 0.5 * (np.asarray(p["ulb"], float) + np.asarray(p["uub"], float))
    view(x0, 2, nu)[:] = umid; view(x0, 3, nu)[:] = umid
    x0 = np.clip(x0, lbx, ubx)
    if implicit:  # a = [qdd; lam] consistent with the (clipped) state/control guess
        for i_x, i_u, i_a in ((0, 2, 5), (1, 3, 6)):
            Xg, Ug = view(x0, i_x, nx).T, view(x0, i_u, nu).T
            view(x0, i_a, na)[:] = np.array(p["aex"].map(Xg.shape[1])(Xg, Ug)).T
    npath, ninv, nf = 1, 2, 2
    pl, pu = p["path_bounds"]
    nres = na if implicit else 0
    blk_l = np.r_[np.zeros(2 * nx), np.full(2 * npath, pl), np.zeros(ninv), np.zeros(2 * nres)]
    blk_u = np.r_[np.zeros(2 * nx), np.full(2 * npath, pu), np.zeros(ninv), np.zeros(2 * nres)]
    lbg = np.r_[np.full(npath, pl), np.zeros(ninv), np.zeros(nres), np.tile(blk_l, N), np.zeros(nf)]
    ubg = np.r_[np.full(npath, pu), np.zeros(ninv), np.zeros(nres), np.tile(blk_u, N), np.zeros(nf)]
    assert lbg.size == G.numel(), (lbg.size, G.numel())
    return {"x": wv, "f": J, "g": G}, lbx, ubx, lbg, ubg, x0


def interval_hess_instr(p, implicit):
    I, args = interval_functions(p, implicit)
    z = ca.vertcat(*args[:-1]); hs = args[-1]
    lam = ca.SX.sym("lam", I.size1_out(0))
    Lg = ca.dot(lam, I(*args))
    H = ca.hessian(Lg, z)[0]
    Hf = ca.Function("H", [z, hs, lam], [ca.triu(H)])
    Jf = ca.Function("J", [z, hs], [ca.jacobian(I(*args), z)])
    return Hf.n_instructions(), Jf.n_instructions(), I.n_instructions(), Hf.nnz_out(0)


def run(N, implicit, mode):
    p = golf_parts()
    nlp, lbx, ubx, lbg, ubg, x0 = build(p, N, implicit)
    opts = {"ipopt.tol": 1e-8, "ipopt.mumps_pivtol": 1e-4, "ipopt.print_level": 0,
            "print_time": False}
    if mode == "jit":
        opts.update({"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"], "verbose": False}})
    t0 = time.perf_counter()
    solver = ca.nlpsol("S", "ipopt", nlp, opts)
    t_setup = time.perf_counter() - t0
    hl = solver.get_function("nlp_hess_l"); jg = solver.get_function("nlp_jac_g")
    nnzH = hl.sparsity_out(0).nnz(); nnzJ = jg.sparsity_out(1).nnz()
    t0 = time.perf_counter()
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    t_solve = time.perf_counter() - t0
    st = solver.stats()
    t_eval = sum(v for k, v in st.items() if k.startswith("t_wall_nlp_"))
    out = dict(N=N, form="implicit" if implicit else "explicit", mode=mode,
               status=st["return_status"], iters=st["iter_count"], cost=-float(sol["f"]),
               t_setup=t_setup, t_solve=t_solve, t_total_casadi=st.get("t_wall_total"),
               t_eval=t_eval, t_ipopt=t_solve - t_eval,
               evals={k: (st[k], st.get(k.replace("t_wall_", "n_call_"))) for k in st if k.startswith("t_wall_nlp_")},
               nvar=nlp["x"].numel(), ncon=nlp["g"].numel(), nnzH=nnzH, nnzJ=nnzJ)
    return out


if __name__ == "__main__":
    if sys.argv[1] == "instr":
        p = golf_parts()
        for imp in (False, True):
            print("implicit" if imp else "explicit", "H_instr, J_instr, g_instr, H_nnz(triu) =",
                  interval_hess_instr(p, imp))
    else:
        N = int(sys.argv[1]); implicit = sys.argv[2] == "imp"; mode = sys.argv[3]
        print(json.dumps(run(N, implicit, mode)))
