name: ppo_wind
seed: 0
plant: pointmass
n_envs: 8
vec_env: dummy
total_steps: 13000000
checkpoint_every: 400000
algorithm:
  name: ppo
  learning_rate: 0.0003
  lr_schedule: linear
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
  device: cpu
env:
  dynamics: air
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 10.0
  start_distance_m:
  - 20
  - 80
curriculum:
- u_min: 0.0
  u_max: 2.0
  steps: 2000000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 4.0
  steps: 2000000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 6.0
  steps: 6000000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 8.0
  steps: 3000000
  gate: null
  start_distance_m: null
monitor:
  every: 200000
  episodes: 10
  wind_mps: 3.0
  seed: 12345
