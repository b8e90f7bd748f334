# SAC on the kangaroo_gym tasks, rl-baselines3-zoo format (keys: env ids; values: the zoo's hyperparameter keys).
#   python -m training.train --algo sac --env kangaroo_gym/KangarooHop-v1
#   python -m rl_zoo3.train  --algo sac --env kangaroo_gym/KangarooHop-v1 --gym-packages kangaroo_gym \
#       --conf-file training/hyperparams/sac.yml --num-threads 1
# Starting point: the zoo's MuJoCo SAC (256x256, lr 3e-4, automatic entropy), with one gradient step per 4 env steps
# (train_freq 4) to fit the ~30-minute budget of issue 6: gradient updates dominate SAC's cost, and on this 2-core
# machine (a training and a simulation job sharing it) 256x256 SAC on KangarooHop-v1 measured 37 env steps/s with one
# update per step, 131 with one per 4 steps and 189 with 128x128 and one per 4 (1 torch thread, 2000 steps after
# learning_starts, one run). 2.5e5 steps at ~140 steps/s is about 30 minutes, 62,500 updates: few for SAC (MuJoCo
# benchmarks use 1e6 updates), which is the budget's price; longer runs resume (`--resume`) across sessions.

# The per-id entries are kangaroo-defaults plus the Monitor keywords of the task registry (kangaroo_gym/tasks.py,
# tests/test_training.py checks it): written out for rl-baselines3-zoo, which looks env ids up; training.train gives
# a registered id without an entry the same (a new task needs an entry here only for values of its own).
kangaroo-defaults: &kangaroo-defaults
  policy: 'MlpPolicy'
  n_timesteps: !!float 2.5e5
  n_envs: 1
  # Observations only: SAC's replay buffer stores raw rewards, and normalizing them with drifting statistics
  # would change the targets already stored.
  normalize: "dict(norm_obs=True, norm_reward=False)"
  learning_rate: !!float 3e-4
  # The replay buffer is checkpointed whole (buffer_size x ~0.7 kB on disk), so it is sized to the budget.
  buffer_size: 250000
  batch_size: 256
  learning_starts: 10000
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: 'auto'
  policy_kwargs: "dict(net_arch=[256, 256])"
  callback: training.callbacks.EpisodeInfoCallback

kangaroo_gym/KangarooJump-v1: &jump
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'apex_height', 'flight_time'))"

kangaroo_gym/KangarooHop-v1: &hop
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'hop_count', 'cost_of_transport'))"

kangaroo_gym/KangarooTailSit-v1: &tailsit
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'peak_contact_force', 'hold_time'))"

kangaroo_gym/KangarooJump3D-v1:
  <<: *jump

kangaroo_gym/KangarooHop3D-v1:
  <<: *hop

kangaroo_gym/KangarooTailSit3D-v1:
  <<: *tailsit
