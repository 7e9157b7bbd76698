# The ablation of issue #17 on BNAF / Van der Pol (the family's best there): the authors' settings, each
# option of the candidate preset alone on top of them, and the preset (seeds 0 and 1, the screening's):
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/ablation.yml --seeds 0,1 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/improved/ABLATION.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/bnaf.yml)"
model_actions1:
  csv: screen_model_actions1.csv
  settings: "model_actions: 1 alone"
greedy5:
  csv: screen_greedy5.csv
  settings: "noise_greedy_every: 5 alone"
model_actions1_greedy5:
  csv: screen_model_actions1_greedy5.csv
  settings: "model_actions: 1 and noise_greedy_every: 5 (both)"
