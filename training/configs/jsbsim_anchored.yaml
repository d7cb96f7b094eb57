# PPO on the JSBSim vulture in an anchored thermal (a fixed ground source): the thermal does
# not drift with the wind, so at u > 0 the glider must fly against the air to stay in the
# core, and u and theta carry real information even on a 6-DOF plant whose physics is
# air-relative. Otherwise as jsbsim_ppo.yaml (networks, observation, reward terms, start
# 20-80 m from the centre, AoA limit 20 deg), with the wind curriculum 2 -> 4 -> 6 m/s.
# It starts from the shipped drifting-thermal agent's policy (init_from): that agent
# already circles and centres; at u = 0 the two thermals are the same, and what is new is
# flying against the wind to stay over the source. A fine-tuning learning rate, 1e-4.
name: jsbsim_anchored
init_from: training/agents/jsbsim_vulture/model.zip
seed: 0
plant: jsbsim
n_envs: 8
vec_env: dummy
checkpoint_every: 200000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-4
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
  glider: vulture
  thermal_drift: anchored
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_distance_m: [20, 80]
  alpha_limit_deg: 20.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 200000}
  - {u_min: 0, u_max: 4, steps: 300000}
  - {u_min: 0, u_max: 6, steps: 1000000}
monitor: {every: 100000, episodes: 10, wind_mps: 3.0}
