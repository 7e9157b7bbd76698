# The pendulum, seventeenth session (issue #17, 2026-12-24): two candidates on top of the sixth preset (GB-BNAF:
# keep_best_greedy, noise_greedy_every 5, hjb_weight 0.3, centre_smoothness 1e-3 with create_graph, Tanh layers,
# centre_penalty 1e-4 from the run's middle; hyperparams/improved/gb_bnaf.yml), whose held-out gap is 0.105 (target
# 0.10: missed by 0.005) and TV 2.32 x the optimal (target 3: met).
# What motivates them (seeds 0-4 only, pendulum_round16.yml and return_parts_round16.md):
#   hjb0.1: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.1
#     round 16's pre-registered second candidate (the penalty from the middle on the fifth preset's hjb_weight 0.1),
#     never run: seed 2 of the sixth preset is stuck at -1.2370 from episode 120, before the penalty starts, under
#     hjb_weight 0.3 (the fifth preset, at 0.1, had -0.2412 there at episode 500).
#   cp1e-3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:0.001
#     the deployed copies of seeds 0, 1, 3, 4 pay 0.087-0.152 for control (the optimal 0.032) and sit at a bound on
#     18-42 % of the steps; the gap is the control cost. The penalty at 1e-3 from the start kept seed 1 from swinging
#     up (the fourteenth session); from the middle the swing-up is learned first, and a tenfold weight pulls the centre
#     into U harder.
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (p17_<name>_seed<N>.csv; p17_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.1 \
#       --csv benchmarks/results/improved/p17_hjb0.1_seed0.csv --runs-dir benchmarks/runs/improved/p17_hjb0.1_seed0
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512). Checked before the rule (2026-12-24): the
# sixth preset's seed 0 run here, natively and with ATEN_CPU_CAPABILITY=avx2, gave the Zen 3 run's evaluations to
# the printed digits through episode 220 (then stopped), so the presets' numbers below, from Zen 3, are comparable.
# The rule, written and committed before any of the runs started. The sixth preset (p16_hjb0.3_cp1e-4_start0.5.csv)
# on seeds 0-1: -0.1244, -0.1237 (mean -0.1240), TV 17.2, 45.4; on seeds 0-4 IQM -0.1390, median TV 27.2. The
# chattering target is TV <= 35.8 (3 x the optimal 11.92).
# * Screen: a candidate passes if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1 is
#   above -0.1240. If both pass, only the one with the higher mean goes on to seeds 2-4 (the session's compute).
# * Choice (seeds 0-4): it becomes the pendulum's preset if its IQM over seeds 0-4 is above -0.1390 with a median TV
#   <= 35.8. Then seeds 5-9, once (heldout_pendulum_p17_seed<N>.csv).
# Screen result (2026-12-24, the Zen 5 VM, one core per run, about 8-9 minutes a run; episode 1000, the deployed
# copy): hjb0.1 seed 0 -0.1561 (TV 21.8), seed 1 -0.1464 (TV 47.2), mean -0.1513; cp1e-3 seed 0 -0.1386 (TV 47.6:
# the kept copy of episode 380, from before the penalty starts, the same as round 15's hjb0.3 seed 0; no quiet
# episode after the start was better), seed 1 -0.1856 (TV 34.3), mean -0.1621. Against the preset's -0.1240 both
# fail the screen.
# Amended after these four runs (they informed it; seeds 0-1 only), before any run of the next two candidates, under
# the same screen and choice rules (p17_<name>_seed<N>.csv):
#   start0.3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty_start:0.3
#     the sixth preset's kept copies improve late after the penalty starts (seed 0 at episode 820, seed 1 at 920,
#     seed 4 from 540 on); starting it at episode 300 gives the penalty 700 episodes instead of 500. The seeds' first
#     passing -0.5 (the fifth preset: episodes 160, 100, 380, 720, 80; the sixth's seed 3 at 60-140) says most runs
#     have swung up by then.
#   cp3e-4: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:0.0003
#     between the preset's 1e-4, whose kept copies improve after the start, and 1e-3, whose do not (above).
# start0.3 seed 0 (the same machine and form): -0.1917 (TV 23.8; the preset's -0.1244). Its mean over seeds 0-1 is
# above -0.1240 only if seed 1 gives more than -0.0563, above every pendulum run of the project (the best -0.1043),
# so its seed-1 run was stopped at once (no row kept) and the core given to cp3e-4: it fails.
# cp3e-4 seed 0: -0.1386 (TV 47.6), the same kept copy as cp1e-3's (episode 380): no quiet episode after the start
# beat it. At 3e-4 and 1e-3 seed 0 no longer improves after the penalty starts; at 1e-4 it did (to -0.1244).
# Amended while cp3e-4 seed 1 ran (seeds 0-1 informed it), before any run of these two, under the same screen and
# choice rules (p17_<name>_seed<N>.csv): two of the training settings that no pendulum choice has screened yet.
#   batch256: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams batch_size:256
#     the paper's own batch (section 5.4; the authors' runs 128): GB-BNAF's greedy action is clip(150 dV/dx2), and a
#     gradient of V estimated on twice the transitions per update is less noisy.
#   lrlin: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams learning_rate:lin_1e-3
#     the Zoo's linear decay to 0 (OPTIONS.md: not screened on the pendulum): the kept copies improve late (episodes
#     800-920), where the updates are then smaller and the quiet episodes' copies closer to each other.
# Seed 0 of both (the same machine and form): batch256 -0.1224 (TV 44.2; the preset's -0.1244, TV 17.2; about 13
# minutes a run), lrlin -0.1309 (TV 45.4). Seeds 1 run next: batch256 passes if its seed 1 gives more than -0.1256,
# lrlin if more than -0.1171.
# Amended before either seed-1 run ended (for the session's compute; round 16 had the same clause): if seeds 0-3 of
# the candidate that goes on already decide the choice whatever seed 4 gives, seeds 5-9 may be queued while seed 4
# runs.
# Seeds 1 (the same machine and form): batch256 -0.1470 (TV 29.6), mean -0.1347; lrlin -0.1733 (TV 33.0), mean
# -0.1521. Against -0.1240 both fail the screen (batch256's seed-2 run, started at once to save time in case it
# passed, was stopped and its rows deleted). **No pendulum candidate of round 17 passes the screen; the sixth preset stays.**
# Every candidate's seeds 0-1 lie in -0.122 to -0.192; the preset's -0.1244 and -0.1237 are its two best seeds of
# five (seeds 2-4: -1.1575, -0.1604, -0.1323), so a screen against them is a high bar.
# A check of this machine (2026-12-24, after the screen): the sixth preset's seed 0, run here to the end
# (repro_p16_seed0.csv), against the Zen 3 run's -0.1244: see the last lines of this file.
# The check's result (from benchmarks/results/improved/: diff <(cut -d, -f4- repro_p16_seed0.csv) \
#   <(cut -d, -f4- p16_hjb0.3_cp1e-4_start0.5_seed0.csv) prints nothing): all 51 evaluations of repro_p16_seed0.csv (episodes 0-1000, return and TV to the printed six
# decimals) are those of p16_hjb0.3_cp1e-4_start0.5_seed0.csv (Zen 3), final -0.124357 (TV 17.18): this machine
# gives the Zen 3 runs, so the comparison with the preset's rows is like for like.
preset:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "the sixth pendulum preset (hyperparams/improved/gb_bnaf.yml)"
hjb0.1:
  csv: p17_hjb0.1.csv
  settings: "the preset with hjb_weight: 0.1 (the penalty from the middle on the fifth preset)"
cp1e-3:
  csv: p17_cp1e-3.csv
  settings: "the preset with centre_penalty: 1e-3 (from the run's middle)"
start0.3:
  csv: p17_start0.3.csv
  settings: "the preset with centre_penalty_start: 0.3"
cp3e-4:
  csv: p17_cp3e-4.csv
  settings: "the preset with centre_penalty: 3e-4 (from the run's middle)"
batch256:
  csv: p17_batch256.csv
  settings: "the preset with batch_size: 256"
lrlin:
  csv: p17_lrlin.csv
  settings: "the preset with learning_rate: lin_1e-3"
