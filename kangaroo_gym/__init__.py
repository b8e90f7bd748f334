"""kangaroo_gym: Gymnasium MuJoCo environments of the wire-driven kangaroo robot.

Paper: S. Yoshimura et al., "Design Method of a Kangaroo Robot with High Power Legs and an Articulated Soft Tail"
(cited as [P] throughout the code).

``import kangaroo_gym`` registers the ids (the task registry, ``kangaroo_gym.tasks``) and imports no env module:
Gymnasium imports one (and MuJoCo) when an env is made.
"""

__version__ = "0.1.0"

from .envs import make_env  # noqa: E402,F401  (make an env in any process, e.g. a worker: registers first)
from .envs import register as _register  # noqa: E402  (registers the kangaroo_gym/... ids with Gymnasium)

_register()
