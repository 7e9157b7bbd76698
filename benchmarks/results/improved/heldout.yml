# The held-out confirmation of issue #17: seeds 5-9, which no choice looked at, run once after the choice on
# seeds 0-4 (hyperparams/improved/bnaf.yml). Commands (one core each):
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --conf-file hyperparams/improved/bnaf.yml --torch-compile --csv benchmarks/results/improved/heldout_preset.csv \
#       --runs-dir benchmarks/runs/improved/heldout_preset
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --torch-compile --csv benchmarks/results/improved/heldout_paper.csv --runs-dir benchmarks/runs/improved/heldout_paper
#   python -m sb3_bnaf.benchmark --workers 1 --algos ddpg --envs sb3_bnaf/VanDerPol-v0 --seeds 5,6,7,8,9 \
#       --csv benchmarks/results/improved/heldout_ddpg.csv --runs-dir benchmarks/runs/improved/heldout_ddpg
# The Dubins car (chosen on seeds 0-4: hyperparams/improved/naf.yml), the same with
#   --algos naf --envs sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/improved/naf.yml   (heldout_dubins_preset)
#   --algos naf --envs sb3_bnaf/DubinsCar-v0                                           (heldout_dubins_paper)
#   --algos ddpg|td3|sac --envs sb3_bnaf/DubinsCar-v0 (no --torch-compile)             (heldout_dubins_<algo>)
# The second choice (benchmarks/results/improved/selection.yml: keep_best_greedy, chosen on seeds 0-4), the same
# seeds, run once after that choice; the presets are now these two (the first ones stay as the record):
#   --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --conf-file hyperparams/improved/bnaf.yml --torch-compile   (heldout_select_vdp)
#   --algos naf --envs sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/improved/naf.yml --torch-compile     (heldout_select_dubins)
#   --algos td3 --envs sb3_bnaf/VanDerPol-v0                                                               (heldout_td3)
#   --algos naf --envs sb3_bnaf/TargetProblem-v0 --conf-file hyperparams/improved/naf.yml --torch-compile (heldout_select_target)
# (they ran as --hyperparams noise_greedy_every:5 "policy_kwargs:'dict(net_arch=[256, 128], keep_best_greedy=True)'"
# on the authors' file and on the former naf.yml preset, which is the same entry).
# The third choice (benchmarks/results/improved/smoothness.yml: centre_smoothness 0.01 on top of the second preset),
# run once after it, one seed per core and CSV (heldout_csmooth_seed<N>.csv; heldout_csmooth.csv is their
# concatenation; seeds 5-6 started before seed 4 of the choice had finished, and were read after it):
#   --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds N --conf-file hyperparams/improved/bnaf.yml --torch-compile
#       --hyperparams centre_smoothness:0.01                                                          (heldout_csmooth)
# The peers on the other problems, the same commands as the Dubins car's (one core each; seeds 5-7 of SAC on Van der
# Pol and of DDPG on the target problem ran as one process per pair, the later seeds one process and CSV each,
# heldout_<pair>_seed<N>.csv, whose rows were then added to the pair's CSV or concatenated into it):
#   --algos sac --envs sb3_bnaf/VanDerPol-v0                                              (heldout_vdp_sac)
#   --algos ddpg|td3|sac --envs sb3_bnaf/TargetProblem-v0                                 (heldout_target_<algo>)
# A pair joins the report (--only) when all five of its seeds have ended.
# The pendulum's preset (chosen on seeds 0-4 by selection.yml's rule; hyperparams/improved/gb_bnaf.yml), run once
# after the choice, one seed per core and CSV (heldout_select_pendulum_seed<N>.csv, concatenated):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#       (no --torch-compile: GB-BNAF trains eager)                                    (heldout_select_pendulum)
#   --algos ddpg|td3|sac --envs sb3_bnaf/Pendulum-v0                                  (heldout_pendulum_<algo>)
# The fourth Van der Pol choice (vdp_model_actions.yml: model_actions 1 on the third preset) and the pendulum's
# second (pendulum_control_cost.yml: hjb_weight 0.1 on its preset), run once after their choices, one seed per
# core and CSV (heldout_vdp_ma1_seed<N>.csv, heldout_pendulum_hjb_seed<N>.csv, each pair's concatenated):
#   --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds N --conf-file hyperparams/improved/bnaf.yml --torch-compile
#       (they ran as --hyperparams model_actions:1 on the third preset's file, which is the same entry) (heldout_vdp_ma1)
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#       (they ran as --hyperparams hjb_weight:0.1 on the first preset's file, the same entry) (heldout_pendulum_hjb)
# They are the presets now (`preset: true`); the earlier choices stay as the record.
# The target problem's second choice (target_model_actions.yml: model_actions 1 on its preset), run once after the
# choice (2026-12-21 ninth session), one seed per core and CSV (heldout_target_ma1_seed<N>.csv, concatenated):
#   --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --conf-file hyperparams/improved/naf.yml --torch-compile
#       (they ran as --hyperparams model_actions:1 on the first preset's file, the same entry) (heldout_target_ma1)
# It is the target problem's preset now (`preset: true`); select_target stays as the record.
# The pendulum's third choice (pendulum_interior.yml: centre_smoothness 1e-4 with create_graph on its preset), run
# once after the choice (2026-12-21 ninth session), one seed per core and CSV (heldout_pendulum_csm_seed<N>.csv,
# concatenated):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#       (they ran as --hyperparams centre_smoothness:0.0001 "policy_kwargs:dict(net_arch=[256,128],
#       keep_best_greedy=True,create_graph=True)" on the second preset's file, the same entry) (heldout_pendulum_csm)
# It was the pendulum's preset then; pendulum_hjb stays as the record.
# The pendulum's fourth choice (pendulum_csm1e-3.yml: centre_smoothness 1e-3 on its preset, chosen by that file's
# rule on the chattering target), run once after the choice (2026-12-22 twelfth session), one seed per core and CSV
# (heldout_pendulum_csm1e-3_seed<N>.csv, concatenated):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#                                                                                     (heldout_pendulum_csm1e-3)
# It was the pendulum's preset then; pendulum_csm stays as the record.
# The pendulum's fifth choice (pendulum_activation.yml: Tanh layers on its preset), run once after the choice
# (2026-12-22 thirteenth session), one seed per core and CSV (heldout_pendulum_act_seed<N>.csv, concatenated):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#                                                                                     (heldout_pendulum_act)
# Result: -0.1667, -0.1303, -0.1504, -0.1574, -0.1364 (median -0.1504, gap 0.118; TV median 44.0, 3.70 x the optimal).
# It was the pendulum's preset then; pendulum_act stays as the record.
# The pendulum's sixth choice (pendulum_round16.yml: hjb_weight 0.3 and centre_penalty 1e-4 from the run's middle,
# centre_penalty_start 0.5, on the fifth preset), run once after the choice (2026-12-23 sixteenth session, the 2-core
# AMD EPYC VM, family 25 model 1, Zen 3, AVX2), one seed per core and CSV (heldout_pendulum_p16_seed<N>.csv,
# concatenated; they ran as --hyperparams hjb_weight:0.3 centre_penalty:0.0001 centre_penalty_start:0.5 on the fifth
# preset's file, the same entry):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#       (since the seventh choice the file needs --hyperparams gradient_steps:1 for it) (heldout_pendulum_p16)
# Result: -0.1786, -0.8157, -0.1360, -0.1374, -0.1375 (median -0.1375, gap 0.105; IQM -0.1512; TV median 27.6, 2.32 x
# the optimal). It was the pendulum's preset then; pendulum_act stays as the record.
# The target problem's third choice (target_n_steps.yml: n_steps 3 on its second preset), run once after the choice
# (2026-12-23, the same Zen 3 VM), one seed per core and CSV (heldout_target_n3_seed<N>.csv, concatenated; the runs
# ran as --hyperparams n_steps:3 on the second preset's file, the same entry):
#   --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --torch-compile --conf-file hyperparams/improved/naf.yml
#                                                                                     (heldout_target_n3)
# Result: -0.0714, -2.2791, -1.3486, -0.6192, -1.1016 (median -1.1016, gap 1.100; IQM -1.023; TV median 15.5). It was
# the target problem's preset then; target_ma1 and target_n3 stay as the record.
# The target problem's fourth choice (target_round17.yml: n_steps 5 on its third preset), run once after the choice
# (2026-12-24 seventeenth session, the 2-core AMD EPYC VM, family 26 model 2, Zen 5), one seed per core and CSV
# (heldout_target_t17_seed<N>.csv, concatenated; they ran as --hyperparams n_steps:5 on the file, the same entry):
#   --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --torch-compile --conf-file hyperparams/improved/naf.yml
#                                                                                     (heldout_target_t17)
# Result: -2.0289, -0.2439, -0.0258, -0.4396, -0.2025 (median -0.2439; IQM -0.295; TV median 17.7, 3.76 x the optimal). It is the target problem's preset now (`preset: true`).
# The pendulum's seventh choice (pendulum_round19.yml: gradient_steps 2 on the sixth preset), run once after the
# choice (2026-12-25 nineteenth session, the 2-core AMD EPYC VM, family 26 model 2, Zen 5), one seed per core and CSV
# (heldout_pendulum_p19_gs2_seed<N>.csv, concatenated; they ran as --hyperparams gradient_steps:2 on the sixth
# preset's file, the same entry):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#                                                                                     (heldout_pendulum_p19_gs2)
# Result: -0.1559, -0.1514, -0.1432, -0.1407, -0.1586 (median -0.1514, gap 0.119; IQM -0.1502; TV median 30.6, 2.57 x
# the optimal). Its median is 0.014 below the sixth's (-0.1375), its IQM 0.001 above (-0.1512: no stuck seed, the
# sixth's seed 6 -0.8157). It was the pendulum's preset until the eighth choice (below), as its rule said; pendulum_p16 stays as
# the record.
# The pendulum's eighth choice (pendulum_round21.yml: model_selection_every 10 on the seventh preset), run once after
# the choice (2026-12-25 twentieth session, the same VM and form), one seed per core and CSV
# (heldout_pendulum_p21_ms10_seed<N>.csv, concatenated; they ran as --hyperparams model_selection_every:10 on the
# seventh preset's file, the same entry):
#   --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N --conf-file hyperparams/improved/gb_bnaf.yml
#                                                                                     (heldout_pendulum_p21_ms10)
# Run times (seeds 5-9, two at a time): 1096, 965, 877, 857, 952 s.
# Result: -0.1295, -0.1279, -0.1248, -0.1109, -0.1237 (median -0.1248, gap 0.093: the target 0.10 met; IQM -0.1255;
# TV median 26.7, 2.24 x the optimal). Each seed's training episodes are the seventh's on the same seed (the Monitor
# files' returns and lengths identical), so the gain is the selection alone: per seed +0.0264, +0.0235, +0.0184, +0.0298, +0.0348. It is
# the pendulum's preset now (`preset: true`), as its rule says; pendulum_p19 stays as the record (its command above
# now needs model_selection_every:0 beside it, and pendulum_p16's gradient_steps:1 model_selection_every:0).
# Report (`preset: true` marks the experiments chosen before these seeds ran: the comparison with the
# baselines is theirs, not the best median on the held-out seeds):
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/heldout.yml --seeds 5,6,7,8,9 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0,ddpg:sb3_bnaf/VanDerPol-v0,td3:sb3_bnaf/VanDerPol-v0,sac:sb3_bnaf/VanDerPol-v0,naf:sb3_bnaf/DubinsCar-v0,ddpg:sb3_bnaf/DubinsCar-v0,td3:sb3_bnaf/DubinsCar-v0,sac:sb3_bnaf/DubinsCar-v0,naf:sb3_bnaf/TargetProblem-v0,ddpg:sb3_bnaf/TargetProblem-v0,td3:sb3_bnaf/TargetProblem-v0,sac:sb3_bnaf/TargetProblem-v0,gb_bnaf:sb3_bnaf/Pendulum-v0,ddpg:sb3_bnaf/Pendulum-v0,td3:sb3_bnaf/Pendulum-v0,sac:sb3_bnaf/Pendulum-v0 \
#       --out docs/benchmark/improved/HELDOUT.md
preset:
  csv: heldout_preset.csv
  settings: "the first Van der Pol preset (centre_penalty: 0.01)"
