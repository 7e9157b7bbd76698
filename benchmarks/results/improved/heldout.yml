# The held-out confirmation of issue #17: seeds 5-9, which no choice looked at, run once after the choice on
# seeds 0-4 (hyperparams/improved/bnaf.yml). Commands (one core each):
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --conf-file hyperparams/improved/bnaf.yml --torch-compile --csv benchmarks/results/improved/heldout_preset.csv \
#       --runs-dir benchmarks/runs/improved/heldout_preset
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --torch-compile --csv benchmarks/results/improved/heldout_paper.csv --runs-dir benchmarks/runs/improved/heldout_paper
#   python -m sb3_bnaf.benchmark --workers 1 --algos ddpg --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --csv benchmarks/results/improved/heldout_ddpg.csv --runs-dir benchmarks/runs/improved/heldout_ddpg
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/heldout.yml --seeds 5,6,7,8,9 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0,ddpg:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/improved/HELDOUT.md
preset:
  csv: heldout_preset.csv
  settings: "hyperparams/improved/bnaf.yml (centre_penalty: 0.01)"
paper:
  csv: heldout_paper.csv
  settings: "the authors' BNAF (hyperparams/bnaf.yml); seeds 5-9, run after the choice"
ddpg:
  csv: heldout_ddpg.csv
  settings: "the Zoo's DDPG, the authors' settings (hyperparams/ddpg.yml); seeds 5-9"
