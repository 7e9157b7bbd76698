# The pendulum, nineteenth session (issue #17, 2026-12-25), round 20: more updates per environment step on the
# seventh preset (the sixth with gradient_steps 2, chosen in round 19 on seeds 0-4: pendulum_round19.yml;
# hyperparams/improved/gb_bnaf.yml). Written and committed while the seventh preset's held-out seeds 7-8 ran
# (seeds 5-6 had ended; they inform nothing here: held-out seeds never inform a choice), before any run of these.
# What motivates them (seeds 0-4 only): one update per step -> two moved the IQM over seeds 0-4 from -0.1390 to
# -0.1321 and the median from -0.1323 to -0.1254 (round 19), mostly on the seeds where the sixth preset was worst
# (seed 2 -1.1575 -> -0.1469, seed 3 -0.1604 -> -0.1501); its deployed copies pay the least for control of round 18
# (0.092, 0.085 on seeds 0-1). The budget is fixed at 1000 episodes, and the kept copies improve late.
#   gs3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:3
#   gs4: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams gradient_steps:4
#     (replay ratio 4 has run once, on the authors' BNAF on Van der Pol, seed 1 -0.473: OPTIONS.md; never on the
#     pendulum.) About 1.5 and 2 times a gs2 run's time (gs2: 11-16 minutes a run here).
# The rule (rounds 18-19's, on the seventh preset): p20_<name>_seed<N>.csv, one core and one CSV per seed.
# * Screen: the mean final greedy return (episode 1000, the deployed copy) over seeds 0-1 above the seventh preset's
#   -0.124701 (-0.125417, -0.123985; p18_gs2_seed0/1.csv), or within 0.002 of it (round 19's extension: such a
#   candidate goes on to seeds 2-4 too). Seed 0 first; seed 1 only if seed 0 is above -0.149402 (else seed 1 would
#   need more than -0.1000, better than any pendulum run of the project, the best -0.1043). If both pass, the one
#   with the higher mean goes on first; the other only if the first fails the choice.
# * Choice (seeds 0-4): IQM (scipy trim_mean 0.25) above the seventh preset's -0.132101 (p19_gs2.csv) with a median TV
#   <= 35.8 (3 x the optimal 11.92). Then seeds 5-9 once (heldout_pendulum_p20_<name>_seed<N>.csv).
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512), one core per run.
# gs4 seed 0 (1501 s): -0.2143 (TV 25.8; the preset's -0.1254): below -0.149402, it fails; seed 1 not run.
# Amended at 07:02, while gs3's seed 0 was at episode 640 (no result of its at episode 1000 seen), before any run of
# this one, under the same rules (p20_<name>_seed<N>.csv):
#   tau0.005: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams tau:0.005
#     the target network is updated after every gradient step (naf.py, _gradient_steps), so gradient_steps 2 also
#     halved its time constant in environment steps (tau 0.01: 100 updates, 50 steps, one episode). tau 0.005 gives
#     it back the sixth preset's 100 steps, with the two updates per step kept. Never screened on the pendulum.
# [a] Corrected at 07:08 (the session's review), before any seed-1 decision: the rule's "else seed 1 would need more
# than -0.1000" ignores its own 0.002 extension: with seed 0 at -0.149402 a pass needs a mean above -0.126701, so
# seed 1 would need more than -0.1040 (the best pendulum run of the project -0.1043). The seed-0 gate -0.149402 stays.
# Note: tau0.005's seed 0 was first started at 07:01 from a worktree whose gb_bnaf.yml still had gradient_steps 1 (the
# sixth preset, not the seventh); it was stopped within seconds, its files deleted, and restarted at 07:01 from main.
# gs3 seed 0 (1214 s): -0.1269 (TV 50.7): above -0.149402, its seed 1 runs (it passes the screen if seed 1 gives
# more than -0.1225, or goes on to seeds 2-4 if more than -0.1265 [the 0.002 extension]). tau0.005 seed 0 (701 s):
# -0.1519 (TV 26.6): below -0.149402, it fails; seed 1 not run.
# Amended at 07:23, while gs3's seed 1 was at episode 940 (-0.1633 there), before any run of this one:
#   gs2ma1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams model_actions:1
#     the seventh preset with model_actions 1 is round 18's gs2ma1 (the sixth with gradient_steps 2 and model_actions
#     1: the same settings, the same machine and form), whose seeds 0-1 are -0.1391, -0.1120 (mean -0.125544,
#     p18_gs2ma1_seed0/1.csv): 0.00084 below the seventh preset's -0.124701, inside this rule's 0.002, so by the rule it
#     goes on to seeds 2-4 (p20_gs2ma1_seed<N>.csv; about 27 minutes a run). Choice as above (IQM over seeds 0-4 above
#     -0.132101, median TV <= 35.8). Its held-out seeds, if it is chosen, are for a later session.
# gs3 seed 1 (973 s): -0.1633 (TV 33.6): mean -0.145135 against -0.124701 (and -0.126701 with the 0.002): it fails.
# gs2ma1 seeds 2 and 3 (side by side, 1003 s and 992 s): -0.1387 (TV 39.1), -0.1412 (TV 38.2). With seeds 0-1 its
# IQM over seeds 0-4 is above -0.132101 if and only if seed 4 gives more than -0.11851 (the seventh's seed 4 -0.1162,
# the sixth's -0.1323), and its median TV is <= 35.8 only if seed 4's TV is. Seed 4 runs (from 07:39).
# Amended at 07:43, while gs2ma1's seed 4 was at episode 160 (no result of it seen), before any run of this one, under
# the same rules (p20_<name>_seed<N>.csv), on the free core:
#   lr5e-4: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams learning_rate:0.0005
#     two updates per step at half the rate: about the sixth preset's parameter movement per environment step, made of
#     two smaller steps on two batches (less SGD noise per step). GB-BNAF's greedy action is clip(150 dV/dx2), so noise
#     in dV/dx2 is noise in u, which the quadratic control cost pays for; the deployed copies pay 3-4 times the optimal
#     control cost. No pendulum preset has run at another constant rate.
# lr5e-4 seed 0 (762 s): -0.1144 (TV 40.7; the seventh's -0.1254): above -0.149402, its seed 1 runs (queued at 07:53,
# at episode 860 of seed 0, when -0.1144 there already bounded the final return from below); it passes the screen if
# seed 1 gives more than -0.1350, and goes on to seeds 2-4 if more than -0.1390 (the 0.002 extension).
# gs2ma1 seed 4 (1206 s): -0.1192 (TV 51.3). Over seeds 0-4 (p20_gs2ma1.csv): -0.1391, -0.1120, -0.1387, -0.1412,
# -0.1192: IQM -0.132318 against -0.132101, median TV 39.1 against 35.8: it fails both (the IQM by 0.0002).
# lr5e-4 seed 1 at episode 380 (08:00): -0.1176, which bounds its final return from below, so the mean over seeds 0-1
# is at least -0.1160, above -0.124701: lr5e-4 passes the screen. Seeds 2-4 start at once (08:00; seeds 2-4 and the
# choice are as the rule says; if chosen, seeds 5-9 are for the next session).
# lr5e-4 seed 1 (778 s): -0.1014 (TV 39.0; the seventh's -0.1240), the best pendulum run of the project (before it
# -0.1043, pact_tanh_seed1.csv; the command of pendulum_round18.yml's records finds it): mean over seeds 0-1 -0.1079
# against -0.1247. For the choice its median TV must be <= 35.8, and seeds 0-1 have 40.7 and 39.0: seeds 2-4 all
# need a TV <= 35.8.
# lr5e-4 seeds 2-4 (706 s, 720 s, 722 s): -0.1350 (TV 27.6), -0.1527 (TV 40.6), -0.1826 (TV 23.6). Over seeds 0-4
# (p20_lr5e-4.csv): IQM -0.134024 against -0.132101, median -0.1350 (the seventh's -0.1254), median TV 39.0 against
# 35.8: it fails the choice on both. **No candidate of round 20 is chosen; the seventh preset stays.** Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round20.yml \
#       --seeds 0,1,2,3,4 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_round20/PENDULUM_ROUND20.md
preset:
  csv: p19_gs2.csv
  settings: "the seventh pendulum preset (the sixth with gradient_steps: 2; hyperparams/improved/gb_bnaf.yml)"
gs3:
  csv: p20_gs3.csv
  settings: "the seventh preset with gradient_steps: 3"
gs4:
  csv: p20_gs4.csv
  settings: "the seventh preset with gradient_steps: 4"
tau0.005:
  csv: p20_tau0.005.csv
  settings: "the seventh preset with tau: 0.005"
gs2ma1:
  csv: p20_gs2ma1.csv
  settings: "the seventh preset with model_actions: 1 (seeds 0-1 from round 18's gs2ma1)"
lr5e-4:
  csv: p20_lr5e-4.csv
  settings: "the seventh preset with learning_rate: 5e-4"
