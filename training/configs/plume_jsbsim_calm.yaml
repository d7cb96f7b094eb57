# The second stage of the windy-plume scenario's JSBSim agent (training/agents/plume_jsbsim):
#
#     thermalsoar train training/configs/plume_jsbsim_calm.yaml
#
# plume_jsbsim.yaml's 1e6 s fine-tune on JSBSim lifted strong winds (its best monitored
# policy at 9e5 s, stage1_best_model.zip: eta 0.82 at u = 6 over 100 episodes) but lost
# calm air, where the scenario's plume stands upright (+0.496 m/s at u = 0, against
# ardusoar's +0.534 on the same episodes). Those winds were an eighth of its u in [0, 8];
# here the same learner flies only u in [0, 2] for 2.25e5 s at a quarter of its learning
# rate, held constant (a fine-tune, not a new start), with the monitor in calm air.
name: plume_jsbsim_calm
seed: 0
plant: jsbsim
n_envs: 8
vec_env: subproc
checkpoint_every: 50000
init_from: training/agents/plume_jsbsim/stage1_best_model.zip
algorithm:
  name: ppo
  actor: [64, 64]
  critic: [64, 64]
  learning_rate: 5.0e-5
  lr_schedule: constant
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
  - {u_min: 0, u_max: 2, steps: 225000}
monitor: {every: 50000, episodes: 10, wind_mps: 0.0}
