# SAC on the kangaroo_gym tasks, rl-baselines3-zoo format (keys: env ids; values: the zoo's hyperparameter keys).
#   python -m training.train --algo sac --env kangaroo_gym/KangarooHop-v0
#   python -m rl_zoo3.train  --algo sac --env kangaroo_gym/KangarooHop-v0 --gym-packages kangaroo_gym \
#       --conf-file training/hyperparams/sac.yml --num-threads 1
# Starting point: the zoo's MuJoCo SAC (256x256, one gradient step per env step, lr 3e-4, automatic entropy).
# Budget: gradient updates dominate SAC's cost. training.benchmark_throughput measured 43 env steps/s with one env
# on KangarooHop-v0 (256x256, 1 torch thread, shared 2-core machine; docs/training.md), so 3e5 steps is about 2 h:
# resume it across sessions, or for a 30-minute run take -n 7.5e4, fewer updates per step (train_freq: 2) or a
# smaller net.

kangaroo-defaults: &kangaroo-defaults
  policy: 'MlpPolicy'
  n_timesteps: !!float 3e5
  n_envs: 1
  # Observations only: SAC's replay buffer stores raw rewards, and normalizing them with drifting statistics
  # would change the targets already stored.
  normalize: "dict(norm_obs=True, norm_reward=False)"
  learning_rate: !!float 3e-4
  # The replay buffer is checkpointed whole (buffer_size x ~0.7 kB on disk), so it is sized to the budget.
  buffer_size: 300000
  batch_size: 256
  learning_starts: 10000
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  ent_coef: 'auto'
  policy_kwargs: "dict(net_arch=[256, 256])"
  callback: training.callbacks.EpisodeInfoCallback

kangaroo_gym/KangarooJump-v0: &jump
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'apex_height', 'flight_time'))"

kangaroo_gym/KangarooHop-v0: &hop
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'hop_count', 'cost_of_transport'))"

kangaroo_gym/KangarooTailSit-v0: &tailsit
  <<: *kangaroo-defaults
  monitor_kwargs: "dict(info_keywords=('is_success', 'peak_contact_force', 'hold_time'))"

kangaroo_gym/KangarooJump3D-v0:
  <<: *jump

kangaroo_gym/KangarooHop3D-v0:
  <<: *hop

kangaroo_gym/KangarooTailSit3D-v0:
  <<: *tailsit