paper:
  csv: heldout_paper.csv
  settings: "the authors' BNAF (hyperparams/bnaf.yml); seeds 5-9, run after the choice"
ddpg:
  csv: heldout_ddpg.csv
  settings: "the Zoo's DDPG, the authors' settings (hyperparams/ddpg.yml); seeds 5-9"
dubins_preset:
  csv: heldout_dubins_preset.csv
  settings: "the first Dubins preset (noise_greedy_every: 5)"
dubins_paper:
  csv: heldout_dubins_paper.csv
  settings: "the authors' NAF (hyperparams/naf.yml)"
dubins_ddpg:
  csv: heldout_dubins_ddpg.csv
  settings: "the Zoo's DDPG (hyperparams/ddpg.yml)"
dubins_td3:
  csv: heldout_dubins_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
dubins_sac:
  csv: heldout_dubins_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
select_vdp:
  csv: heldout_select_vdp.csv
  settings: "the second Van der Pol preset (noise_greedy_every: 5, keep_best_greedy=True)"
csmooth_vdp:
  csv: heldout_csmooth.csv
  settings: "the third Van der Pol preset (noise_greedy_every: 5, keep_best_greedy=True, centre_smoothness: 0.01)"
select_dubins:
  csv: heldout_select_dubins.csv
  settings: "hyperparams/improved/naf.yml (noise_greedy_every: 5, keep_best_greedy=True)"
  preset: true
