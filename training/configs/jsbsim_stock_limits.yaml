# The JSBSim agent (training/agents/jsbsim_vulture) fine-tuned within a stock ArduPlane's
# attitude limits (ROLL_LIMIT_DEG 45, PTCH_LIM_MAX_DEG 20, PTCH_LIM_MIN_DEG -25), so that it
# flies a vehicle nobody re-configured as it trained (training/agents/jsbsim_stock_limits):
#
#     thermalsoar train training/configs/jsbsim_stock_limits.yaml
#
# The env flies the held bank and AoA as the bridge sends them: an Euler target re-planned
# at 10 Hz at the attitude reached, clipped as ArduPlane clips it (envs/autopilot_limits.py),
# so a pitch limit caps the AoA and a roll limit the bank. The bank limit is the roll
# limit's, so that the policy's own commands stay inside it. A fine-tune, not a new start:
# jsbsim_vulture's recipe at a twentieth of its learning rate, held constant, over its full
# wind range (at a sixth, 5e-5, it lost 0.1-0.2 m/s at u >= 5 and crashed in 9 of its 300
# episodes at u = 4-6). Chains only through committed files (init_from).
name: jsbsim_stock_limits
seed: 0
plant: jsbsim
n_envs: 8
vec_env: dummy
checkpoint_every: 50000
init_from: training/agents/jsbsim_vulture/model.zip
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.5e-5
  lr_schedule: constant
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
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_distance_m: [20, 80]
  alpha_limit_deg: 20.0
  bank_limit_deg: 45.0
  autopilot_limits_deg: [45, 20, -25]
curriculum:
  - {u_min: 0, u_max: 6, steps: 300000}
monitor: {every: 50000, episodes: 10, wind_mps: 3.0}
