"""Command line for the paper's experiments.

    python -m kangaroo_gym.experiments single-jump [--max-tension 190] [--json] [--out DIR] [--no-video]
    python -m kangaroo_gym.experiments tail-bend [--json] [--out DIR]

Without ``--json`` a summary is printed and a plot (PNG; and for single-jump a headless MP4 video) is written to
``--out`` (default ``outputs/<experiment>``). With ``--json`` one JSON object is printed and nothing is written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m kangaroo_gym.experiments",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="experiment", required=True)
    sj = sub.add_parser("single-jump", help="hung single jump, constant joint torques through the QP ([P] §VI-A)")
    sj.add_argument("--max-tension", type=float, default=145.0, help="QP tension cap, N (paper: 145; high jump 190)")
    sj.add_argument("--duration", type=float, default=0.3, help="push duration, s (paper: 0.3)")
    sj.add_argument(
        "--torques",
        type=float,
        nargs=3,
        default=(9.6, 19.2, 1.4),
        metavar=("HIP", "KNEE", "ANKLE"),
        help="constant extension torques per leg, N m (paper: 9.6 19.2 1.4)",
    )
    sj.add_argument("--command-delay", type=float, default=0.0, help="transport delay of the commands, s")
    sj.add_argument(
        "--reference-tension",
        type=float,
        default=None,
        metavar="N",
        help="QP objective ||f - f_ref||^2 with this f_ref (N) instead of the paper's ||f||^2: keeps "
        "every wire off its lower bound (not the paper's QP; see kangaroo_gym/allocation.py)",
    )
    sj.add_argument("--variant", choices=("planar", "3d"), default="planar")
    sj.add_argument("--version", choices=("v1", "v0"), default="v1", help="the robot model (default v1)")
    sj.add_argument("--no-video", action="store_true", help="skip the MP4 video")
    tb = sub.add_parser("tail-bend", help="tail with constant and anti-phase sinusoidal tensions ([P] §VI-B)")
    tb.add_argument("--variant", choices=("planar", "3d"), default="planar")
    for q in (sj, tb):
        q.add_argument("--json", action="store_true", help="print one JSON object and write no files")
        q.add_argument("--out", type=Path, default=None, help="output folder (default outputs/<experiment>)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if not args.json:
        os.environ.setdefault("MUJOCO_GL", "egl")
    from . import SingleJumpConfig, run_single_jump, run_tail_bend
    from .plots import plot_single_jump, plot_tail_bend, write_video

    out = args.out or Path("outputs") / args.experiment
    if args.experiment == "single-jump":
        if args.max_tension <= 0 or args.duration <= 0:
            print("error: --max-tension and --duration must be positive", file=sys.stderr)
            return 2
        cfg = SingleJumpConfig(
            variant=args.variant,
            version=args.version,
            torques=tuple(args.torques),
            max_tension=args.max_tension,
            push_duration=args.duration,
            command_delay=args.command_delay,
            qp_reference=args.reference_tension,
            record_video=not (args.json or args.no_video),
        )
        run = run_single_jump(cfg)
        res = run["result"]
        if args.json:
            print(json.dumps(res))
            return 0
        out.mkdir(parents=True, exist_ok=True)
        print(f"single jump ({cfg.variant}, cap {cfg.max_tension:g} N, {cfg.push_duration:g} s push):")
        print(f"  hip rise  {res['hip_rise_m'] * 100:6.1f} cm   (paper hardware ~10 cm)")
        print(f"  sole lift {res['sole_lift_m'] * 100:6.1f} cm   (paper hardware ~3 cm)")
        for name, val in res["peak_tension_N"].items():
            print(f"  peak tension {name:28s} {val:6.1f} N")
        print(f"  peak electrical power {res['peak_electrical_power_W']:.0f} W")
        paths = [plot_single_jump(run, out / "single_jump.png")]
        if run["frames"]:
            paths.append(write_video(run["frames"], out / "single_jump.mp4", fps=cfg.video_fps))
        (out / "single_jump.json").write_text(json.dumps(res, indent=2))
        paths.append(out / "single_jump.json")
    else:
        run = run_tail_bend(args.variant)
        res = run["result"]
        if args.json:
            print(json.dumps(res))
            return 0
        out.mkdir(parents=True, exist_ok=True)
        print("tail bend (torso fixed):")
        for name, case in res["constant"].items():
            print(
                f"  {name:20s} upper {case['upper_N']:5.0f} N lower {case['lower_N']:5.0f} N: tip dz "
                f"{case['tip_dz_m'] * 100:6.1f} cm, joints at limit {case['joints_at_limit']}"
            )
        for name, case in res["stiffness"].items():
            print(f"  tip drop under {20:.0f} N test load, {name}: {case['tip_drop_under_load_m'] * 100:.1f} cm")
        print(f"  anti-phase sinusoid stable: {res['sinusoid']['stable']}")
        paths = [plot_tail_bend(run, out / "tail_bend.png")]
        (out / "tail_bend.json").write_text(json.dumps(res, indent=2))
        paths.append(out / "tail_bend.json")
    for p in paths:
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
