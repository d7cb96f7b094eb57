# A first soaring agent in a few minutes on one core: the paper's problem (its "paper"
# formulation, reset within +-50 m of the centre, heading within +-100 deg of downwind,
# reward v_z + P_center + P_stab + crash) at gentle winds, u uniform in [0, 3] m/s, with
# the learner the hyperparameter sweep found fastest (training/experiments/sweeps/: PPO at
# learning rate 1e-3, three layers of 64) on 128 batched point-mass gliders.
#
#     thermalsoar train training/configs/quickstart.yaml
#     thermalsoar evaluate runs/quickstart-*/model.zip --winds 0 1 2 3 --episodes 30
name: quickstart
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 500000
algorithm:
  name: ppo
  actor: [64, 64, 64]
  critic: [64, 64, 64]
  learning_rate: 1.0e-3
  lr_schedule: linear
  normalize_reward: true
  batch_size: 4096
  n_steps: 128
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  dynamics: paper
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [-100, 100]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 3, steps: 4000000}
monitor: {every: 250000, episodes: 10, wind_mps: 3.0}
