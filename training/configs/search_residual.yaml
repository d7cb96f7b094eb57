# A residual searching agent (issue "Find the thermal", part 3): PPO learns a correction
# on top of the rule-based ArduSoar-style controller (training/policies/residual.py), which finds
# the thermal from afar with its spiral search and its filter. The network starts at zero,
# so the untrained agent flies as the controller; training changes the bank and AoA only
# where that climbs more.
#
# - Observation: the paper's six sensor variables over 8 frames, then the controller's
#   action, mode and thermal estimate (centre ahead / right, strength), all from the
#   aircraft's own sensors; no distance or wing-updraft channel, so it flies over MAVLink.
# - Reward: climb, stability and crash; no centre term, since the controller already
#   finds the thermal and the climb is what the search task scores.
# - Plant: the point mass flying the vulture-like glider in the air-relative formulation,
#   the physics of JSBSim's moving air, so the policy flies the JSBSim vulture afterwards.
# - Starts 80-300 m out at u in [0, 6] m/s: both bands of the search task.
name: search_residual
seed: 2
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
residual: {base: ardusoar, scale: 1.0, action_std: 0.2}
algorithm:
  name: ppo
  actor: [128, 128]
  critic: [128, 128]
  learning_rate: 3.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 4096
  n_steps: 256
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
  dynamics: air
  reward_terms: [climb, stability, crash]
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
  # the monitor's episodes (learning_curve.csv) start here: the search task's first band
  start_distance_m: [80, 150]
curriculum:
  - {u_min: 0, u_max: 6, steps: 16000000, start_distance_m: [80, 300]}
monitor: {every: 500000, episodes: 20, wind_mps: 3.0}
