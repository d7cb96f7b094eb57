# A soaring agent in about a minute on one core: the paper's problem (its "paper"
# formulation, reset within +-50 m of the centre, heading within +-100 deg of downwind,
# reward v_z + P_center + P_stab + crash) at u uniform in [0, 4] m/s, learned from scratch
# by PPO with two layers of 64 on 128 batched point-mass gliders.
#
#     thermalsoar train training/configs/quickstart.yaml
#     thermalsoar evaluate runs/quickstart-*/model.zip --winds 0 1 2 3 4 --episodes 30
#
# What makes it fast (scripts/bench_train.py, one core, measured in configs/README.md):
# - log_std_init -2: the policy starts with an action spread of 0.14 (2 deg of bank a
#   second) instead of SB3's 1 (15 deg), so the first gliders fly steadily instead of
#   looping into movement errors, and the learner spends its samples on soaring, not on
#   surviving: eta >= 0.8 at u = 3 with every monitored episode stable after 9e5 s (59 s),
#   where log_std_init -1 needed 2e6 s and 0 (the default) had not left the ground
#   (every episode ending early) after 1e6 s;
# - a small network (64-64: a tenth of the 200-200 network's cost per sample) and large
#   minibatches (4,096), which a CPU computes efficiently: about 15,500 simulated s per
#   wall-clock second end to end, monitor included;
# - the learning rate decaying to 0 over the 2e6 s budget.
name: quickstart
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 500000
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
  dynamics: paper
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [-100, 100]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 4, steps: 2000000}
monitor: {every: 100000, episodes: 10, wind_mps: 3.0}