td3:
  csv: heldout_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
select_target:
  csv: heldout_select_target.csv
  settings: "the target problem's first preset (noise_greedy_every: 5, keep_best_greedy=True)"
vdp_sac:
  csv: heldout_vdp_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
target_td3:
  csv: heldout_target_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
target_ddpg:
  csv: heldout_target_ddpg.csv
  settings: "the Zoo's DDPG (hyperparams/ddpg.yml)"
target_sac:
  csv: heldout_target_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
select_pendulum:
  csv: heldout_select_pendulum.csv
  settings: "the first pendulum preset (noise_greedy_every: 5, keep_best_greedy=True)"
pendulum_ddpg:
  csv: heldout_pendulum_ddpg.csv
  settings: "the Zoo's DDPG (hyperparams/ddpg.yml)"
pendulum_td3:
  csv: heldout_pendulum_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
pendulum_sac:
  csv: heldout_pendulum_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
vdp_ma1:
  csv: heldout_vdp_ma1.csv
  settings: "hyperparams/improved/bnaf.yml (noise_greedy_every: 5, keep_best_greedy=True, centre_smoothness: 0.01, model_actions: 1)"
  preset: true
pendulum_hjb:
  csv: heldout_pendulum_hjb.csv
  settings: "the second pendulum preset (noise_greedy_every: 5, keep_best_greedy=True, hjb_weight: 0.1)"
