algo: sac
env: kangaroo_gym/KangarooHop-v1
seed: 1
conf_file: training/hyperparams/sac.yml
hyperparams:
  batch_size: 256
  buffer_size: 250000
  callback: training.callbacks.EpisodeInfoCallback
  ent_coef: auto
  env_wrapper:
  - kangaroo_gym.envs.wrappers.ActionFilter
  - kangaroo_gym.envs.wrappers.InPhaseLegs
  gamma: 0.99
  gradient_steps: 1
  learning_rate: 0.0003
  learning_starts: 10000
  monitor_kwargs: dict(info_keywords=('is_success', 'hop_count', 'cost_of_transport'))
  n_envs: 1
  n_timesteps: 640000.0
  normalize: dict(norm_obs=True, norm_reward=False)
  policy: MlpPolicy
  policy_kwargs: dict(net_arch=[256, 256])
  tau: 0.005
  train_freq: 4
env_kwargs:
  overload_cost_weight: 10.0
  start_states: runs/start_states/hop-v1-raibert.npz
eval_env_kwargs:
  start_states: null
vec_env: dummy
save_freq: 20000
eval_freq: 20000
n_eval_episodes: 5
device: auto
num_threads: 1
progress_bar: false
verbose: 0
command: python -m training.train --algo sac --env kangaroo_gym/KangarooHop-v1 --seed
  1 --no-progress-bar --verbose 0 -n 500000 --hyperparams 'env_wrapper:['"'"'kangaroo_gym.envs.wrappers.ActionFilter'"'"','"'"'kangaroo_gym.envs.wrappers.InPhaseLegs'"'"']'
  --env-kwargs overload_cost_weight:10.0 start_states:runs/start_states/hop-v1-raibert.npz
  --eval-env-kwargs start_states:None
versions:
  python: 3.11.7
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  mujoco: 4.1.0
  kangaroo_gym: 0.1.0
  git_commit: 9257ecda36aa107a63c40c9a946bc7fd90f9cc61
