"""When ``codegen: auto`` compiles: gcc's time estimated from the code's size against the
evaluation time compiled C saves (measured; benchmarks/RESULTS.md, "codegen: auto")."""
from __future__ import annotations

import casadi as ca


# The cost model of ``codegen: auto`` (measured 2026-12-15 on the 2-core Intel Xeon build
# machine, gcc 12.2 -O1, CasADi 3.8.2; models: the shipped hager, cart_pole, four_bar and
# golf_swing configs and synthetic linear models x_i' = -x_i + u with 50, 100 and 300 states and
# a dense 30-state one; see benchmarks/RESULTS.md, "codegen: auto"). Per model, with I the
# total SX instructions of the four interval Functions and B the sum over them of
# (input + output nonzeros) x work-vector size (each nonzero is a branch in the generated C,
# and gcc's SSA updates cost per branch and live variable), gcc takes
#     t = 0.08 s + 55 us * I + 1.1e-9 s * B**1.55
# within a factor 1.5 from 0.09 s (hager) to 211 s and 3.5 GB (300 linear states, I = 43k,
# where a linear-in-I model predicts 2 s). Compiled C saves 4.3 ns per instruction and
# evaluation over CasADi's SX virtual machine (golf swing 4.3, four_bar 4.6, cart_pole 1.6,
# linear 50 states 1.3), and a solve evaluates each interval Function about once per Ipopt
# iteration (shipped configs: 11 to 180 iterations; ITERATIONS is the estimate).
COMPILE_FIXED_S, COMPILE_S_PER_INSTRUCTION = 0.08, 55e-6
COMPILE_BRANCH_COEFF, COMPILE_BRANCH_POWER = 1.1e-9, 1.55
SAVING_S_PER_INSTRUCTION = 4.3e-9
ITERATIONS = 100
FREE_COMPILE_S = 5.0   # auto compiles whatever is estimated to take less than this
REUSE = 3              # solves of one model that a cached library is expected to serve


def estimate_compile_s(instructions: int, branch_work: float) -> float:
    """gcc -O1 seconds for code of ``instructions`` SX instructions and ``branch_work``
    (sum of (input + output nonzeros) x work size), by the measured model above."""
    return (COMPILE_FIXED_S + COMPILE_S_PER_INSTRUCTION * instructions
            + COMPILE_BRANCH_COEFF * branch_work ** COMPILE_BRANCH_POWER)


def estimate_saving_s(instructions: int, evaluations: float) -> float:
    """Seconds compiled C saves over SX for ``evaluations`` calls of all the Functions."""
    return SAVING_S_PER_INSTRUCTION * instructions * evaluations


def decide(compile_s: float, saving_s: float) -> str | None:
    """None to compile, else why not ("auto: compile ~89 s > saving ~0.9 s x 3 solves").
    The library is cached per model, so it serves every later solve of the model on any
    mesh: a compile repaid within REUSE solves is worth it (the golf swing: ~12 s against
    ~6.7 s saved per solve)."""
    if compile_s <= FREE_COMPILE_S or compile_s <= REUSE * saving_s:
        return None
    return (f"auto: compile ~{_secs(compile_s)} s > saving ~{_secs(saving_s)} s "
            f"x {REUSE} solves")


def auto_reason(functions: list[ca.Function], intervals: int) -> str | None:
    """decide() for the SX ``functions``, each evaluated ``intervals`` times per iteration."""
    instructions = sum(f.n_instructions() for f in functions)
    branch_work = sum((f.nnz_in() + f.nnz_out()) * f.sz_w() for f in functions)
    return decide(estimate_compile_s(instructions, branch_work),
                  estimate_saving_s(instructions, intervals * ITERATIONS))


def _secs(x: float) -> str:
    return f"{x:.0f}" if x >= 10 else f"{x:.1f}" if x >= 0.1 else f"{x:.2g}"
