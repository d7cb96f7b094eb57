# A searching agent fine-tuned from the shipped air-formulation climber (init_from; same
# observation: the nominal six sensor variables, 8 frames of memory, no distance or
# wing-updraft channel) in a field of thermals, starting 80-150 m and then 80-300 m out.
# search.yaml is the same problem from scratch with 16 frames of memory.
name: search_finetune
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: ppo
  actor:
  - 200
  - 200
  critic:
  - 200
  - 200
  learning_rate: 0.0001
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
  field_w_star_mps:
  - 3.0
  - 7.0
  field_growth_s: 120.0
  field_mature_s:
  - 300.0
  - 900.0
  field_decay_s: 180.0
  observation:
  - airspeed
  - climb
  - bank
  - alpha
  - theta
  - wind
  memory: 8
  episode_s: 400.0
  reward_terms:
  - climb
  - center
  - stability
  - crash
  center_scale_m: 200.0
  stability_penalty_per_s: 10.0
  start_distance_m:
  - 80
  - 150
curriculum:
- u_min: 0
  u_max: 4
  steps: 4000000
  start_distance_m:
  - 80
  - 150
- u_min: 0
  u_max: 6
  steps: 6000000
  start_distance_m:
  - 80
  - 300
monitor:
  every: 400000
  episodes: 10
  wind_mps: 3.0
init_from: training/agents/pointmass_air/model.zip
