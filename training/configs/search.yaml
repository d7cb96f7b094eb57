# A searching agent: find lift in a field of thermals, not only climb in the one it starts
# next to. Not trained yet (issue 12, part 3); a smoke run of a few thousand steps checks
# that it runs (`thermalsoar train training/configs/search.yaml --total-steps 8192`).
#
# - Field of thermals (thermals: field; thermalsoar.envs.thermal_field): about 1 per km^2
#   on a repeating 3 km square, at least 300 m apart, w* 3-7 m/s, each growing for 2
#   minutes, mature for 5-15 and decaying for 3, then replaced elsewhere. The start is
#   measured from the reference thermal (mature at the start, w* = 5 m/s); the "center"
#   reward term and the time in thermal refer to the nearest living thermal.
# - Observation: sensor variables only (airspeed, climb, bank, AoA, theta, wind), no
#   distance or wing-updraft channels, so the policy can fly an aircraft over MAVLink; the
#   longest memory the env takes (16 frames), so that lift met while passing is remembered.
# - Reward: climb, crash and instability as ppo.yaml; the centre term is kept as shaping
#   (the reward may use the truth, the observation may not) but four times softer than the
#   paper's 50 m scale, so that a start 300-600 m out does not pay 6-12 per second for a
#   distance the agent cannot see.
# - Search curriculum: the start distance widens in stages (the curriculum's
#   start_distance_m) with the wind range, from in the thermal (20-80 m) to 300-600 m out;
#   400 s episodes leave time to find lift from there (a straight glide covers 6 km).
#   gamma 0.995 (a horizon of about 200 s) values lift found minutes later.
# - The point-mass air formulation (dynamics: air): the physics of an aircraft in moving
#   air, JSBSim's, so that the agent can be flown on the JSBSim vulture later. Flown as a
#   batch of 128 gliders in the learner's process (PointMassVecEnv flies the field too).
# - The learner is ppo.yaml's CPU recipe with 256-step rollouts per env (32,768 decisions).
# Compare with the rule-based baseline on the same episodes:
#   thermalsoar evaluate runs/search-.../model.zip --task search --episodes 20
#   thermalsoar evaluate runs/search-.../model.zip --task field --episodes 20
name: search
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 400000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 4096
  n_steps: 256
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  dynamics: air
  thermals: field
  field_density_per_km2: 1.0
  field_size_m: 3000.0
  field_min_spacing_m: 300.0
  field_w_star_mps: [3.0, 7.0]
  field_growth_s: 120.0
  field_mature_s: [300.0, 900.0]
  field_decay_s: 180.0
  observation: [airspeed, climb, bank, alpha, theta, wind]
  memory: 16
  episode_s: 400.0
  reward_terms: [climb, center, stability, crash]
  center_scale_m: 200.0
  stability_penalty_per_s: 10.0
  # the monitor's episodes (learning_curve.csv) start here: the search task's first band
  start_distance_m: [80, 150]
curriculum:
  - {u_min: 0, u_max: 2, steps: 2000000, start_distance_m: [20, 80]}
  - {u_min: 0, u_max: 4, steps: 3000000, start_distance_m: [80, 150]}
  - {u_min: 0, u_max: 6, steps: 4000000, start_distance_m: [150, 300]}
  - {u_min: 0, u_max: 6, steps: 6000000, start_distance_m: [300, 600]}
monitor: {every: 400000, episodes: 10, wind_mps: 3.0}
