# The peers on seeds 0-4 (issue #17, deliverable 3: TD3 and SAC on seeds 0-4 as well as 5-9). Seeds 0-4 are the
# choice's seeds, so these runs are a record beside the presets' choices, not a confirmation: no choice read them.
# Run so far (2026-12-21 ninth session, the 2-core AMD EPYC VM, one core per run): TD3 on the pendulum and on the
# Dubins car, one process and CSV per seed (seeds04_<problem>_td3_seed<N>.csv, concatenated per problem):
#   python -m sb3_bnaf.benchmark --workers 1 --algos td3 --envs sb3_bnaf/Pendulum-v0 --seeds N \
#       --csv benchmarks/results/improved/seeds04_pendulum_td3_seedN.csv --runs-dir benchmarks/runs/improved/seeds04_pendulum_td3_seedN
# Result (episode 1000): TD3 -1.459, -1.493, -1.096, -1.272, -2.814, median -1.459 (DDPG, RESULTS.md's runs: median
# -0.183; the pendulum preset on its choice's seeds: -0.185). P(the preset beats TD3) 1.00, DDPG 0.44.
# The Dubins car: TD3 -0.813, -1.055, -0.431, -1.006, -0.574, median -0.813 (DDPG, RESULTS.md's runs: median -0.564;
# the Dubins preset on its choice's seeds: -0.243). P(the preset beats TD3) 1.00, DDPG 0.92.
# Run 2026-12-22 (tenth session, the same machine and command form, seeds04_<problem>_<algo>_seed<N>.csv): TD3 on
# Van der Pol and the target problem, SAC on the pendulum and the Dubins car (about 65, 60, 55 and 70 core-minutes).
# Results (episode 1000): TD3 on Van der Pol -0.159, -0.337, -0.087, -0.251, -0.382, median -0.251 (the Van der Pol
# preset on its choice's seeds, vma_csm_ma1.csv: median -0.057; P(the preset beats TD3) 0.72); TD3 on the target
# problem -2.368, -2.092, -1.836, -5.364, -5.027, median -2.368 (the preset, tma_ma1.csv: median -1.024; P 0.84).
# SAC on the pendulum -1.404, -0.648, -2.623, -0.139, -1.086, median -1.086 (the preset: median -0.185; P 0.80).
# SAC on the Dubins car -1.033, -0.293, -1.271, -0.411, -0.383, median -0.411 (the preset: median -0.243; P 1.00).
# Run 2026-12-22 (eleventh session, the 2-core AMD EPYC (Zen 3) VM, the same command form, one core per run, about 20
# minutes a run): SAC on Van der Pol -0.052, -0.190, -0.173, -0.158, -0.144, median -0.158 (the preset: median -0.057;
# P(the preset beats SAC) 0.64); SAC on the target problem -3.348, -6.724, -3.717, -3.566, -1.219, median -3.566 (the
# preset: median -1.024; P 0.92). With these every peer has run on seeds 0-4 on all four problems.
# Since the pendulum's fourth choice (2026-12-22 twelfth session, pendulum_csm1e-3.yml) the pendulum's preset here is
# pcs_csm1e-3.csv (seeds 0-4); the third preset's CSV stays as the record. Since the fifth (2026-12-22 thirteenth
# session, pendulum_activation.yml) it is pact_tanh.csv; the fourth's stays as the record. Since the sixth (2026-12-23
# sixteenth session, pendulum_round16.yml) it is p16_hjb0.3_cp1e-4_start0.5.csv, and the target problem's since its
# third (target_n_steps.yml) tns_n3.csv; the fifth's and the second's stay as the record. Since 2026-12-25 (nineteenth
# session) the pendulum's is the seventh's, p19_gs2.csv (pendulum_round19.yml), and the target problem's the fourth's,
# t17_n5.csv (target_round17.yml; chosen 2026-12-24, added here in the nineteenth session); the sixth's and the
# third's stay as the record. Since the pendulum's eighth choice (2026-12-25 twentieth session, pendulum_round21.yml)
# it is p21_ms10.csv; the seventh's stays as the record.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/peers_seeds0-4.yml --seeds 0,1,2,3,4 \
#       --only gb_bnaf:sb3_bnaf/Pendulum-v0,ddpg:sb3_bnaf/Pendulum-v0,td3:sb3_bnaf/Pendulum-v0,sac:sb3_bnaf/Pendulum-v0,naf:sb3_bnaf/DubinsCar-v0,ddpg:sb3_bnaf/DubinsCar-v0,td3:sb3_bnaf/DubinsCar-v0,sac:sb3_bnaf/DubinsCar-v0,bnaf:sb3_bnaf/VanDerPol-v0,ddpg:sb3_bnaf/VanDerPol-v0,td3:sb3_bnaf/VanDerPol-v0,sac:sb3_bnaf/VanDerPol-v0,naf:sb3_bnaf/TargetProblem-v0,ddpg:sb3_bnaf/TargetProblem-v0,td3:sb3_bnaf/TargetProblem-v0,sac:sb3_bnaf/TargetProblem-v0 \
#       --out docs/benchmark/improved/peers_seeds0-4/PEERS_SEEDS0-4.md
pendulum_csm:
  csv: pi_gb_csm1e-4.csv
  settings: "the third pendulum preset, centre_smoothness 1e-4 (its choice's seeds)"
