# More noise-free episodes for the selection (issue #17, 2026-12-22 twelfth session). On every problem the presets'
# gain is mostly selection among the policies a run has played (keep_best_greedy deploys the best quiet episode's
# network; IMPROVED.md, "Where it stands"): the online networks at episode 1000 are worse than the kept copies. Only
# k = 5 was ever screened for noise_greedy_every (200 quiet episodes of 1000). With k = 2 there are 500 candidates
# for the selection, and half of the replayed transitions are the greedy policy's own (the trajectory it deploys),
# at the price of half the exploring episodes. Candidate, on top of each problem's preset (the file of its choice on
# seeds 0-4, not of any held-out result):
#   ge2: --conf-file hyperparams/improved/<algo>.yml --hyperparams noise_greedy_every:2
#        target problem: --algos naf --torch-compile (as the preset's runs); pendulum: --algos gb_bnaf
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (ge2_<problem>_seed<N>.csv; ge2_<problem>.csv
# is their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams noise_greedy_every:2 \
#       --csv benchmarks/results/improved/ge2_target_seed0.csv --runs-dir benchmarks/runs/improved/ge2_target_seed0
# The rule, written and committed before any of these runs started.
# * Target problem. The preset (tma_ma1.csv) on seeds 0-1: -0.251, -1.024 (mean -0.637); on seeds 0-4 IQM -1.166.
#   Screen: ge2 goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over seeds
#   0-1 is above -0.637. Choice (seeds 0-4): it becomes the target problem's preset if its IQM over seeds 0-4 is
#   above -1.166; then seeds 5-9, once.
# * Pendulum. The preset (pi_gb_csm1e-4.csv) on seeds 0-1: -0.173, -0.178 (mean -0.1757); on seeds 0-4 IQM -0.183.
#   Screen: ge2 goes on to seeds 2-4 if its mean over seeds 0-1 is above -0.1757. Choice: it becomes the pendulum's
#   preset if its IQM over seeds 0-4 is above -0.183; then seeds 5-9, once.
# Screen result, target problem (2026-12-22, the 2-core AMD EPYC VM (Zen 3, AVX2), one core per run; episode 1000,
# the deployed copy): seed 0 -0.028 (TV 19.8; gap 0.026, the best return of any family run in the committed
# CSVs; its kept copy from episode 600), seed 1 -2.022 (TV 10.6; the preset's -1.024), mean -1.025 against the preset's
# -0.637: it fails, and seeds 2-4 are not run. Its seed 1 climbed slowly (-3.28 from episode 300 to 600, -2.39 at
# 800), as the preset's seed 1 did (-2.585 from 500 to 700).
# Screen result, pendulum (the same machine and form): seed 0 -0.1782 (TV 52.0), seed 1 -0.1781 (TV 70.1), mean
# -0.1782 against the preset's -0.1757: it fails (by 0.0025), and seeds 2-4 are not run. Both seeds climbed
# faster than the preset's (seed 0 -0.209 at episode 400, where the preset's was -0.953) and ended where the
# preset's ended, -0.17 to -0.18: on the pendulum more candidates for the selection do not lower the control cost,
# the floor of what GB-BNAF's greedy policies reach.
# Added after the target problem's screen, before any Van der Pol run (2026-12-22): the same candidate on Van der
# Pol as a remedy for stuck runs. noise_greedy_every was introduced for them (OPTIONS.md: a greedy policy pinned at
# a bound deploys a trajectory the noisy episodes never visit); k = 2 puts that trajectory into half of the
# episodes. The Van der Pol preset (BNAF, hyperparams/improved/bnaf.yml: keep_best_greedy, noise_greedy_every 5,
# centre_smoothness 0.01, model_actions 1; --torch-compile as its runs) on seeds 0-4 (vma_csm_ma1.csv): -0.0421,
# -0.0473, -0.0567, -0.7929 (seed 3 stuck on a nearly constant control), -0.1625; IQM -0.0888. Its gap target is
# met; what it lacks is robustness, which shows on its seeds 3 and 4, so these two are the screen's seeds:
# * Screen (seeds 3 and 4): ge2 goes on to seeds 0-2 if its mean over seeds 3-4 is above the preset's -0.4777 and
#   neither seed's TV exceeds 3 x the optimal control's (1.54).
# * Choice (seeds 0-4): it becomes the Van der Pol preset if its IQM over seeds 0-4 is above -0.0888 and its median
#   TV is at most 1.54; then seeds 5-9, once.
# Screen result, Van der Pol (seeds 3 and 4, --torch-compile, one core per run): seed 3 -0.9069 (TV 0.447; stuck
# again, as the preset's seed 3 was at -0.7929), seed 4 -0.0409 (TV 1.272; the preset's -0.1625), mean -0.4739
# against -0.4777, both TV <= 1.54: it passes (by 0.004, on seed 4 alone; it is no remedy for seed 3's stuck run),
# and seeds 0-2 (ge2_vdp_seed<N>.csv) were queued.
# The choice (seeds 0-4, episode 1000, the deployed copy): seed 0 -1.0243 (TV 0.160), seed 1 -0.3278 (TV 0.006),
# seed 3 -0.9069, seed 4 -0.0409: seeds 0 and 1 ended stuck on nearly constant controls (the preset's were at
# -0.042 and -0.047). With these four the IQM over seeds 0-4 (the mean of the middle three) is at most -0.425
# whatever seed 2 gives (at best the middle three are -0.907, -0.328, -0.041), below -0.0888: it fails, and seed 2
# was not run (ge2_vdp.csv holds seeds 0, 1, 3, 4). On Van der Pol half the episodes noise-free made three of four
# runs stuck, where the preset had one of five: fewer exploring episodes, and the pinned greedy trajectory in half
# of the replay.
# Added after the three screens above, before its runs (2026-12-22): k = 3 on the target problem, between the
# screened 2 (seed 0 -0.028, the best return there; seed 1 -2.022, slower than the preset's) and the preset's 5:
# 333 quiet episodes for the selection, two exploring episodes of three.
#   ge3: --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams noise_greedy_every:3
#   (ge3_target_seed<N>.csv; ge3_target.csv their concatenation)
# * Screen: ge3 goes on to seeds 2-4 if its mean over seeds 0-1 is above the preset's -0.637. Choice: it becomes the
#   target problem's preset if its IQM over seeds 0-4 is above -1.166; then seeds 5-9, once.
# Screen result, target problem, k = 3: seed 0 -2.062 (TV 16.5; k = 2 gave -0.028, the preset -0.251), seed 1
# -2.068 (TV 11.0), mean -2.065 against -0.637: it fails, and seeds 2-4 are not run. Over k = 2, 3, 5 the
# target problem's seeds 0-1 move by up to 2 in return with no order in k: the per-seed spread, not k, decides.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/greedy_every.yml \
#       --seeds 0,1 --only naf:sb3_bnaf/TargetProblem-v0,gb_bnaf:sb3_bnaf/Pendulum-v0 \
#       --out docs/benchmark/screening/greedy_every/GREEDY_EVERY.md
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/greedy_every.yml \
#       --seeds 0,1,3,4 --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/greedy_every/GREEDY_EVERY_VDP.md
target_preset:
  csv: tma_ma1.csv
  settings: "the target problem's preset: hyperparams/improved/naf.yml (keep_best_greedy, noise_greedy_every 5, model_actions 1)"
target_ge2:
  csv: ge2_target.csv
  settings: "the target problem's preset with noise_greedy_every: 2"
pendulum_preset:
  csv: pi_gb_csm1e-4.csv
  settings: "the pendulum's preset: hyperparams/improved/gb_bnaf.yml (keep_best_greedy, noise_greedy_every 5, hjb_weight 0.1, centre_smoothness 1e-4, create_graph)"
pendulum_ge2:
  csv: ge2_pendulum.csv
  settings: "the pendulum's preset with noise_greedy_every: 2"
vdp_preset:
  csv: vma_csm_ma1.csv
  settings: "the Van der Pol preset: hyperparams/improved/bnaf.yml (keep_best_greedy, noise_greedy_every 5, centre_smoothness 0.01, model_actions 1)"
vdp_ge2:
  csv: ge2_vdp.csv
  settings: "the Van der Pol preset with noise_greedy_every: 2"
target_ge3:
  csv: ge3_target.csv
  settings: "the target problem's preset with noise_greedy_every: 3"
