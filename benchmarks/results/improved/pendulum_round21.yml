# The pendulum, twentieth session (issue #17, 2026-12-25), round 21: half the learning rate of round 20 with
# something against its chattering, and a rate between the two, on the seventh preset (the sixth with gradient_steps
# 2, chosen in round 19 on seeds 0-4: pendulum_round19.yml; hyperparams/improved/gb_bnaf.yml). Written and committed
# before any run of these.
# What motivates them (seeds 0-4 only): round 20's lr5e-4 (the seventh preset with learning_rate 5e-4) gave the
# project's two best pendulum seeds (-0.1144, -0.1014) and lost on seeds 2-4 (-0.1350, -0.1527, -0.1826; IQM -0.1340
# against -0.1321), with a median TV of 39.0 against the choice's 35.8 (p20_lr5e-4.csv). Its greedy control
# chatters more than the preset's (median TV 29.4): the centre's smoothness is the library's own term against it.
#   lr5e-4csm3e-3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams learning_rate:0.0005 centre_smoothness:0.003
#     three times the preset's centre smoothness (1e-3) beside half its rate. 0.01 on the ReLU-era pendulum preset
#     failed (-2.279 on seed 0, pendulum_interior.yml); 3e-3 has never run on the pendulum.
#   lr7e-4: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams learning_rate:0.0007
#     a rate between the preset's 1e-3 (IQM -0.1321, median TV 29.4) and round 20's 5e-4 (seeds 0-1 the best, TV 39.0).
# The rule (rounds 18-20's, on the seventh preset): p21_<name>_seed<N>.csv, one core and one CSV per seed.
# * Screen: the mean final greedy return (episode 1000, the deployed copy) over seeds 0-1 above the seventh preset's
#   -0.124701 (-0.125417, -0.123985; p18_gs2_seed0/1.csv), or within 0.002 of it (round 19's extension: such a
#   candidate goes on to seeds 2-4 too). Seed 0 first; seed 1 only if seed 0 is above -0.149402. If both pass, the
#   one with the higher mean goes on first; the other only if the first fails the choice.
# * Choice (seeds 0-4): IQM (scipy trim_mean 0.25) above the seventh preset's -0.132101 (p19_gs2.csv) with a median TV
#   <= 35.8 (3 x the optimal 11.92). Then seeds 5-9 once (heldout_pendulum_p21_<name>_seed<N>.csv), and the candidate
#   becomes the eighth preset (hyperparams/improved/gb_bnaf.yml).
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512), one core per run.
# lr5e-4csm3e-3 seed 0 (751 s): -0.2153 (TV 25.8); lr7e-4 seed 0 (774 s): -0.1667 (TV 12.0; the preset's -0.1254).
# Both are below -0.149402: both fail; seeds 1 not run.
# Amended at 09:06 [first written 09:40 by mistake; corrected at 09:09], before any run of this one, under the same rules (p21_<name>_seed<N>.csv):
#   ms10: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams model_selection_every:10
#     a new option (e8a9902, sb3_bnaf/common/selection.py ModelEpisodeSelection): every 10 environment steps the
#     acting network plays one greedy episode of a private copy of the environment (the problem's simulator) and
#     becomes the deployed copy if its return beats every copy scored so far (by the quiet training episodes too).
#     The rollouts, updates and random generators are the preset's (test_selection.py checks the online network
#     is the same), so each seed's run is the preset's run with 5000 more candidates for the deployed copy than the
#     200 quiet episodes. What motivates it (seeds 0-4 only): the online network at episode 1000 is far worse than
#     the kept copy (p21 lr7e-4 seed 0: online -1.7100, kept -0.1667; return_parts_round19.md), so the policies a
#     run passes through differ widely from one update to the next, and the kept copies improve late (episodes
#     800-920). Model-based, like model_actions: a simulated episode per 10 steps (21 ms here for the preset's
#     network, about 105 s a run), no training data. The seed-0 gate cannot stop it (its seed 0 is at least the
#     preset's -0.1254 but for the float32 rounding of the quiet episodes' rewards): seeds 0 and 1 run side by side.
# ms10 at 09:17: seed 0 at episode 780 -0.1038 (TV 36.7), seed 1 at episode 800 -0.1010 (TV 21.0); the deployed
# copy's return never falls, so these bound the final returns from below: the mean over seeds 0-1 is at least
# -0.1024, above -0.124701: ms10 passes the screen. Seeds 2-4 queued at once (09:17), on the cores as seeds 0-1 end.
# Amended at 09:17, before seeds 2-4 of ms10 have any result (for the session's compute; rounds 16-17 had the same
# clause): if seeds 0-3 decide the choice whatever seed 4 gives (the IQM with seed 4 at -inf, i.e. the mean of the
# three lowest of seeds 0-3, above -0.132101, and the third smallest TV of seeds 0-3 <= 35.8), seeds 5-9 may be
# queued while seed 4 runs; if seeds 0-3 decide it fails whatever seed 4 gives, seed 4 is stopped.
# ms10 seeds 0-1 (756 s, 743 s): -0.1038 (TV 36.7; the preset's -0.1254), -0.0944 (TV 17.9; the preset's -0.1240),
# mean -0.0991 against -0.124701: it passes the screen. Seed 1's is the best pendulum run of the project (before it
# -0.1014, p20_lr5e-4_seed1.csv).
# ms10 seeds 2-3 (863 s, 862 s, side by side): -0.1093 (TV 35.3), -0.1246 (TV 36.7). Seeds 0-3 do not decide the
# choice: its IQM over seeds 0-4 is above -0.132101 whatever seed 4 gives (at worst -0.1125, the mean of the three
# lowest of seeds 0-3), but its median TV is <= 35.8 if and only if seed 4's TV is (seeds 0-3: 36.7, 17.9, 35.3,
# 36.7). Seeds 5-9 wait for seed 4 (from 09:34).
# Amended at 09:35, while ms10's seed 4 runs (no result of it seen), before any run of this one, under the same
# rules (p21_<name>_seed<N>.csv), on the free core:
#   ms10gs1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams model_selection_every:10 gradient_steps:1
#     the sixth preset (one update per step) with the model's selection: its runs are the sixth's runs (p16, whose
#     median TV over seeds 0-4 is 27.2 against the seventh's 29.4) with 5000 more candidates for the deployed copy.
#     If ms10 fails the choice, ms10gs1 is screened and chosen as the rule says (against the seventh preset). If ms10
#     is chosen (the eighth preset), ms10gs1 is measured against it instead: screen above ms10's -0.099070 over seeds
#     0-1 (or within 0.002), choice IQM above ms10's over seeds 0-4, median TV <= 35.8.
# ms10gs1 seed 0 (510 s): -0.1151 (TV 41.5; the sixth's -0.1244, ms10's -0.1038): above -0.149402, its seed 1 runs
# (from 09:45).
# ms10 seed 4 (795 s): -0.1162 (TV 15.6), the preset's own seed 4 (-0.1162, TV 15.6: no scored network beat its
# quiet episodes' best). Over seeds 0-4 (p21_ms10.csv, the concatenation of p21_ms10_seed<N>.csv): -0.1038, -0.0944,
# -0.1093, -0.1246, -0.1162: IQM -0.109744 against -0.132101, median -0.1093 (the seventh's -0.1254), median TV 35.34
# against 35.8: **ms10 is chosen, the eighth pendulum preset** (hyperparams/improved/gb_bnaf.yml:
# model_selection_every 10). Seeds 5-9 started at once (09:49; heldout_pendulum_p21_ms10_seed<N>.csv). Figures:
#   python -c "import pandas as pd; from scipy.stats import trim_mean; d = pd.read_csv('benchmarks/results/improved/p21_ms10.csv');
#       d = d[d.episode == 1000]; print(trim_mean(d.greedy_return, 0.25), d.greedy_return.median(), d.total_variation.median())"
# ms10gs1 seed 1 (659 s): -0.1162 (TV 35.2): mean over seeds 0-1 -0.115635. ms10 being chosen, it is measured against
# ms10's -0.099070 (and -0.101070 with the 0.002): it fails. (Against the seventh's -0.124701 it would have passed.)
# A check of the option's claim on these runs (10:06): the training episodes of ms10's seeds 0-4 are the seventh
# preset's, all 1000 returns and lengths of each seed's Monitor file the same as p18_gs2_seed0/1's and p19_gs2_seed2-4's:
#   cd benchmarks/runs/improved && diff <(tail -n +3 p18_gs2_seed0/gb_bnaf/*/zoo/gb_bnaf/*/0.monitor.csv | cut -d, -f1,2) \
#       <(tail -n +3 p21_ms10_seed0/gb_bnaf/*/zoo/gb_bnaf/*/0.monitor.csv | cut -d, -f1,2)    (prints nothing; so for 1-4)
# so the gain is the selection alone: per seed +0.0217, +0.0296, +0.0376, +0.0255, 0.0000 (from the CSVs at episode 1000).
# Corrections after the session's review (11:05; none touches a choice): [a] the motivation's "the project's two
# best pendulum seeds (-0.1144, -0.1014)" (from round 20's report) is wrong for -0.1144: -0.1043 (pact_tanh_seed1.csv)
# and -0.1081 (the tuning CSVs) lie between them. [b] "the kept copies improve late (episodes 800-920)": the seventh
# preset's seeds 0-4 reached their final kept copies at episodes 720, 600, 600, 800, 800, and lr7e-4 seed 0 at 640;
# only some of round 20's runs did so at 800-920. [c] "online -1.7100" for lr7e-4 seed 0 is inspect_run's row,
# now in return_parts_round21.md (it was not in return_parts_round19.md, which this file first cited). [d] The
# training episodes are checked by their returns and lengths (the Monitor files' r and l columns); their times
# differ. [e] Since ms10 is the eighth preset, hyperparams/improved/gb_bnaf.yml holds model_selection_every: 10: the
# commands above for lr5e-4csm3e-3, lr7e-4 and ms10gs1 (run on the seventh's file) now need model_selection_every:0
# beside them (ms10gs1: model_selection_every:10 stays), and the `preset` entry below is the seventh, no longer the file.
# [f] (the review of the whole change, 11:17): the "21 ms ... about 105 s a run" above came from an uncommitted
# timing; benchmarks/model_selection_cost.py measures 23.8 ms an episode, 119 s a run at k = 10, 15.5 % of the run's
# updates (benchmarks/results/model_selection_cost.txt).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round21.yml \
#       --seeds 0,1,2,3,4 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_round21/PENDULUM_ROUND21.md
preset:
  csv: p19_gs2.csv
  settings: "the seventh pendulum preset (the sixth with gradient_steps: 2; hyperparams/improved/gb_bnaf.yml)"
lr5e-4csm3e-3:
  csv: p21_lr5e-4csm3e-3.csv
  settings: "the seventh preset with learning_rate: 5e-4 and centre_smoothness: 3e-3"
lr7e-4:
  csv: p21_lr7e-4.csv
  settings: "the seventh preset with learning_rate: 7e-4"
ms10:
  csv: p21_ms10.csv
  settings: "the seventh preset with model_selection_every: 10 (a greedy episode of the problem's model every 10 steps)"
ms10gs1:
  csv: p21_ms10gs1.csv
  settings: "the sixth preset (gradient_steps: 1) with model_selection_every: 10"
