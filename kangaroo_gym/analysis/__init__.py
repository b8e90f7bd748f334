"""The paper's leg-design analysis made executable ([P] §III-B): ``python -m kangaroo_gym.analysis``.

Three steps, one module each, on a planar one-leg model with the paper's masses and the robot model's geometry:

1. ``trajectory``: the COG path of continuous jumping (sine in stance, parabola in flight) and the derived gait.
2. ``kinematics``: inverse kinematics along the stance (toe fixed, torso pitch given) and numerical
   differentiation with a convergence check in the number of divisions.
3. ``dynamics``: inverse dynamics with a zero toe torque and the tail's moment on the body (MuJoCo's
   ``mj_inverse`` on the analysis model of ``model``), checked by forward simulation.
4. ``muscles``: wire tensions by the QP at every instant and wire speeds from the wire lengths, for the
   arrangements of ``arrangements`` (the paper's simplified leg and our model's torso-routed wiring).

``explore`` runs it all for one design (``DesignConfig``) or a sweep over one parameter; ``cli`` is the command.
"""

from .explore import DesignConfig, run_analysis, summarize, sweep
from .trajectory import Gait

__all__ = ["DesignConfig", "Gait", "run_analysis", "summarize", "sweep"]
