"""The paper's hardware experiments ([P] §VI), runnable on the model: ``python -m kangaroo_gym.experiments``."""

from .single_jump import SingleJumpConfig, run_single_jump
from .tail_bend import run_tail_bend

__all__ = ["SingleJumpConfig", "run_single_jump", "run_tail_bend"]
