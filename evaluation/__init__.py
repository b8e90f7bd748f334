"""Evaluation scripts of kangaroo_gym (benchmarks, and the evaluation harness of issue 4)."""
