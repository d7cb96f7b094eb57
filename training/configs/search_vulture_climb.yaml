# search_vulture.yaml without the centre term: a
# searching agent rewarded for climb alone (plus the stability and crash penalties), so
# that flying away to look for lift is not punished by a distance it cannot see. With the
# centre term, circling where it is keeps the distance and its penalty constant, while
# gliding off in an unknown direction raises both on average: search_vulture learnt to
# circle in place. Also gamma 0.995 (a horizon of about 200 s), for lift found later.
#
# The rest as search_vulture.yaml: fine-tuned from the shipped JSBSim climber
# (init_from: jsbsim_vulture, which climbs from 20-80 m at every wind) on the point-mass
# plant flying the same vulture-like glider in the air-relative formulation, the physics
# of JSBSim's moving air, so the policy can be flown on the JSBSim vulture afterwards:
# the point mass gives about 30 times the simulated seconds per wall-clock second.
#
# - Observation: the climber's, the paper's six sensor variables (airspeed, climb, bank,
#   AoA, theta, wind) over 8 frames; no distance or wing-updraft channel, so the policy
#   can fly an aircraft over MAVLink.
# - Search curriculum: the start distance widens in stages (the curriculum's
#   start_distance_m), from the updraft's edge (50-120 m) to the search task's bands,
#   80-150 m and then 80-300 m out, all with u in [0, 6] m/s.
# - The climber's action noise had collapsed; init_action_std 0.2 lets it explore again,
#   and a low learning rate keeps what it knows about climbing.
# - The learner is ppo.yaml's CPU recipe: a batch of 128 gliders in the learner's process.
name: search_vulture_climb
seed: 1
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
init_from: training/agents/jsbsim_vulture/model.zip
init_action_std: 0.2
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-4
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
  glider: vulture
  dynamics: air
  reward_terms: [climb, stability, crash]
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
  # the monitor's episodes (learning_curve.csv) start here: the search task's first band
  start_distance_m: [80, 150]
curriculum:
  - {u_min: 0, u_max: 6, steps: 2000000, start_distance_m: [50, 120]}
  - {u_min: 0, u_max: 6, steps: 8000000, start_distance_m: [80, 150]}
  - {u_min: 0, u_max: 6, steps: 6000000, start_distance_m: [80, 300]}
monitor: {every: 500000, episodes: 20, wind_mps: 3.0}
