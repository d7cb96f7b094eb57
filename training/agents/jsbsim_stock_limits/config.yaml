name: jsbsim_stock_limits
seed: 0
plant: jsbsim
n_envs: 8
vec_env: dummy
total_steps: null
checkpoint_every: 50000
algorithm:
  name: ppo
  learning_rate: 1.5e-05
  lr_schedule: constant
  normalize_reward: true
  actor:
  - 200
  - 200
  critic:
  - 200
  - 200
  batch_size: 256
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
  n_steps: 1024
  n_epochs: 10
  gae_lambda: 0.95
  clip_range: 0.2
  log_std_init: 0.0
  device: cpu
env:
  glider: vulture
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 10.0
  start_distance_m:
  - 20
  - 80
  alpha_limit_deg: 20.0
  bank_limit_deg: 45.0
  autopilot_limits_deg:
  - 45
  - 20
  - -25
curriculum:
- u_min: 0.0
  u_max: 6.0
  steps: 300000
  gate: null
  start_distance_m: null
monitor:
  every: 50000
  episodes: 10
  wind_mps: 3.0
  seed: 12345
init_from: training/agents/jsbsim_vulture/model.zip
init_action_std: null
residual: null
