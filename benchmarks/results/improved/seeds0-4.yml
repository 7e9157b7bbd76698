# Candidates of the screening (screening.yml) run on all of seeds 0-4, the seeds choices are made on (issue #17).
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/seeds0-4.yml --seeds 0,1,2,3,4 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/seeds0-4/SEEDS0-4.md
# The choice rule, fixed before the last candidate's seeds 2-4 finished (2026-12-18): per algorithm and
# problem, the candidate with the highest IQM of the final greedy return (episode 1000) over seeds 0-4
# becomes hyperparams/improved/<algo>.yml's entry, if that IQM beats the authors' settings' (else the
# authors' settings stay); ties go to the higher median. Seeds 5-9 are then run once, for the report.
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/<algo>.yml)"
penalty:
  csv: screen_penalty.csv
  settings: "centre_penalty: 0.01"
model_actions1:
  csv: screen_model_actions1.csv
  settings: "model_actions: 1 (seeds 0, 1 to episode 380: the eager loss; the rest compiled)"
model_actions1_greedy5:
  csv: screen_model_actions1_greedy5.csv
  settings: "model_actions: 1 and noise_greedy_every: 5 (seed 4 stopped at episode 320: no seed-4 value lifts its IQM above the penalty's)"
