# The first stage of the windy-plume scenario's JSBSim agent (training/agents/plume_jsbsim;
# its second stage is plume_jsbsim_calm.yaml): the point-mass agent of plume_vulture.yaml
# (training/agents/plume_vulture, the vulture's point-mass twin in the same scenario)
# fine-tuned on the JSBSim glider, where the inner attitude loop's lag and the wing's
# stall change what the best circle is:
#
#     thermalsoar train training/configs/plume_jsbsim.yaml
#
# Same observation, actions (AoA within +-20 deg), reward terms, start and wind range as
# the point-mass agent; PPO with its 64-64 networks on 8 JSBSim FDMs in worker processes,
# a lower learning rate for a fine-tune. Chains only through committed files.
name: plume_jsbsim
seed: 0
plant: jsbsim
n_envs: 8
vec_env: subproc
checkpoint_every: 100000
init_from: training/agents/plume_vulture/model.zip
algorithm:
  name: ppo
  actor: [64, 64]
  critic: [64, 64]
  learning_rate: 2.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 1024
  n_steps: 512
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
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
  - {u_min: 0, u_max: 8, steps: 1000000}
monitor: {every: 100000, episodes: 10, wind_mps: 6.0}
