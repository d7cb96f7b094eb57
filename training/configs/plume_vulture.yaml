# The windy-plume scenario's agent (envs/scenarios.py: a thermal rooted at the ground and
# leaning downwind, in a power-law wind profile), trained from scratch on the point mass's
# air-relative formulation with the vulture glider, the point-mass twin of the JSBSim
# aircraft, so that the policy flies on JSBSim as the same aircraft:
#
#     thermalsoar train training/configs/plume_vulture.yaml
#     thermalsoar evaluate runs/plume_vulture-*/model.zip --plant jsbsim --episodes 100
#
# The paper's start around the core (a +-50 m square at 500 m, flight path +5 deg) from any
# heading; AoA commands within +-20 deg as jsbsim_ppo.yaml's (the JSBSim wing stalls past
# 32 deg and its inner loop overshoots); the paper's reward terms; a wind curriculum to
# 8 m/s so that 6 m/s lies inside the training range. The learner is quickstart.yaml's
# (PPO 64-64, 128 batched envs). Everything it needs is in the repository.
name: plume_vulture
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: ppo
  actor: [64, 64]
  critic: [64, 64]
  learning_rate: 1.0e-3
  lr_schedule: linear
  log_std_init: -2.0
  normalize_reward: true
  batch_size: 4096
  n_steps: 128
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
  dynamics: air
  thermal_drift: mountain
  wind_profile: power
  wind_profile_exponent: 0.14285714285714285
  wind_ref_height_m: 500.0
  w_star_mps: 5.0
  z_star_m: 2000.0
  alpha_limit_deg: 20.0
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [0, 360]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 2000000}
  - {u_min: 0, u_max: 4, steps: 3000000}
  - {u_min: 0, u_max: 6, steps: 5000000}
  - {u_min: 0, u_max: 8, steps: 5000000}
monitor: {every: 500000, episodes: 10, wind_mps: 6.0}
