# The paper's hyperparameter search (Methods: "a hyperparameter optimization for the
# learning rate, learning algorithm (DDPG/PPO), number of NN layers, and layer size"),
# as a space for `thermalsoar sweep`:
#
#   thermalsoar sweep training/configs/paper.yaml --space training/configs/sweep_paper.yaml \
#       --trials 16 --budget-s 600
#
# Each trial trains paper.yaml with these values for the wall-clock budget and is ranked
# by eta at the config's monitor wind (3 m/s). A trial with algorithm ddpg takes the DDPG
# recipe of nominal.yaml (one env, replay buffer), one with ppo keeps paper.yaml's PPO
# learner; the layers and their size apply to the actor and the critic alike (the paper:
# two layers of 200). The learning rate spans both learners' usual values (PPO 3e-4, DDPG
# 1e-3). At equal wall-clock time on a CPU, DDPG flies about 1 % of PPO's simulated
# seconds (experiments/registry.py, REFERENCE_RATE), so expect PPO to rank first at short
# budgets; that comparison is the `algorithms` experiment's.
algorithm.learning_rate: {loguniform: [1.0e-5, 3.0e-3]}
algorithm.name: {choice: [ppo, ddpg]}
network.layers: {choice: [1, 2, 3]}
network.width: {choice: [64, 128, 200, 400]}
