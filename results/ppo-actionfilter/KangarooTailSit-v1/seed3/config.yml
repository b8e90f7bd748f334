algo: ppo
env: kangaroo_gym/KangarooTailSit-v1
seed: 3
conf_file: training/hyperparams/ppo.yml
hyperparams:
  batch_size: 64
  callback: training.callbacks.EpisodeInfoCallback
  clip_range: 0.2
  ent_coef: 0.0
  env_wrapper: kangaroo_gym.envs.wrappers.ActionFilter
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
env_kwargs: {}
vec_env: dummy
save_freq: 20000
eval_freq: 20000
n_eval_episodes: 5
device: auto
num_threads: 1
progress_bar: false
verbose: 0
command: python -m training.train --algo ppo --env kangaroo_gym/KangarooTailSit-v1
  --seed 3 --no-progress-bar --verbose 0 -n 1000000 --hyperparams env_wrapper:kangaroo_gym.envs.wrappers.ActionFilter
versions:
  python: 3.11.7
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  mujoco: 4.1.0
  kangaroo_gym: 0.1.0
  git_commit: 47c90d770eda07ae3443d3937b18af83ef4b4e68