pendulum_csm1e-3:
  csv: pcs_csm1e-3.csv
  settings: "the fourth pendulum preset, centre_smoothness 1e-3 (its choice's seeds)"
pendulum_act:
  csv: pact_tanh.csv
  settings: "the fifth pendulum preset, Tanh layers (its choice's seeds)"
pendulum_p16:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "the sixth pendulum preset, the centre penalty from the run's middle (its choice's seeds)"
pendulum_p19:
  csv: p19_gs2.csv
  settings: "the seventh pendulum preset, two updates per step (its choice's seeds)"
pendulum_p21:
  csv: p21_ms10.csv
  settings: "the pendulum preset, hyperparams/improved/gb_bnaf.yml (the eighth, the model's selection every 10 steps; its choice's seeds)"
  preset: true
paper:
  csv: ../paper.csv
  settings: "the paper's benchmark (RESULTS.md): the Zoo's DDPG, the authors' settings (hyperparams/ddpg.yml)"
pendulum_td3:
  csv: seeds04_pendulum_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
select_dubins:
  csv: select_dubins.csv
  settings: "the Dubins car preset, hyperparams/improved/naf.yml (its choice's seeds)"
  preset: true
dubins_td3:
  csv: seeds04_dubins_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
vdp_preset:
  csv: vma_csm_ma1.csv
  settings: "the Van der Pol preset, hyperparams/improved/bnaf.yml (its choice's seeds)"
  preset: true
vdp_td3:
  csv: seeds04_vdp_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
target_preset:
  csv: tma_ma1.csv
  settings: "the target problem's second preset, model_actions 1 (its choice's seeds)"
target_n3:
  csv: tns_n3.csv
  settings: "the target problem's third preset, n_steps 3 (its choice's seeds)"
target_n5:
  csv: t17_n5.csv
  settings: "the target problem's preset, hyperparams/improved/naf.yml (the fourth, n_steps 5; its choice's seeds)"
  preset: true
target_td3:
  csv: seeds04_target_td3.csv
  settings: "SB3's TD3, DDPG's settings and noise (hyperparams/td3.yml)"
pendulum_sac:
  csv: seeds04_pendulum_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
dubins_sac:
  csv: seeds04_dubins_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
vdp_sac:
  csv: seeds04_vdp_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
target_sac:
  csv: seeds04_target_sac.csv
  settings: "SB3's SAC, its own entropy tuning (hyperparams/sac.yml)"
