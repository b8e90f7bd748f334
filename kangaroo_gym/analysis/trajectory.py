"""Step 1 of the paper's design analysis: the COG trajectory of continuous jumping ([P] §III-B).

The horizontal COG speed is constant; the vertical COG path is a sine in stance and a parabola (free flight) in
the flight phase, position and velocity continuous where the phases switch. With horizontal speed ``v``, stance
shift ``D_s`` and flight shift ``D_f`` everything follows in closed form (g the gravity):

    stance time      T_s = D_s / v                      flight time   T_f = D_f / v
    lift-off speed   w   = g T_f / 2                    (the flight parabola lands with -w: the gait is periodic)
    stance           z(t) = h - A sin(pi t / T_s),       A = w T_s / pi   (z'(0) = -w, z'(T_s) = +w)
    flight           z(t) = h + w t' - g t'^2 / 2,       t' = t - T_s, apex rise w^2 / (2 g)
    ground force     m (g + z''): peak m (g + w pi / T_s) at mid-stance, stance mean m (g + 2 w / T_s) = m g T / T_s

With the paper's values (2 m/s, 0.4 m, 0.6 m): T_s 0.2 s, T_f 0.3 s, w 1.47 m/s, dip A 0.094 m, apex 0.110 m
(the paper's design gait). ``h``, the COG height above the toe at touchdown, is not in the paper: it sets where the stance
happens in the leg's workspace (PROPOSED default in ``DEFAULT_TOUCHDOWN_HEIGHT``).

Frame: x forward, z up, origin at the stance toe; the toe is placed under the COG at mid-stance (a symmetric stance,
Raibert's neutral point: with a constant horizontal speed the horizontal ground force is zero).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81  # m/s^2, the robot model's (envs_assets: option gravity)
PAPER_SPEED = 2.0  # m/s, [P] table "Physical parameters used in analysis by motion trajectory"
PAPER_STANCE_SHIFT = 0.4  # m, [P] same table: horizontal COG shift in the stance phase
PAPER_FLIGHT_SHIFT = 0.6  # m, [P] same table: horizontal COG shift in the flight phase
#: COG height above the toe at touchdown and lift-off (m). PROPOSED: with the robot's leg (0.68 m), the torso
#: pitched 20 deg and a 20 deg mid-stance foot it keeps every joint inside the wiring's working range
#: (robot.WORKING_RANGE) over the whole stance; 0.55 m crouches the knee past it, 0.65 m is beyond the leg's reach
#: at touchdown. The peak hip and ankle torques hardly depend on it (1 % over 0.52-0.62 m; knee 42-54 N m).
DEFAULT_TOUCHDOWN_HEIGHT = 0.60


@dataclass(frozen=True)
class Gait:
    """Continuous-jumping COG trajectory.

    Args:
        speed: horizontal COG speed (m/s), > 0.
        stance_shift: horizontal COG travel during stance (m), > 0.
        flight_shift: horizontal COG travel during flight (m), > 0.
        touchdown_height: COG height above the toe at touchdown and lift-off (m), > 0.
        gravity: m/s^2.
    """

    speed: float = PAPER_SPEED
    stance_shift: float = PAPER_STANCE_SHIFT
    flight_shift: float = PAPER_FLIGHT_SHIFT
    touchdown_height: float = DEFAULT_TOUCHDOWN_HEIGHT
    gravity: float = GRAVITY

    def __post_init__(self):
        for name in ("speed", "stance_shift", "flight_shift", "touchdown_height", "gravity"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float, np.floating)) and np.isfinite(value) and value > 0.0):
                raise ValueError(f"gait {name} must be a positive finite number, got {value!r}")
        if self.stance_dip >= self.touchdown_height:
            raise ValueError(
                f"the stance dip {self.stance_dip:.3f} m would take the COG to or below the toe "
                f"(touchdown height {self.touchdown_height:.3f} m): this gait cannot be realized"
            )

    # -- closed form ----------------------------------------------------------------------------------------------
    @property
    def stance_time(self) -> float:
        return self.stance_shift / self.speed

    @property
    def flight_time(self) -> float:
        return self.flight_shift / self.speed

    @property
    def period(self) -> float:
        return self.stance_time + self.flight_time

    @property
    def liftoff_speed(self) -> float:
        """Vertical COG speed at lift-off (m/s); the landing speed is its negative."""
        return self.gravity * self.flight_time / 2.0

    @property
    def stance_dip(self) -> float:
        """Depth of the COG's sine dip below the touchdown height (m)."""
        return self.liftoff_speed * self.stance_time / np.pi

    @property
    def apex_rise(self) -> float:
        """Height of the flight apex above the lift-off height (m)."""
        return self.liftoff_speed**2 / (2.0 * self.gravity)

    @property
    def peak_vertical_acceleration(self) -> float:
        """Largest upward COG acceleration (m/s^2), at mid-stance."""
        return self.stance_dip * (np.pi / self.stance_time) ** 2

    def ground_force(self, mass: float) -> tuple[float, float]:
        """(peak, stance mean) vertical ground force (N) on a robot of ``mass`` kg."""
        return (
            mass * (self.gravity + self.peak_vertical_acceleration),
            mass * self.gravity * self.period / self.stance_time,
        )

    # -- the path -----------------------------------------------------------------------------------------------
    def stance_cog(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COG position, velocity, acceleration (each (..., 2): x, z) of the stance formula at time(s) ``t`` (s).

        t = 0 is touchdown, t = T_s lift-off. The formula is analytic, so it also gives the stance motion's own
        continuation just outside [0, T_s] (used for the end points of the numerical differentiation).
        """
        t = np.asarray(t, dtype=float)
        w = np.pi / self.stance_time
        a = self.stance_dip
        x = self.speed * (t - self.stance_time / 2.0)
        pos = np.stack([x, self.touchdown_height - a * np.sin(w * t)], axis=-1)
        vel = np.stack([np.full_like(t, self.speed), -a * w * np.cos(w * t)], axis=-1)
        acc = np.stack([np.zeros_like(t), a * w**2 * np.sin(w * t)], axis=-1)
        return pos, vel, acc

    def cog(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """COG position, velocity, acceleration (x, z) and a stance flag over continuous jumping.

        Time ``t`` (s) from a touchdown; periodic with ``period``. x keeps growing (the robot travels); z is
        relative to the current stance toe height. Returns arrays of shape (..., 2), (..., 2), (..., 2), (...).
        """
        t = np.asarray(t, dtype=float)
        cycle = np.floor(t / self.period)
        tc = t - cycle * self.period
        stance = tc < self.stance_time
        pos, vel, acc = self.stance_cog(tc)
        tf = tc - self.stance_time
        w0 = self.liftoff_speed
        z_flight = self.touchdown_height + w0 * tf - 0.5 * self.gravity * tf**2
        pos[..., 1] = np.where(stance, pos[..., 1], z_flight)
        vel[..., 1] = np.where(stance, vel[..., 1], w0 - self.gravity * tf)
        acc[..., 1] = np.where(stance, acc[..., 1], -self.gravity)
        pos[..., 0] = self.speed * (t - self.stance_time / 2.0)
        return pos, vel, acc, stance

    def summary(self, mass: float | None = None) -> dict:
        """The derived gait values (SI units), for printing and JSON."""
        out = {
            "speed_m_s": self.speed,
            "stance_shift_m": self.stance_shift,
            "flight_shift_m": self.flight_shift,
            "touchdown_height_m": self.touchdown_height,
            "stance_time_s": self.stance_time,
            "flight_time_s": self.flight_time,
            "period_s": self.period,
            "liftoff_vertical_speed_m_s": self.liftoff_speed,
            "stance_dip_m": self.stance_dip,
            "apex_rise_m": self.apex_rise,
            "peak_vertical_acceleration_m_s2": self.peak_vertical_acceleration,
        }
        if mass is not None:
            peak, mean = self.ground_force(mass)
            out.update(mass_kg=mass, peak_ground_force_N=peak, mean_stance_ground_force_N=mean)
        return out
