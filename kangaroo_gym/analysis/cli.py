"""Command line of the design analysis: ``python -m kangaroo_gym.analysis``.

    python -m kangaroo_gym.analysis                     # the paper's gait on our leg; table + plots
    python -m kangaroo_gym.analysis --json              # one JSON object (gait, checks, arrangements), no files
    python -m kangaroo_gym.analysis --arm-scale 1.5 --foot 0.15 --pitch 30
    python -m kangaroo_gym.analysis --sweep arm_scale 1 3 5   # peaks per wire over 5 values of one parameter

Plots go to ``--out`` (default ``outputs/analysis``): stance stick figure, muscle tension and speed, joints
(a sweep writes one sweep plot). Inputs that cannot make a gait (negative speed, a COG out of the leg's reach...)
end with an error message naming the problem and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .explore import PAPER_FINDING, SWEEPABLE, DesignConfig, run_analysis, summarize, sweep

DEFAULT_OUT = Path("outputs") / "analysis"


def _parser() -> argparse.ArgumentParser:
    d = DesignConfig()
    p = argparse.ArgumentParser(
        prog="python -m kangaroo_gym.analysis",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    g = p.add_argument_group("gait ([P] table 'Physical parameters used in analysis by motion trajectory')")
    g.add_argument("--speed", type=float, default=d.speed, help="horizontal COG speed, m/s (paper 2)")
    g.add_argument("--stance-shift", type=float, default=d.stance_shift, help="COG travel in stance, m (paper 0.4)")
    g.add_argument("--flight-shift", type=float, default=d.flight_shift, help="COG travel in flight, m (paper 0.6)")
    g.add_argument(
        "--touchdown-height",
        type=float,
        default=d.touchdown_height,
        help=f"COG height above the toe at touchdown, m (PROPOSED {d.touchdown_height})",
    )
    g.add_argument("--pitch", type=float, default=d.pitch_deg, help="torso pitch in stance, deg nose-up (PROPOSED 20)")
    g.add_argument(
        "--foot-angle",
        type=float,
        default=d.foot_angle_deg,
        help="foot inclination at mid-stance, deg heel-up (PROPOSED 20)",
    )
    leg = p.add_argument_group("leg design")
    leg.add_argument("--thigh", type=float, default=None, help="thigh length, m (robot model: 0.18)")
    leg.add_argument("--shank", type=float, default=None, help="shank length, m (robot model: 0.30)")
    leg.add_argument("--foot", type=float, default=None, help="ankle-to-toe length, m (robot model: 0.20)")
    leg.add_argument("--arm-scale", type=float, default=d.arm_scale, help="every moment arm times this factor")
    leg.add_argument(
        "--body-mass",
        type=float,
        default=d.body_mass,
        help="body mass carried by the leg, kg (paper 14; 7 = two legs sharing it)",
    )
    leg.add_argument(
        "--link-masses",
        type=float,
        nargs=3,
        default=(d.thigh_mass, d.shank_mass, d.foot_mass),
        metavar=("THIGH", "SHANK", "FOOT"),
        help="kg (paper 0.3 0.5 0.4)",
    )
    leg.add_argument("--f-max", type=float, default=d.f_max, help="QP tension cap, N (module 500)")
    n = p.add_argument_group("numerics and output")
    n.add_argument("--divisions", type=int, default=d.divisions, help="divisions of the stance phase (200)")
    n.add_argument("--order", type=int, choices=(2, 4), default=d.order, help="finite-difference order (4)")
    n.add_argument(
        "--sweep",
        nargs=4,
        metavar=("PARAM", "START", "STOP", "N"),
        default=None,
        help=f"sweep one parameter over N values from START to STOP; PARAM one of: {', '.join(SWEEPABLE)}",
    )
    n.add_argument("--json", action="store_true", help="print one JSON object and write no files")
    n.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder for plots (default {DEFAULT_OUT})")
    n.add_argument("--no-plots", action="store_true", help="write no plots")
    return p


def _config(args) -> DesignConfig:
    return DesignConfig(
        speed=args.speed,
        stance_shift=args.stance_shift,
        flight_shift=args.flight_shift,
        touchdown_height=args.touchdown_height,
        pitch_deg=args.pitch,
        foot_angle_deg=args.foot_angle,
        thigh=args.thigh,
        shank=args.shank,
        foot=args.foot,
        body_mass=args.body_mass,
        thigh_mass=args.link_masses[0],
        shank_mass=args.link_masses[1],
        foot_mass=args.link_masses[2],
        arm_scale=args.arm_scale,
        f_max=args.f_max,
        divisions=args.divisions,
        order=args.order,
    )


def _fmt(x, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def print_report(summary: dict, out=None) -> None:
    """The human-readable report: gait, checks, then the per-muscle table of each arrangement."""
    out = out if out is not None else sys.stdout
    g, c = summary["gait"], summary["checks"]
    cfg = summary["config"]
    w = out.write
    w("Gait (closed form; [P] §III-B):\n")
    w(
        f"  horizontal speed {g['speed_m_s']:.2f} m/s, stance shift {g['stance_shift_m']:.2f} m, "
        f"flight shift {g['flight_shift_m']:.2f} m, touchdown COG height {g['touchdown_height_m']:.3f} m\n"
    )
    w(
        f"  stance {g['stance_time_s']:.3f} s   flight {g['flight_time_s']:.3f} s   lift-off vertical speed "
        f"{g['liftoff_vertical_speed_m_s']:.3f} m/s   stance dip {g['stance_dip_m']:.4f} m   apex rise "
        f"{g['apex_rise_m']:.4f} m\n"
    )
    w(
        f"  ground force peak {g['peak_ground_force_N']:.0f} N (inverse dynamics {g['peak_ground_force_ID_N']:.0f} N),"
        f" stance mean {g['mean_stance_ground_force_N']:.0f} N, on {g['mass_kg']:.1f} kg\n"
    )
    w(
        f"Leg: thigh {cfg['thigh']:.3f} m, shank {cfg['shank']:.3f} m, foot {cfg['foot']:.3f} m, moment arms x"
        f"{cfg['arm_scale']:g}; torso pitch {cfg['pitch_deg']:.1f} deg, mid-stance foot angle "
        f"{_fmt(cfg['foot_angle_deg'], '.1f')} deg\n"
    )
    tq = g["peak_joint_torque_Nm"]
    w(
        f"Inverse dynamics (toe torque 0, tail moment on the body): peak |torque| hip {tq['hip']:.1f}, knee "
        f"{tq['knee']:.1f}, ankle {tq['ankle']:.1f} N m; tail {g['peak_tail_pitch_moment_Nm']:.1f} N m\n"
    )
    w(
        f"Checks: differentiation N={c['divisions']} (order {c['differentiation_order']}), change at 2N "
        f"vel {c['velocity_change_at_2N']:.1e} acc {c['acceleration_change_at_2N']:.1e} "
        f"({'converged' if c['differentiation_converged'] else 'NOT CONVERGED: raise --divisions'}); "
        f"toe torque {c['max_toe_torque_Nm']:.1e} N m; heel clearance >= {c['min_heel_clearance_m'] * 100:.1f} cm\n"
    )
    if "forward_max_joint_error_rad" in c:
        w(
            f"  forward simulation of the computed torques + tail moment (open loop, RK4): max error joints "
            f"{c['forward_max_joint_error_rad']:.1e} rad, COG {c['forward_max_cog_error_m'] * 1000:.4f} mm, "
            f"pitch {c['forward_max_pitch_error_rad']:.1e} rad\n"
        )
    if c["joint_range_violations"]:
        w(f"  WARNING: outside the robot's joint ranges: {c['joint_range_violations']}\n")
    if c["min_heel_clearance_m"] < 0:
        w("  WARNING: the heel goes below the toe: the sole would touch the ground (raise --foot-angle)\n")
    for name, arr in summary["arrangements"].items():
        w(f"\n{name}: {arr['description']}\n")
        w(
            f"  {'muscle':20s} {'peak T':>8s} {'required':>9s} {'peak v':>7s} {'peak P':>7s} {'req. P':>8s}  "
            f"{'speed-limit':>11s}\n"
        )
        w(f"  {'':20s} {'(N)':>8s} {'T (N)':>9s} {'(m/s)':>7s} {'(W)':>7s} {'(W)':>8s}  {'ok':>11s}\n")
        for mu in arr["muscles"]:
            w(
                f"  {mu['name']:20s} {mu['peak_tension_N']:8.0f} {_fmt(mu['required_peak_tension_N'], '9.0f')} "
                f"{mu['peak_speed_m_s']:7.2f} {mu['peak_power_W']:7.0f} {_fmt(mu['required_peak_power_W'], '8.0f')}  "
                f"{'yes' if mu['within_speed_limit'] else 'NO':>11s}\n"
            )
        n_inst = c["divisions"] + 1
        verdict = "FEASIBLE" if arr["feasible"] else "NOT feasible"
        w(
            f"  {verdict} under the module limits ({arr['f_max_N']:.0f} N, speed-dependent limit): QP infeasible at "
            f"{arr['qp_infeasible_instants']}/{n_inst} instants"
        )
        if arr["qp_infeasible_time_ranges_s"]:
            w(" (t = " + ", ".join(f"{a:.3f}-{b:.3f}" for a, b in arr["qp_infeasible_time_ranges_s"]) + " s)")
        if arr["unreachable_instants"]:
            w(f"; torques not producible by pulling at all at {arr['unreachable_instants']} instants")
        w("\n")
        if arr.get("min_spanning_margin") is not None:
            w(
                f"  positive-spanning margin of the wires over the stance: min {arr['min_spanning_margin']:+.3f} "
                f"(< 0: some torque cannot be produced by pulling)\n"
            )
        cmp_ = arr["comparison_with_paper"]
        if cmp_.get("loaded_muscles") is not None:
            lo, hi = cmp_["loaded_peak_tension_range_N"]
            vlo, vhi = cmp_["loaded_peak_speed_range_m_s"]
            w(
                f"  vs paper ({PAPER_FINDING['text']}):\n    here {cmp_['loaded_muscles']} loaded muscles at "
                f"{lo:.0f}-{hi:.0f} N required, {vlo:.2f}-{vhi:.2f} m/s; near zero: "
                f"{', '.join(cmp_['near_zero_muscles']) or 'none'}\n"
            )


def print_sweep(parameter: str, rows: list[dict], out=None) -> None:
    out = out if out is not None else sys.stdout
    w = out.write
    w(
        f"Sweep over {parameter}: required peak tension (N) / peak speed (m/s) per wire; feasible under the module "
        f"limits\n"
    )
    for r in rows:
        if "error" in r:
            w(f"  {parameter}={r['value']:g}: error: {r['error']}\n")
            continue
        for name, arr in r["arrangements"].items():
            cells = " ".join(
                f"{_fmt(mu['required_peak_tension_N'], '7.0f')}/{mu['peak_speed_m_s']:4.2f}" for mu in arr["muscles"]
            )
            w(f"  {parameter}={r['value']:<8g} {name:17s} {cells}  {'feasible' if arr['feasible'] else 'infeasible'}\n")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        base = _config(args)
        if args.sweep is not None:
            param, start, stop, count = args.sweep
            try:
                start, stop, count = float(start), float(stop), int(count)
            except ValueError:
                raise ValueError("--sweep needs PARAM START STOP N with numbers START, STOP and an integer N") from None
            if count < 2:
                raise ValueError("--sweep needs N >= 2 values")
            rows = sweep(base, param, np.linspace(start, stop, count))
            if args.json:
                print(json.dumps({"sweep": {"parameter": param, "rows": rows}}, allow_nan=False))
                return 0
            print_sweep(param, rows)
            if not args.no_plots:
                from .plots import plot_sweep

                args.out.mkdir(parents=True, exist_ok=True)
                print(f"wrote {plot_sweep(param, rows, args.out / f'sweep_{param}.png')}")
            return 0
        analysis = run_analysis(base)
        summary = summarize(analysis)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(summary, allow_nan=False))
        return 0
    print_report(summary)
    if not args.no_plots:
        from .plots import plot_joints, plot_muscles, plot_stick_figure

        args.out.mkdir(parents=True, exist_ok=True)
        paths = [
            plot_stick_figure(analysis, args.out / "stance_stick_figure.png"),
            plot_muscles(analysis, args.out / "muscle_tension_speed.png"),
            plot_joints(analysis, args.out / "joints.png"),
        ]
        (args.out / "analysis.json").write_text(json.dumps(summary, indent=2, allow_nan=False))
        print("\nwrote " + ", ".join(str(p) for p in paths + [args.out / "analysis.json"]))
    return 0
