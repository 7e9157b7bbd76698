# The screening of issue #17 on the Dubins car (2026-12-18): NAF, the family's best there with the authors'
# settings (RESULTS.md: median -0.370 over seeds 0-4, gap 0.216, target 0.20), seeds 0 and 1, 1000 episodes,
# options on top of hyperparams/naf.yml (and one on RB-BNAF, the family's second there), each written by
#   python -m sb3_bnaf.benchmark --workers 1 --algos <naf|rb_bnaf> --envs sb3_bnaf/DubinsCar-v0 --seeds 0,1 --torch-compile \
#       --hyperparams <settings> --csv benchmarks/results/improved/<csv> --runs-dir benchmarks/runs/improved/<csv stem>
# The rule, fixed before the first screen finished: a candidate goes on to seeds 2-4 if the mean of its final
# greedy returns on seeds 0 and 1 beats the authors' (-0.4171 = mean of -0.3507, -0.4834); then the choice rule
# of seeds0-4.yml (highest IQM over seeds 0-4, if above the authors') picks hyperparams/improved/naf.yml's entry.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/screening_dubins.yml --seeds 0,1 \
#       --only naf:sb3_bnaf/DubinsCar-v0,rb_bnaf:sb3_bnaf/DubinsCar-v0 --out docs/benchmark/screening/dubins/SCREENING_DUBINS.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/naf.yml)"
model_actions1:
  csv: screen_dubins_model_actions1.csv
  settings: "model_actions: 1"
greedy5:
  csv: screen_dubins_greedy5.csv
  settings: "noise_greedy_every: 5"
twin:
  csv: screen_dubins_twin.csv
  settings: "policy_kwargs n_value_networks=2 (clipped double V)"
lr_linear:
  csv: screen_dubins_lr_linear.csv
  settings: "learning_rate: lin_1e-3 (falls linearly to 0 over the run)"
nstep5:
  csv: screen_dubins_nstep5.csv
  settings: "n_steps: 5"
rb_penalty:
  csv: screen_dubins_rb_penalty.csv
  settings: "RB-BNAF, centre_penalty: 0.01 (RB-BNAF's rule: beat its authors' mean -0.5225 of -0.3069, -0.7380)"
greedy5_lr_linear:
  csv: screen_dubins_greedy5_lr_linear.csv
  settings: "noise_greedy_every: 5 and learning_rate: lin_1e-3 (the two that passed the advance rule, together)"
