# PPO on the kangaroo_gym tasks, rl-baselines3-zoo format (keys: env ids; values: the zoo's hyperparameter keys).
#   python -m training.train --algo ppo --env kangaroo_gym/KangarooHop-v1
#   python -m rl_zoo3.train  --algo ppo --env kangaroo_gym/KangarooHop-v1 --gym-packages kangaroo_gym \
#       --conf-file training/hyperparams/ppo.yml --num-threads 1
# Starting point: the zoo's/CleanRL's MuJoCo PPO (2048-step rollouts, 10 epochs, minibatch 64, linear lr decay),
# not yet tuned on these tasks (issue 6). A 1000-step Hop episode is 10 s at 100 Hz; gamma 0.99 looks ~1 s ahead.
# Budget: ~550 env steps/s with one env on this machine (docs/training.md), so 1e6 steps is about 30 minutes.
# n_envs 1: two envs (SubprocVecEnv or DummyVecEnv) measured no faster on the shared 2 cores.

# The per-id entries are kangaroo-defaults plus the Monitor keywords of the task registry (kangaroo_gym/tasks.py,
# tests/test_training.py checks it): written out for rl-baselines3-zoo, which looks env ids up; training.train gives
# a registered id without an entry the same (a new task needs an entry here only for values of its own).
kangaroo-defaults: &kangaroo-defaults
  policy: 'MlpPolicy'
  n_timesteps: !!float 1e6
  n_envs: 1
  normalize: true               # observations (N, A, rad, m/s mix) and rewards; statistics saved with the model
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: lin_3e-4
  # log_std_init -0.5: std 0.6 on [-1, 1] tension commands, less clipping than SB3's default of 1.
  policy_kwargs: "dict(log_std_init=-0.5, activation_fn=nn.Tanh, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
  # Reward terms and task metrics in TensorBoard, under the zoo too.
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
