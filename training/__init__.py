"""Training of the kangaroo_gym tasks with stable-baselines3 (issue 6).

    python -m training.train --algo ppo --env kangaroo_gym/KangarooHop-v0      # a run in runs/
    python -m training.train --resume runs/kangaroo_gym_KangarooHop-v0__ppo__1__1765600000
    python -m training.benchmark_throughput                                   # PPO env steps/s, 1 and 2 envs

Hyperparameters live in ``training/hyperparams/{algo}.yml`` in rl-baselines3-zoo's format, so the zoo trains the
same configuration (see docs/training.md).
"""
