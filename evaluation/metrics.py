"""The episode metrics of the harness: defined in ``kangaroo_gym.metrics`` (shared with training's callbacks),
re-exported here so that ``from evaluation.metrics import EpisodeRecorder`` keeps working."""

from kangaroo_gym.metrics import COMMON_METRICS, TASK_METRICS, EpisodeRecorder, count_hops, json_default, summarize

__all__ = ["COMMON_METRICS", "TASK_METRICS", "EpisodeRecorder", "count_hops", "json_default", "summarize"]
