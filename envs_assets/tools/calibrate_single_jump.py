"""Calibrate rotor inertia and relay friction on the single-jump replica (derivation step 7 of envs_assets/README.md).

Both are unpublished: the PROPOSED ranges (envs_assets/README.md) are rotor inertia 1.6-2.6e-4 kg m^2 (class values for an 87 mm outrunner)
and relay friction 2-5 N per wire. This grid search over those ranges runs the paper's single jump
([P] §VI-A: 9.6/19.2/1.4 N m through the QP at 145 N for 0.3 s) and scores the match with the hardware's
hip rise ~10 cm and sole lift ~3 cm: ((hip - 10 cm) / 3 cm)^2 + ((sole - 3 cm) / 2 cm)^2.

Run: PYTHONPATH=. python envs_assets/tools/calibrate_single_jump.py [--version v1|v0]
"""

import argparse
import itertools

from kangaroo_gym.experiments import single_jump
from kangaroo_gym.experiments.single_jump import SingleJumpConfig, run_single_jump

INERTIAS = (1.6e-4, 2.1e-4, 2.6e-4)  # kg m^2
FRICTIONS = (2.0, 3.5, 5.0)  # N


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--version", choices=("v1", "v0"), default="v1")
    args = parser.parse_args()
    build = single_jump.build_model
    rows = []
    try:
        for inertia, friction in itertools.product(INERTIAS, FRICTIONS):

            def patched(*args, _j=inertia, **kwargs):
                model = build(*args, **kwargs)
                model.actuator_armature[:] = _j
                return model

            single_jump.build_model = patched
            res = run_single_jump(SingleJumpConfig(relay_friction=friction, version=args.version))["result"]
            hip, sole = res["hip_rise_m"] * 100, res["sole_lift_m"] * 100
            score = ((hip - 10.0) / 3.0) ** 2 + ((sole - 3.0) / 2.0) ** 2
            rows.append((score, inertia, friction, hip, sole))
            print(
                f"J {inertia:.1e} kg m^2 ({inertia * 124.4**2:.1f} kg at the wire), friction {friction:.1f} N: "
                f"hip rise {hip:5.1f} cm, sole lift {sole:4.1f} cm, score {score:.2f}"
            )
    finally:
        single_jump.build_model = build
    best = min(rows)
    print(f"best: J {best[1]:.1e} kg m^2, friction {best[2]:.1f} N (hip {best[3]:.1f} cm, sole {best[4]:.1f} cm)")


if __name__ == "__main__":
    main()
