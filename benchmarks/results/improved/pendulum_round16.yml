# The pendulum, sixteenth session (issue #17, 2026-12-23): one candidate on top of the fifth preset (GB-BNAF:
# keep_best_greedy, noise_greedy_every 5, hjb_weight 0.1, centre_smoothness 1e-3 with create_graph, Tanh layers;
# hyperparams/improved/gb_bnaf.yml), whose held-out gap is 0.118 (target 0.10) and TV 3.70 x the optimal (target 3).
# What motivates it (seeds 0-4 only, pendulum_round15.yml): hjb_weight 0.3 with centre_penalty 1e-4 passed its screen
# (seeds 0-1: -0.1256 TV 15.3, -0.1196 TV 33.2) and on seed 4 kept the preset's return (-0.1573), but seeds 2 and 3
# never swung the pendulum up (-1.6464, -1.1698). The fourteenth session's centre_penalty 1e-3 did the same to seed 1.
# The likely mechanism: the penalty flattens V's slope in x2 on the replayed states before the swing-up, which needs
# the large controls, is learned. The preset (no penalty) first passes -0.5 at episodes 160, 100, 380, 720, 80 on
# seeds 0-4 (pact_tanh.csv), the pair at 280, 60, never, never, 100. The candidate keeps the penalty off for the
# first half of the run (centre_penalty_start, new this session: the fraction of the run before which the penalty is
# off), so that the swing-up is learned first and the penalty then removes the chattering:
#   hjb0.3_cp1e-4_start0.5: --conf-file hyperparams/improved/gb_bnaf.yml \
#       --hyperparams hjb_weight:0.3 centre_penalty:0.0001 centre_penalty_start:0.5
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (p16_<name>_seed<N>.csv; p16_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.3 centre_penalty:0.0001 \
#       centre_penalty_start:0.5 --csv benchmarks/results/improved/p16_hjb0.3_cp1e-4_start0.5_seed0.csv \
#       --runs-dir benchmarks/runs/improved/p16_hjb0.3_cp1e-4_start0.5_seed0
# The rule, written and committed before any of the runs started (round 15's, against the fifth preset). The fifth
# preset (pact_tanh.csv) on seeds 0-1: -0.1528, -0.1043 (mean -0.1286), TV 48.9, 37.2; on seeds 0-4 IQM -0.1553,
# median TV 37.2. The chattering target is TV <= 35.8 (3 x the optimal 11.92).
# * Screen: the candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over
#   seeds 0-1 is above -0.1286, or at least -0.1486 (within 0.02) with both seeds' TV <= 35.8.
# * Choice (seeds 0-4): it becomes the pendulum's preset if its IQM over seeds 0-4 is above -0.1553, or at least
#   -0.1753 with a median TV <= 35.8. Then seeds 5-9, once (heldout_pendulum_p16_seed<N>.csv). If seeds 0-3 already
#   decide the choice whatever seed 4 gives, seeds 5-9 may be queued while seed 4 runs.
# Screen result (2026-12-23, the 2-core AMD EPYC VM (family 25 model 1, Zen 3, AVX2), one core per run, about 8.5
# minutes a run; episode 1000, the deployed copy): seed 0 -0.1244 (TV 17.2; the preset's -0.1528, TV 48.9), seed 1
# -0.1237 (TV 45.4; the preset's -0.1043, TV 37.2), mean -0.1240 against -0.1286: it passes (on the return) and goes
# on to seeds 2-4 (seeds 2-3 started at once, seed 4 after them). Until episode 500 each run is hjb0.3's of round 15 (the same seed 0 return
# -0.1386, TV 47.6, kept from episode 380); both improved after the penalty started: seed 0 -0.1244 at episode 820,
# seed 1 -0.1497 at 800 and -0.1237 at 920. inspect_run.py (return_parts_round16.md): the deployed copies at a bound on
# 42 % and 18 % of the steps, control cost 0.116 and 0.106, terminal reward -0.008 and -0.017.
# Seeds 2-3 (the same machine and form): seed 2 -1.1575 (TV 15.4; the preset's -0.1597), seed 3 -0.1604 (TV 44.9; the
# preset's -0.1656). Seed 2 never swings up, and not because of the penalty: its kept return is -1.2370 from episode
# 120 to 820, before the penalty starts at episode 500 (the preset's seed 2 had -0.2412 at episode 500), so on this
# seed it is hjb_weight 0.3 that keeps it down. Seed 3 swings up at episode 60-140 (round 15's pair, with the penalty
# from the start, never did). inspect_run.py: the deployed copies' terminal rewards -1.067 and -0.009, control cost
# 0.090 and 0.152. Seeds 0-3 do not decide the choice: with seed 2 the lowest, the IQM is the mean of -0.1244,
# -0.1604 and seed 4's return where seed 4 lies between them and -1.1575, so it is above -0.1553 if seed 4 gives more
# than -0.1811 (and at least -0.1753 if it gives at least -0.2411 with a TV <= 35.8, the median TV then being <= 35.8).
# Seed 4 runs next; seeds 5-9 wait for it.
# Amended while seed 4 ran (seeds 0-3 only informed it), before any run of this second candidate: the penalty from the
# run's middle on the preset's hjb_weight 0.1 (seed 2 above is stuck under hjb_weight 0.3 before the penalty starts,
# while on seeds 0-1 both runs improved after it started):
#   cp1e-4_start0.5: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:0.0001 centre_penalty_start:0.5
# It runs only if the first candidate is not chosen, under the same screen and choice rules (against the fifth
# preset; p16_<name>_seed<N>.csv).
# Seed 4 (the same machine and form): -0.1323 (TV 27.2; the preset's -0.1535, TV 43.1). Its kept copies' TV fell from
# 65.2 (episode 360) to 21.7-28.0 after the penalty started (episodes 540-1000) while the return rose from -0.1551 to
# -0.1323. inspect_run.py: the deployed copy at a bound on 18 % of the steps, control cost 0.087, terminal reward
# -0.046. Over seeds 0-4: -0.1244, -0.1237, -1.1575, -0.1604, -0.1323, median -0.1323 (the preset's -0.1535), IQM
# -0.1390 (scipy's trim_mean(0.25): the mean of -0.1244, -0.1323, -0.1604) against the preset's -0.1553, median TV
# 27.2 (2.28 x the optimal 11.92; the preset's 37.2): **it is chosen**, and becomes the pendulum's sixth preset in
# hyperparams/improved/gb_bnaf.yml. The second candidate (cp1e-4_start0.5) is not run. Seeds 5-9 run once
# (heldout_pendulum_p16_seed<N>.csv), queued at once.
# Report over seeds 0-4:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round16.yml \
#       --seeds 0,1,2,3,4 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_round16/PENDULUM_ROUND16.md
preset:
  csv: pact_tanh.csv
  settings: "the fifth pendulum preset (Tanh; hyperparams/improved/gb_bnaf.yml)"
hjb0.3_cp1e-4:
  csv: p15_hjb0.3_cp1e-4.csv
  settings: "the preset with hjb_weight: 0.3 and centre_penalty: 1e-4 (round 15)"
hjb0.3_cp1e-4_start0.5:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "the preset with hjb_weight: 0.3 and centre_penalty: 1e-4 from the run's middle (centre_penalty_start: 0.5)"
