# The pendulum, nineteenth session (issue #17, 2026-12-25): seeds 2-4 for round 18's two nearest misses.
# Where it stands: the sixth preset (GB-BNAF, hyperparams/improved/gb_bnaf.yml; p16_hjb0.3_cp1e-4_start0.5.csv) has a
# held-out gap of 0.105 (target 0.10: missed by 0.005) and TV 2.32 x the optimal (target 3: met).
# Why a rule change: the two-seed screen of rounds 17-18 compares a candidate's seeds 0-1 with the preset's seeds 0-1,
# -0.1244 and -0.1237, which are the preset's two best of five (its seeds 2-4: -1.1575, -0.1604, -0.1323). The choice
# itself is made over seeds 0-4 (IQM, the middle three of five), where the preset's IQM, -0.1390, is 0.015 below its
# seeds-0-1 mean. Two candidates of round 18 came within 0.002 of that mean; every other candidate of rounds 17-18
# missed it by 0.0099 or more (ma1 0.0099, batch256 0.0107, cp3e-4 0.0168, ...; from the p17_/p18_ seed-0/1 CSVs):
#   gs2:    --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:2
#           seeds 0-1 -0.1254, -0.1240 (mean -0.124701, 0.0007 below the preset's), TV 29.4, 19.8
#   gs2ma1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:2 model_actions:1
#           seeds 0-1 -0.1391, -0.1120 (mean -0.125544, 0.0015 below), TV 30.4, 39.2
# The 0.002 is chosen after seeing round 18's seeds 0-1 (choice seeds; no held-out seed was run or read for either).
# The rule, written and committed before any run of round 19:
# * Order: gs2 first (the higher seeds-0-1 mean), then gs2ma1 only if gs2 fails the choice.
# * Choice (seeds 0-4, unchanged from rounds 17-18): a candidate becomes the pendulum's preset if its IQM over seeds
#   0-4 (scipy trim_mean 0.25: the middle three) is above the preset's -0.1390 with a median TV <= 35.8 (3 x the
#   optimal 11.92). Seeds 0-1 are round 18's rows (p18_<name>_seed0/1.csv, unchanged); seeds 2-4 run here, one core
#   and one CSV per seed (p19_<name>_seed<N>.csv); p19_<name>.csv is the concatenation of the five.
# * If it is chosen: seeds 5-9 once (heldout_pendulum_p19_<name>_seed<N>.csv), and they are the reported numbers
#   whatever they give; heldout.yml gets the row with `preset: true` and HELDOUT.md is regenerated. If seeds 0-3 and a
#   partial seed-4 run already decide the choice (a keep_best_greedy run's evaluations never fall from episode 20 on,
#   pendulum_round18.yml has the check, so a partial run bounds its final return from below), seeds 5-9 may be
#   queued while seed 4 runs.
# * gs2's seed 2 ran in round 18 to episode 500 and was stopped, its rows deleted unread (pendulum_round18.yml); this
#   session did not read that run's log. Runs are deterministic on this machine, so the rerun repeats it.
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512), one core per run, the same form as round 18
# (it gives the Zen 3 runs' evaluations exactly, pendulum_round17.yml).
# gs2 seeds 2 and 3 (side by side, one core each; 827 s and 808 s): -0.1469 (TV 32.5; the preset's -1.1575) and
# -0.1501 (TV 44.5; the preset's -0.1604). With seeds 0-1 (-0.1254, -0.1240), gs2's IQM over seeds 0-4 is above the
# preset's (exactly -0.1389997, from p16_hjb0.3_cp1e-4_start0.5.csv) if and only if seed 4 gives more than -0.14468
# (the preset's seed 4: -0.1323); its median TV is at most 32.5 whatever seed 4 gives. Seed 4 runs.
# Amended at 06:03, while gs2's seed 4 was at episode 200 (-0.2232 there): gs2ma1's seed 2 starts on the free core,
# before gs2's result; its rows count only if gs2 fails the choice, and are deleted unread otherwise.
# gs2 seed 4 (684 s): -0.1162 (TV 15.6; the preset's -0.1323). gs2 over seeds 0-4 (p19_gs2.csv): -0.1254, -0.1240,
# -0.1469, -0.1501, -0.1162: IQM -0.132101 (the preset's -0.1389997), median -0.1254 (the preset's -0.1323), median
# TV 29.4 (<= 35.8). **gs2 is chosen: the pendulum's seventh preset is the sixth with gradient_steps 2.** gs2ma1's
# seed-2 run was stopped at once (06:11) and its rows and log deleted unread; gs2ma1 informs nothing further.
# Seeds 5-9 start at 06:11, one core per run (heldout_pendulum_p19_gs2_seed<N>.csv). From the repository root:
#   python -c "import csv, numpy as np; from scipy.stats import trim_mean; r=[x for x in csv.DictReader(open(
#     'benchmarks/results/improved/p19_gs2.csv')) if x['episode']=='1000']; g=[float(x['greedy_return']) for x in r];
#     print(trim_mean(g, 0.25), np.median(g), np.median([float(x['total_variation']) for x in r]))"
# Held out (seeds 5-9, run once after the choice, 06:11-06:46, one core per run; heldout_pendulum_p19_gs2_seed<N>.csv,
# concatenated in heldout_pendulum_p19_gs2.csv): -0.1559, -0.1514, -0.1432, -0.1407, -0.1586: median -0.1514 (gap
# 0.119 to J* -0.0322; the sixth preset's -0.1375, gap 0.105), IQM -0.1502 (the sixth's -0.1512), median TV 30.6
# (2.57 x the optimal; the sixth's 27.6). The seventh preset did not hold up on the median: every held-out seed lies
# in -0.141 to -0.159, while three of the sixth's lay in -0.1360 to -0.1375 and one was stuck (-0.8157). It is the
# pendulum's preset now, as the rule says (heldout.yml: pendulum_p19, `preset: true`); the target stays missed, by
# 0.019. Figures from the repository root:
#   python -c "import csv, numpy as np; from scipy.stats import trim_mean; r=[float(x['greedy_return']) for x in
#     csv.DictReader(open('benchmarks/results/improved/heldout_pendulum_p19_gs2.csv')) if x['episode']=='1000'];
#     print(r, np.median(r), np.median(r) + 0.0322, trim_mean(r, 0.25))"
# Run times (the workers' log, one core per run, seconds; descriptive only): seeds 2-4 827, 808, 684; held-out seeds
# 5-9 717, 714, 726, 738, 642 (IMPROVED.md's "11-14 minutes a run").
preset:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "the sixth pendulum preset (hyperparams/improved/gb_bnaf.yml)"
gs2:
  csv: p19_gs2.csv
  settings: "the preset with gradient_steps: 2"
