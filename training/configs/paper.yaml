# The paper's nominal learning problem on its own point-mass formulation ("paper": the
# state and the attitude are ground-relative, as in the paper's published simulator, so
# the wind changes the aerodynamics and a circle at constant commands leaves the drifting
# thermal). The paper's reset: 500 m, ground speed 15 m/s, flight path +5 deg, heading
# within +-100 deg of downwind, position uniform in +-50 m around the centre. Reward
# v_z + P_center with the instability and crash penalties; wind curriculum 2 -> 4 -> 6 m/s.
# PPO rather than the paper's DDPG (see ppo.yaml: DDPG/SAC learn at ~100 env steps/s on
# this CPU), with the paper's 200-200 networks.
name: paper
seed: 0
plant: pointmass
n_envs: 8
checkpoint_every: 400000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 256
  n_steps: 1024
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  dynamics: paper
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0  # not the paper's 1 per second: see sac_fast.yaml
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [-100, 100]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 2000000}
  - {u_min: 0, u_max: 4, steps: 2000000}
  - {u_min: 0, u_max: 6, steps: 4000000}
  - {u_min: 0, u_max: 8, steps: 2000000}
monitor: {every: 200000, episodes: 10, wind_mps: 3.0}
