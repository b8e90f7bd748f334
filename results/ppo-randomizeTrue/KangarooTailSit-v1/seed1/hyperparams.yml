kangaroo_gym/KangarooTailSit-v1:
  batch_size: 64
  callback: training.callbacks.EpisodeInfoCallback
  clip_range: 0.2
  ent_coef: 0.0
  gae_lambda: 0.95
  gamma: 0.99
  learning_rate: lin_3e-4
  max_grad_norm: 0.5
  monitor_kwargs: dict(info_keywords=('is_success', 'peak_contact_force', 'hold_time'))
  n_envs: 1
  n_epochs: 10
  n_steps: 2048
  n_timesteps: 1000000.0
  normalize: true
  policy: MlpPolicy
  policy_kwargs: dict(log_std_init=-0.5, activation_fn=nn.Tanh, net_arch=dict(pi=[64,
    64], vf=[64, 64]))
  vf_coef: 0.5
