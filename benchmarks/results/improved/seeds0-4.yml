# Candidates of the screening (screening.yml) run on all of seeds 0-4, the seeds choices are made on (issue #17).
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/seeds0-4.yml --seeds 0,1,2,3,4 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/seeds0-4/SEEDS0-4.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/<algo>.yml)"
penalty:
  csv: screen_penalty.csv
  settings: "centre_penalty: 0.01"
