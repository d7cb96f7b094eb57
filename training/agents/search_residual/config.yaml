name: search_residual
seed: 2
plant: pointmass
n_envs: 128
vec_env: batched
total_steps: null
checkpoint_every: 1000000
algorithm:
  name: ppo
  learning_rate: 0.0003
  lr_schedule: linear
  normalize_reward: true
  actor:
  - 128
  - 128
  critic:
  - 128
  - 128
  batch_size: 4096
  buffer_size: 1000000
  gamma: 0.99
  tau: 0.005
  action_noise: normal
  noise_sigma: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_starts: 1000
  ent_coef: 0.0
  policy_delay: 2
  n_steps: 256
  n_epochs: 5
  gae_lambda: 0.95
  clip_range: 0.2
  device: cpu
env:
  glider: vulture
  dynamics: air
  reward_terms:
  - climb
  - stability
  - crash
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
  start_distance_m:
  - 80
  - 150
curriculum:
- u_min: 0.0
  u_max: 6.0
  steps: 16000000
  gate: null
  start_distance_m:
  - 80.0
  - 300.0
monitor:
  every: 500000
  episodes: 20
  wind_mps: 3.0
  seed: 12345
init_from: null
init_action_std: null
residual:
  base: ardusoar
  scale: 1.0
  action_std: 0.2
