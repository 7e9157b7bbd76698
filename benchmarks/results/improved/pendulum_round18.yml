# The pendulum, eighteenth session (issue #17, 2026-12-25): n-step targets and clipped double V on top of the sixth
# preset (GB-BNAF: keep_best_greedy, noise_greedy_every 5, hjb_weight 0.3, centre_smoothness 1e-3 with create_graph,
# Tanh layers, centre_penalty 1e-4 from the run's middle; hyperparams/improved/gb_bnaf.yml), whose held-out gap is
# 0.105 (target 0.10: missed by 0.005) and TV 2.32 x the optimal (target 3: met).
# What motivates them (seeds 0-4 only):
#   n3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams n_steps:3
#   n5: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams n_steps:5
#     n-step targets have not been screened on any pendulum preset (OPTIONS.md). On the target problem they moved the
#     seeds-0-4 IQM of the preset from -1.166 to -0.547 (n 3) and then -0.109 (n 5; target_n_steps.yml,
#     target_round17.yml). The pendulum's kept copies improve late (seed 0 at episode 820, seed 1 at 920,
#     pendulum_round17.yml), and its seed 2 is stuck at -1.2370 from episode 120 to 800 (-1.1575 from 820): a target that carries the reward of
#     n steps per update propagates V faster, and with the behaviour policy's noisy actions inside it the target is
#     lower, against the critics' measured over-optimism (TUNING.md section 2). The HJB residual uses only the
#     observations, so it is the same term under an n-step buffer.
#   twin: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams \
#       policy_kwargs:"dict(net_arch=[256, 128], keep_best_greedy=True, create_graph=True, activation_fn=nn.Tanh, n_value_networks=2)"
#     clipped double V (the target takes the smaller of two target V's), against the same over-optimism; screened
#     only on the authors' settings so far (screening.yml). Run only if a core is free after n3 and n5.
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (p18_<name>_seed<N>.csv; p18_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams n_steps:3 \
#       --csv benchmarks/results/improved/p18_n3_seed0.csv --runs-dir benchmarks/runs/improved/p18_n3_seed0
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512), which gives the Zen 3 runs' evaluations
# exactly (pendulum_round17.yml, repro_p16_seed0.csv), so the preset's rows are comparable.
# The rule, written and committed before any of the runs started (the same as round 17's). The sixth preset
# (p16_hjb0.3_cp1e-4_start0.5.csv) on seeds 0-1: -0.1244, -0.1237 (mean -0.1240), TV 17.2, 45.4; on seeds 0-4 IQM
# -0.1390, median TV 27.2. The chattering target is TV <= 35.8 (3 x the optimal 11.92).
# * Screen: a candidate passes if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1 is
#   above -0.1240. If more than one passes, only the one with the highest mean goes on to seeds 2-4.
# * Choice (seeds 0-4): it becomes the pendulum's preset if its IQM over seeds 0-4 is above -0.1390 with a median TV
#   <= 35.8. Then seeds 5-9, once (heldout_pendulum_p18_seed<N>.csv). If seeds 0-3 already decide the choice whatever
#   seed 4 gives, seeds 5-9 may be queued while seed 4 runs (a keep_best_greedy run's evaluated return never falls
#   once a copy is kept, from episode 20 on (episode 0 is the untrained network's), target_round17.yml has the check, so a partial run bounds its final return from below).
# Amended while n3's and n5's seed-0 runs were at episode 100 (no result of round 18 seen), before any run of these:
#   ma1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams model_actions:1
#     Bellman targets of one unplayed action per replayed state, stepped by the problem's model. GB-BNAF's advantage
#     is -(u - mu~)^T P (u - mu~) + ... with mu~ = 1/2 r^-1 g^T dV/dx, so a target at another action of the same
#     state fits dV/dx itself, the quantity the greedy action is made of. On the pendulum's first preset it passed
#     its screen (-0.206 against -0.224, pendulum_control_cost.yml) and lost the choice to hjb_weight 0.1 by
#     the screen's mean only; it has not been run beside the HJB residual and the centre penalty.
#   twin (above) is a candidate under the same rule.
# Order, for the session's compute: seed 0 of every candidate first; a candidate's seed 1 runs only if the mean can
# still pass, i.e. its seed 0 is above -0.1480 (then seed 1 needs more than -0.1000, better than any pendulum run of
# the project, the best -0.1043).
# Seed 0 (2026-12-25, the Zen 5 VM, one core per run, about 10 minutes a run; episode 1000, the deployed copy):
# n3 -0.1475 (TV 21.4; the preset's -0.1244), above -0.1480 by 0.0005, so its seed 1 runs (it passes only if seed 1
# gives more than -0.1005); n5 -0.3915 (TV 23.3): it fails (seed 1 would need more than +0.1434 [a]), seed 1 not run.
# ma1 seed 0 -0.1379 (TV 47.4; its kept copy from episode 700; about 14 minutes a run): its seed 1 runs
# (it passes if seed 1 gives more than -0.1102 [a]); twin seed 0 -0.1597 (TV 35.4): it fails (seed 1 would need more
# than -0.0883), seed 1 not run.
# n3 seed 1 -0.1784 (TV 25.4): mean -0.1629, it fails.
# Amended while ma1's seed 1 ran (seeds 0-1 informed it), before any run of these, under the same screen, choice and
# order rules (p18_<name>_seed<N>.csv):
#   hjb0.5: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.5
#   hjb1.0: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:1.0
#     under the penalty from the middle the HJB weight moved seeds 0-1 from -0.1561/-0.1464 (0.1, round 17) to
#     -0.1244/-0.1237 (0.3, the preset); no larger weight has run beside the penalty and Tanh (1.0 failed on the
#     authors' ReLU settings, 0.3 on the first preset, both before the smooth activation). The greedy action is
#     clip(150 dV/dx2) and the residual is the term that fits dV/dx itself.
# Amended while hjb0.5's seed-0 run was at episode 80 and hjb1.0's queued (no result of theirs seen), before any run of
# this one, under the same rules (p18_avg_seed<N>.csv):
#   avg: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams \
#       policy_kwargs:"dict(net_arch=[256, 128], keep_best_greedy=True, create_graph=True, activation_fn=nn.Tanh, average_tau=0.001)"
#     the policy acts with a Polyak average of the online network (time constant 1000 steps, 20 episodes), and the
#     quiet episodes' candidates are copies of the average. The deployed copies pay 3-4 times the optimal control
#     cost; the greedy action is clip(150 dV/dx2), so SGD noise in dV/dx2 of a few thousandths is a noise of a
#     sizable part of U in u, and a quadratic cost pays for that noise's variance. An average of the weights
#     smooths it. Screened only alone on the authors' settings (with ReLU and no selection: -4.094, -0.820).
# ma1 seed 1 -0.1300 (TV 39.6): mean -0.1339 [a], it fails (the closest of round 18 so far).
# hjb0.5 seed 0 -0.1894 (TV 49.5): it fails (seed 1 would need more than -0.0586), seed 1 not run. hjb1.0 seed 0
# -0.1447 (TV 47.2): its seed 1 runs (it passes if seed 1 gives more than -0.1033).
# Amended while hjb1.0's seed 1 and avg's seed 0 ran (no result of theirs at episode 1000 seen), before any run of
# these two, under the same rules (p18_<name>_seed<N>.csv):
#   gs2: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:2
#     the replay ratio (the issue's list): two updates per environment step. The preset's kept copies improve late
#     (seed 0 at episode 820, seed 1 at 920; round 18's ma1 seed 0 at 700) and the budget is fixed at 1000 episodes,
#     so more updates per episode may reach the later copies sooner. About twice a run's time.
#   ge2: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams noise_greedy_every:2
#     500 quiet episodes for the selection instead of 200; it failed on the third preset by 0.0025 of the screen's
#     mean (greedy_every.yml, before the HJB residual at 0.3 and the centre penalty, under which the kept copies
#     improve late, where the noise is small and a quiet episode every second one loses little exploration).
# avg seed 0 -0.1913 (TV 47.0): it fails (seed 1 would need more than -0.0567), seed 1 not run. hjb1.0 seed 1
# -0.1491 (TV 24.0): mean -0.1469, it fails.
# gs2 seed 0 -0.1254 (TV 29.4; 16 minutes, the preset 8-9 here): its seed 1 runs (it passes if
# seed 1 gives more than -0.1226); ge2 seed 0 -0.1322 (TV 25.0): its seed 1 runs (it passes if seed 1 gives more
# than -0.1158).
# For the session's compute, gs2's seed 2 is queued behind these two seed-1 runs, before either result (as round 17
# did for batch256): its rows count only if gs2 passes the screen, and are deleted otherwise.
# ge2 seed 1 -0.1651 (TV 41.2): mean -0.1486 [a], it fails.
# gs2 seed 1 -0.1240 (TV 19.8): mean -0.124701 against the preset's -0.1240105 (-0.124357, -0.123664): it fails,
# by 0.0007. Its seed-2 run (queued before the result) was stopped at episode 500 and its rows deleted.
# Amended after gs2's screen (seeds 0-1 informed it), before any run of these two, under the same rules
# (p18_<name>_seed<N>.csv):
#   nd750: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams noise_decay_episodes:750
#   ns0.2: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams noise_std:0.2
#     the preset's seed-0 online network at episode 1000 (inspect_run.py --trajectory 1 on repro_p16_seed0 prints
#     its greedy episode, return -0.3149; the deployed copy's, -0.1244, is not printed step by step), after a first
#     push of -0.67, plays |u| < 0.3 for a second (steps 1-10) near the hanging state, where the optimal control
#     pumps at once (-0.90, -1.11, ...), and then pushes at a bound for long stretches: V's slope in x2 near the
#     start (the optimal one about -0.006, since u = 150 dV/dx2) is flat in that V. [b] The kept copies improve late, when the noise factor is small (it falls
#     linearly from 1 to 0.01 over the 1000 episodes; the OU noise's std at factor 1 is 0.57 of U's half-range
#     from the 20th step of an episode on: sigma / sqrt(1 - (1 - theta)^2) with theta 0.15, sigma 0.3, Delta 1; first
#     written 0.55, the continuous-time sigma / sqrt(2 theta)). Both give more transitions near the greedy policy's own states: nd750 by ending the decay at
#     episode 750 (250 episodes at factor 0.01), ns0.2 with two thirds of the noise throughout.
# nd750 seed 0 -0.1546 (TV 48.7): it fails (seed 1 would need more than -0.0934), seed 1 not run. ns0.2 seed 0
# -0.1267 (TV 43.0): its seed 1 runs (it passes if seed 1 gives more than -0.1213); its seed 2 runs beside it, before
# the result, and counts only if ns0.2 passes (rows deleted otherwise).
# ns0.2 seed 1 -0.1711 (TV 22.1): mean -0.1489, it fails. Its seed-2 run had ended; its rows were deleted
# as said above, unread, and it informs nothing.
# Amended after ns0.2's screen (seeds 0-1 informed it), before any run of it, under the same screen and choice rules
# (p18_gs2ma1_seed<N>.csv); seeds 0 and 1 run at once (two cores free, nothing else queued):
#   gs2ma1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:2 model_actions:1
#     the two nearest misses of the round, each on a different part of the return (inspect_run.py on seeds 0-1,
#     return_parts_round18.md): gs2's deployed copies pay the round's lowest control costs (0.092, 0.085; at a bound
#     on 20 % and 14 % of the steps) with terminal rewards -0.033, -0.040; ma1's seed 1 ends at -0.0026 from the top.
#     About 25 minutes a run: if it passes, seeds 2-4 and the held-out seeds run in a later session.
# [b] Corrected after the runs (2026-12-25, the session's review; no verdict depends on it): the paragraph first
# called the printed episode the deployed copy's, said it "is at a bound on 21 of its 50 steps" (the deployed copy's
# count, from inspect_run's row) and "within 0.3 of 0 for the first second" (missing the first step's -0.67). The
# printed episodes are the online networks' (benchmarks/results/improved/trajectory_round18.md says how they were made).
# [a] Corrected after a recomputation from the CSVs (2026-12-25, before any choice): the four figures marked [a] were
# first written -0.0565 (n5's seed 1 needed more than +0.1434, which no return reaches: every return is <= 0),
# -0.1101, -0.1340 and -0.1487 (commit messages 0558b30 and 9d60565 carry the last two). None changes a verdict. The figures, from the repository root:
#   python -c "import csv; f='benchmarks/results/improved/p18_{}_seed{}.csv'; last=lambda n,s: float([r for r in
#     csv.DictReader(open(f.format(n,s)))][-1]['greedy_return']); p=-0.1240105; [print(n, round(2*p-last(n,0),4),
#     round((last(n,0)+last(n,1))/2,4) if n not in ('n5','twin','hjb0.5','avg','nd750') else '-') for n in
#     ('n3','n5','ma1','twin','hjb0.5','hjb1.0','avg','gs2','ge2','nd750','ns0.2')]"
#   (each candidate: what its seed 1 needed, and its mean over seeds 0-1)
# gs2ma1 (both seeds at once, the same machine and form; about 27 minutes a run): seed 0 -0.1391 (TV 30.4), seed 1
# -0.1120 (TV 39.2; the preset's -0.1237; the second best pendulum run of the project, after the fifth preset's
# seed 1, -0.1043 in pact_tanh_seed1.csv): mean -0.1255 against
# -0.1240, it fails by 0.0015. **No candidate of round 18 passes the screen; the sixth preset stays.**
# Report over seeds 0-1:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round18.yml \
#       --seeds 0,1 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_round18/PENDULUM_ROUND18.md
# Records behind the docs' figures (added in the session's review):
# * Run times, from the workers' log (one core per run, seconds; gs2ma1's two seeds ran side by side): n3 590, 487;
#   n5 582; ma1 836, 716; twin 800; hjb0.5 438; hjb1.0 445, 510; avg 513; gs2 943, 879; ge2 542, 466; nd750 551;
#   ns0.2 559, 408; gs2ma1 1605, 1602. Descriptive only (the machine is shared; no claim rests on them).
# * "The best pendulum run of the project is -0.1043" (pact_tanh_seed1.csv) and gs2ma1's seed 1 the second best, from
#   the repository root:
#     python -c "import csv,glob; r=sorted((float(x['greedy_return']),f) for f in glob.glob('benchmarks/results/improved/*.csv')
#       for x in csv.DictReader(open(f)) if x.get('env')=='sb3_bnaf/Pendulum-v0' and x.get('episode')=='1000'); print(r[-3:])"
# * A keep_best_greedy run's evaluations never fall from episode 20 on, on this round's 19 per-seed CSVs (prints 19 []):
#     python -c "import csv,glob; fs=glob.glob('benchmarks/results/improved/p18_*_seed[0-9].csv'); print(len(fs), [f for f
#       in fs if (lambda r: any(b < a for a, b in zip(r, r[1:])))([float(x['greedy_return']) for x in csv.DictReader(open(f))
#       if x['episode'] != '0'])])"
preset:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "the sixth pendulum preset (hyperparams/improved/gb_bnaf.yml)"
n3:
  csv: p18_n3.csv
  settings: "the preset with n_steps: 3"
n5:
  csv: p18_n5.csv
  settings: "the preset with n_steps: 5"
ma1:
  csv: p18_ma1.csv
  settings: "the preset with model_actions: 1"
twin:
  csv: p18_twin.csv
  settings: "the preset with n_value_networks=2 (clipped double V)"
hjb0.5:
  csv: p18_hjb0.5.csv
  settings: "the preset with hjb_weight: 0.5"
hjb1.0:
  csv: p18_hjb1.0.csv
  settings: "the preset with hjb_weight: 1.0"
avg:
  csv: p18_avg.csv
  settings: "the preset with average_tau=0.001 (the policy acts with a Polyak average)"
gs2:
  csv: p18_gs2.csv
  settings: "the preset with gradient_steps: 2"
ge2:
  csv: p18_ge2.csv
  settings: "the preset with noise_greedy_every: 2"
nd750:
  csv: p18_nd750.csv
  settings: "the preset with noise_decay_episodes: 750"
ns0.2:
  csv: p18_ns0.2.csv
  settings: "the preset with noise_std: 0.2"
gs2ma1:
  csv: p18_gs2ma1.csv
  settings: "the preset with gradient_steps: 2 and model_actions: 1"
