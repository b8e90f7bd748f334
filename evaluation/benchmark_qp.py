"""Benchmark of the torque-to-tension QP (kangaroo_gym.allocation), as the baseline controller calls it.

Prints the median time per solve for one leg's 4-wire QP and the 10-wire whole-body QP (feasible and infeasible
torques separately; the same feasible problems through the allocator with ``solver="qpsolvers:daqp"``, through a
bare ``qpsolvers.solve_qp`` call and through a bare ``daqp.solve`` call, and for the leg with
``solver="closed-form"``, the controllers' allocator, all measured in the same run), and which backend ran.
Targets: under 20 us for the 4-wire QP (issue 2), at most 10 us for the closed form (issue 25). Figures, not
assertions: these machines are shared and noisy.

    python -m evaluation.benchmark_qp [--n 2000] [--json]
"""

from __future__ import annotations

import argparse
import json
import time

import daqp
import numpy as np
import qpsolvers

from kangaroo_gym.allocation import TensionAllocator
from kangaroo_gym.controllers.base import PLANNING_MAX_TENSION
from kangaroo_gym.physics import KangarooPhysics


def _median_us(fn, taus):
    times = np.empty(len(taus))
    for i, tau in enumerate(taus):
        t0 = time.perf_counter()
        fn(tau)
        times[i] = time.perf_counter() - t0
    return float(np.median(times) * 1e6)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=2000, help="solves per case")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    phys = KangarooPhysics(variant="planar")
    phys.reset("home")
    rng = np.random.default_rng(0)
    leg = phys.leg_moment_arm_matrix()[:4, :3]
    # the whole body: the six leg joints and the first tail joint (MuJoCo's named access for its dof)
    tail_dof = int(phys.index.tail_dof[0])
    body = np.column_stack([phys.leg_moment_arm_matrix(), phys.moment_arm_matrix()[:, tail_dof]])
    out = {}
    for name, G, n_wires in (("leg_4_wires", leg, 4), ("whole_body_10_wires", body, 10)):
        allocator = TensionAllocator(n_wires, 0.0, PLANNING_MAX_TENSION)
        taus = rng.normal(0.0, 10.0, (4 * args.n, G.shape[1]))
        feasible = np.array([allocator.solve(G, tau).feasible for tau in taus])
        eye, zeros = np.eye(n_wires), np.zeros(n_wires)
        lb, ub = np.zeros(n_wires), np.full(n_wires, PLANNING_MAX_TENSION)
        raw = _median_us(
            lambda tau: qpsolvers.solve_qp(eye, zeros, A=-G.T, b=tau, lb=lb, ub=ub, solver="daqp"),
            taus[feasible][: args.n],
        )
        through = TensionAllocator(n_wires, 0.0, PLANNING_MAX_TENSION, solver="qpsolvers:daqp")
        bare = TensionAllocator(
            n_wires, 0.0, PLANNING_MAX_TENSION
        )  # the allocator's own daqp arrays, for the bare call
        closed = TensionAllocator(n_wires, 0.0, PLANNING_MAX_TENSION, solver="closed-form")
        A, upper, lower, sense = bare.daqp_arrays(G.shape[1])
        np.negative(G.T, out=A)

        def bare_daqp(tau):
            upper[n_wires:] = tau
            return daqp.solve(eye, zeros, A, upper, lower, sense)

        out[name] = {
            "backend": allocator.solver,
            **(
                {}
                if n_wires != 4
                else {  # the closed form is for one leg only
                    "median_us_closed_form_feasible": _median_us(
                        lambda tau: closed.solve(G, tau), taus[feasible][: args.n]
                    ),
                    "median_us_closed_form_infeasible": _median_us(
                        lambda tau: closed.solve(G, tau), taus[~feasible][: args.n]
                    ),
                }
            ),
            "median_us_feasible": _median_us(lambda tau: allocator.solve(G, tau), taus[feasible][: args.n]),
            "median_us_infeasible": _median_us(lambda tau: allocator.solve(G, tau), taus[~feasible][: args.n]),
            "median_us_via_qpsolvers": _median_us(lambda tau: through.solve(G, tau), taus[feasible][: args.n]),
            "median_us_raw_solve_qp": raw,
            "median_us_raw_daqp": _median_us(bare_daqp, taus[feasible][: args.n]),
        }
    if args.json:
        print(json.dumps(out))
    else:
        for name, r in out.items():
            print(
                f"{name:20s} backend {r['backend']}: median {r['median_us_feasible']:5.1f} us per feasible solve, "
                f"{r['median_us_infeasible']:5.1f} us when infeasible (least-squares fallback); feasible, "
                f"through qpsolvers {r['median_us_via_qpsolvers']:5.1f} us; bare calls: qpsolvers.solve_qp "
                f"{r['median_us_raw_solve_qp']:5.1f} us, daqp.solve {r['median_us_raw_daqp']:5.1f} us"
            )
            if "median_us_closed_form_feasible" in r:
                print(
                    f"{'':20s} closed form: median {r['median_us_closed_form_feasible']:5.1f} us per feasible solve, "
                    f"{r['median_us_closed_form_infeasible']:5.1f} us when infeasible (the same daqp fallback)"
                )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
