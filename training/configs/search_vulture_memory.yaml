# search_vulture_climb with a minute of memory: the shipped searching agent (8 frames)
# widened to 40 frames and trained on. Its verdict was that it circles where it starts
# and sinks when that circle misses the updraft; ArduSoar's expanding search needs to know
# how long it has looked. 40 frames of 1 s show about two circles of climb rate and
# theta, so the policy can see that it has circled without lift and leave.
#
# - Warm start: init_from the 8-frame agent; a longer memory of the same variables is
#   widened with zero weights for the older frames (training/learn/train.py, widened_memory), so
#   the run starts from the parent's behaviour and learns what the older frames add.
# - Observation: sensor-only, the paper's six variables; no distance or wing-updraft
#   channel (it can fly over MAVLink).
# - Reward, learner and plant as search_vulture_climb.yaml: climb, stability and crash;
#   gamma 0.995; the point-mass vulture in the "air" formulation; 128 batched gliders.
# - Curriculum: the search task's first band (80-150 m), then both (80-300 m), u in [0, 6].
name: search_vulture_memory
seed: 2
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
init_from: training/agents/search_vulture/model.zip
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
  memory: 40
  reward_terms: [climb, stability, crash]
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
  start_distance_m: [80, 150]
curriculum:
  - {u_min: 0, u_max: 6, steps: 12000000, start_distance_m: [80, 150]}
  - {u_min: 0, u_max: 6, steps: 20000000, start_distance_m: [80, 300]}
monitor: {every: 1000000, episodes: 20, wind_mps: 3.0}
