# The paper's search (sweep_paper.yaml: learning rate, number of layers, layer size) for the
# project's CPU recipe, ppo.yaml: PPO on 128 batched gliders. The learner is fixed: at equal
# wall-clock time DDPG flies about 1 % of PPO's simulated seconds on a CPU, so a DDPG trial
# at a budget of minutes only measures the start of learning (that comparison is the
# `algorithms` experiment's).
#
#   thermalsoar sweep training/configs/ppo.yaml --space training/configs/sweep_ppo.yaml \
#       --trials 8 --budget-s 240
algorithm.learning_rate: {loguniform: [1.0e-5, 3.0e-3]}
network.layers: {choice: [1, 2, 3]}
network.width: {choice: [64, 128, 200, 400]}
