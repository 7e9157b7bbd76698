# The ablation of issue #17 on BNAF / Van der Pol (the family's best there), seeds 0 and 1 (the screening's):
# the authors' settings; the preset's one option (centre_penalty); and the two options of the candidate with
# the best best-evaluated returns (model_actions, noise_greedy_every), each alone and both together.
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/ablation.yml --seeds 0,1 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/improved/ABLATION.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/bnaf.yml)"
penalty:
  csv: screen_penalty.csv
  settings: "centre_penalty: 0.01 alone (the preset, hyperparams/improved/bnaf.yml)"
model_actions1:
  csv: screen_model_actions1.csv
  settings: "model_actions: 1 alone"
greedy5:
  csv: screen_greedy5.csv
  settings: "noise_greedy_every: 5 alone"
model_actions1_greedy5:
  csv: screen_model_actions1_greedy5.csv
  settings: "model_actions: 1 and noise_greedy_every: 5 (both)"
