# The Dubins car candidates of screening_dubins.yml that passed its advance rule, on all of seeds 0-4 (issue #17).
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/seeds0-4_dubins.yml --seeds 0,1,2,3,4 \
#       --only naf:sb3_bnaf/DubinsCar-v0 --out docs/benchmark/screening/seeds0-4/SEEDS0-4_DUBINS.md
# The choice rule is seeds0-4.yml's (fixed before any Dubins run): the highest IQM of the final greedy return
# over seeds 0-4 becomes hyperparams/improved/naf.yml's entry, if above the authors' settings'.
# Outcome (2026-12-18): noise_greedy_every 5, IQM -0.353, against lin_1e-3's -0.355 and the authors' -0.401.
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/naf.yml)"
greedy5:
  csv: screen_dubins_greedy5.csv
  settings: "noise_greedy_every: 5"
lr_linear:
  csv: screen_dubins_lr_linear.csv
  settings: "learning_rate: lin_1e-3"
