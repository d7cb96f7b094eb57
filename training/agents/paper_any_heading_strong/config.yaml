name: paper_any_heading_strong
seed: 22
plant: pointmass
n_envs: 128
vec_env: batched
total_steps: null
checkpoint_every: 1000000
algorithm:
  name: ppo
  learning_rate: 5.0e-05
  lr_schedule: constant
  normalize_reward: true
  actor:
  - 200
  - 200
  critic:
  - 200
  - 200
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
  n_steps: 128
  n_epochs: 5
  gae_lambda: 0.95
  clip_range: 0.2
  log_std_init: 0.0
  device: cpu
env:
  dynamics: paper
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 30.0
  start_shape: square
  start_distance_m:
  - 0
  - 50
  start_heading_deg:
  - 0
  - 360
  start_flight_path_deg: 5.0
curriculum:
- u_min: 3.0
  u_max: 7.0
  steps: 10000000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 7.0
  steps: 2000000
  gate: null
  start_distance_m: null
monitor:
  every: 500000
  episodes: 30
  wind_mps: 6.0
  seed: 12345
init_from: training/agents/paper_any_heading/model.zip
init_action_std: null
residual: null
