# the best trial (t005-d2dc7853, eta +0.396) of the sweep in this folder
name: ppo-sweep_ppo-best
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
total_steps: null
checkpoint_every: 400000
algorithm:
  name: ppo
  learning_rate: 0.00104947
  lr_schedule: linear
  normalize_reward: true
  actor:
  - 64
  - 64
  - 64
  critic:
  - 64
  - 64
  - 64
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
  device: cpu
env:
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
init_from: null
init_action_std: null
