kangaroo_gym/KangarooHop-v0:
  batch_size: 256
  buffer_size: 250000
  callback: training.callbacks.EpisodeInfoCallback
  ent_coef: auto
  env_wrapper: kangaroo_gym.envs.wrappers.InPhaseLegs
  gamma: 0.99
  gradient_steps: 1
  learning_rate: 0.0003
  learning_starts: 10000
  monitor_kwargs: dict(info_keywords=('is_success', 'hop_count', 'cost_of_transport'))
  n_envs: 1
  n_timesteps: 750000.0
  normalize: dict(norm_obs=True, norm_reward=False)
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[256, 256])
  tau: 0.005
  train_freq: 4
