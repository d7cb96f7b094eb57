# The shipped search_residual fine-tuned on JSBSim itself, in a field of thermals (3 per
# km^2, 1800 s episodes, as the field task is evaluated): the point-mass field run
# (search_residual_field.yaml) learnt corrections that did not transfer to JSBSim, so this
# one learns on the plant it is judged on. JSBSim flies about 500 simulated seconds per
# wall-clock second per core, so a run of this size gives only a few thousand episodes.
#
# - init_from the shipped agent (same network, observation and residual base); its
#   exploration noise is reset to 0.1 and the learning rate is low, to keep what it knows.
# - gamma 0.995 (a horizon of about 200 s): leaving a thermal too early is paid for
#   minutes later.
# - 8 FDMs in subprocesses, jsbsim_ppo.yaml's rollout of 1024 steps each.
name: search_residual_jsbsim_field
seed: 5
plant: jsbsim
n_envs: 8
vec_env: subproc
checkpoint_every: 200000
init_from: training/agents/search_residual/model.zip
init_action_std: 0.1
residual: {base: ardusoar, scale: 1.0}
algorithm:
  name: ppo
  actor: [128, 128]
  critic: [128, 128]
  learning_rate: 1.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 1024
  n_steps: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  thermals: field
  field_density_per_km2: 3.0
  episode_s: 1800.0
  reward_terms: [climb, stability, crash]
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
curriculum:
  - {u_min: 0, u_max: 6, steps: 2400000}
monitor: {every: 400000, episodes: 4, wind_mps: 3.0}
