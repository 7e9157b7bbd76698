# keep_best_greedy (issue #17, 2026-12-18 fifth session): every 5th training episode is played without noise by a
# frozen copy of the acting network, the best copy is kept, and predict(deterministic=True) acts with it
# (sb3_bnaf/common/selection.py). It targets what every held-out confirmation measured: the final greedy policy is
# wherever the last updates left it (a stuck seed, a late drift), while better greedy policies were played earlier.
# Seeds 0-4, 1000 episodes, one core each, on the presets' pairs:
#   BNAF, Van der Pol:  python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 0,1,2,3,4 \
#       --torch-compile --hyperparams noise_greedy_every:5 "policy_kwargs:'dict(net_arch=[256, 128], keep_best_greedy=True)'" \
#       --csv benchmarks/results/improved/select_vdp.csv --runs-dir benchmarks/runs/improved/select_vdp
#   NAF, Dubins car:    the same with --algos naf --envs sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/improved/naf.yml
#       (which has noise_greedy_every: 5)                                        (select_dubins)
# The rule, written before any of these runs finished: per pair, keep_best_greedy becomes the preset
# (hyperparams/improved/<algo>.yml) if the IQM of its final greedy return over seeds 0-4 beats both the current
# preset's and the authors' (Van der Pol: -0.152 and -0.186; Dubins car: -0.353 and -0.401); then seeds 5-9, once.
# Added before they ran (same session, while the two pairs above trained): the two problems without a preset,
# on the family's best algorithm there with the authors' settings (RESULTS.md),
#   GB-BNAF, pendulum:        --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 (no --torch-compile: GB-BNAF trains eager)
#       --hyperparams noise_greedy_every:5 "policy_kwargs:'dict(net_arch=[256, 128], keep_best_greedy=True)'"  (select_pendulum)
#   NAF, target problem:      --algos naf --envs sb3_bnaf/TargetProblem-v0 --torch-compile, the same --hyperparams
#                                                                                                         (select_target)
# with the same rule against the authors' IQM over seeds 0-4 (pendulum -0.642, target problem -4.050).
# The pendulum pair was not run then (the session's cores went to the held-out runs and TD3 on Van der Pol). It
# ran on 2026-12-21 as registered, one seed per core and CSV (select_pendulum_seed<N>.csv; select_pendulum.csv is
# their concatenation): -0.228, -0.220, -0.220, -0.219, -0.253, IQM -0.223 against the authors' -0.642, so by the
# rule it is the pendulum's preset (hyperparams/improved/gb_bnaf.yml). Its greedy controls chatter (TV 44-76).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/selection.yml --seeds 0,1,2,3,4 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0,naf:sb3_bnaf/DubinsCar-v0,naf:sb3_bnaf/TargetProblem-v0,gb_bnaf:sb3_bnaf/Pendulum-v0 \
#       --out docs/benchmark/screening/selection/SELECTION.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/<algo>.yml)"
penalty:
  csv: screen_penalty.csv
  settings: "centre_penalty: 0.01 (the Van der Pol preset before this choice)"
greedy5:
  csv: screen_greedy5.csv
  settings: "noise_greedy_every: 5 alone (Van der Pol, seeds 0-1: the ablation)"
dubins_greedy5:
  csv: screen_dubins_greedy5.csv
  settings: "noise_greedy_every: 5 alone (the Dubins preset before this choice)"
select_vdp:
  csv: select_vdp.csv
  settings: "noise_greedy_every: 5, policy_kwargs keep_best_greedy=True"
select_dubins:
  csv: select_dubins.csv
  settings: "hyperparams/improved/naf.yml (noise_greedy_every: 5), policy_kwargs keep_best_greedy=True"
select_target:
  csv: select_target.csv
  settings: "noise_greedy_every: 5, policy_kwargs keep_best_greedy=True"
select_pendulum:
  csv: select_pendulum.csv
  settings: "noise_greedy_every: 5, policy_kwargs keep_best_greedy=True"