target_ma1:
  csv: heldout_target_ma1.csv
  settings: "the target problem's second preset (noise_greedy_every: 5, keep_best_greedy=True, model_actions: 1)"
pendulum_csm:
  csv: heldout_pendulum_csm.csv
  settings: "the third pendulum preset (noise_greedy_every: 5, keep_best_greedy=True, hjb_weight: 0.1, create_graph=True, centre_smoothness: 0.0001)"
pendulum_csm1e-3:
  csv: heldout_pendulum_csm1e-3.csv
  settings: "the fourth pendulum preset (noise_greedy_every: 5, keep_best_greedy=True, hjb_weight: 0.1, create_graph=True, centre_smoothness: 0.001)"
pendulum_act:
  csv: heldout_pendulum_act.csv
  settings: "the fifth pendulum preset (the fourth with activation_fn=nn.Tanh)"
pendulum_p16:
  csv: heldout_pendulum_p16.csv
  settings: "the sixth pendulum preset (the fifth with hjb_weight: 0.3, centre_penalty: 1e-4 from the run's middle)"
pendulum_p19:
  csv: heldout_pendulum_p19_gs2.csv
  settings: "the seventh pendulum preset (the sixth with gradient_steps: 2)"
pendulum_p21:
  csv: heldout_pendulum_p21_ms10.csv
  settings: "hyperparams/improved/gb_bnaf.yml (the seventh preset with model_selection_every: 10)"
  preset: true
target_n3:
  csv: heldout_target_n3.csv
  settings: "the target problem's third preset (noise_greedy_every: 5, keep_best_greedy=True, model_actions: 1, n_steps: 3)"
target_t17:
  csv: heldout_target_t17.csv
  settings: "hyperparams/improved/naf.yml (noise_greedy_every: 5, keep_best_greedy=True, model_actions: 1, n_steps: 5)"
  preset: true
