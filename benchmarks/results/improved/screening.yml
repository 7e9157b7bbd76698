# The screening of the options beyond the paper (issue #17): 2 seeds (0, 1), 1000 episodes, one option
# on top of the authors' settings (hyperparams/<algo>.yml) each, written by the command in `settings`'s
# experiment (python -m sb3_bnaf.benchmark ... --hyperparams ... --csv <this csv>). Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/screening.yml --seeds 0,1 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0,gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/SCREENING.md
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/<algo>.yml)"
nstep5:
  csv: screen_nstep5.csv
  settings: "n_steps: 5"
twin:
  csv: screen_twin.csv
  settings: "policy_kwargs n_value_networks=2 (clipped double V)"
penalty:
  csv: screen_penalty.csv
  settings: "centre_penalty: 0.01 (GB-BNAF with create_graph=True; BNAF / Van der Pol seeds 0-4)"
hjb:
  csv: screen_hjb.csv
  settings: "hjb_weight: 1.0 (GB-BNAF pendulum: seed 0 only, seed 1 stopped at episode 60)"
average:
  csv: screen_average.csv
  settings: "policy_kwargs average_tau=0.001 (the policy acts with a Polyak average of the online network)"
create_graph:
  csv: ../tuning/gb_create_graph.csv
  settings: "create_graph=True (TUNING.md §3B; the baseline of the GB-BNAF centre penalty)"
penalty1:
  csv: screen_penalty1.csv
  settings: "centre_penalty: 1.0 (100 times the first screen's weight)"
lr_linear:
  csv: ../tuning/lr_linear.csv
  settings: "learning_rate: lin_1e-3 (TUNING.md §3A: Van der Pol seed 0 only, the pendulum seeds 0-4)"
gs4:
  csv: screen_gs4.csv
  settings: "gradient_steps: 4 (four updates per environment step: replay ratio 4)"
scale_time:
  csv: screen_scale_time.csv
  settings: "policy_kwargs scale_time=True (the networks see t/T)"
clip:
  csv: screen_clip.csv
  settings: "policy_kwargs squash='clip' (the paper's exact maximiser of (19); tanh is its default)"
noise_floor0.3:
  csv: screen_noise_floor0.3.csv
  settings: "noise_final_factor: 0.3 (the noise's factor falls to 0.3, not 0.01)"
model_actions1:
  csv: screen_model_actions1.csv
  settings: "model_actions: 1 (seed 1 stopped at episode 380)"
model_actions1_penalty:
  csv: screen_model_actions1_penalty.csv
  settings: "model_actions: 1 and centre_penalty: 0.01 (seed 1 only)"
model_states128:
  csv: screen_model_states128.csv
  settings: "model_actions: 1 and model_states: 128 (both seeds stopped at episode 400)"
model_actions1_bound:
  csv: screen_model_actions1_bound.csv
  settings: "model_actions: 1 and target_value_max: 0.0"
model_actions1_greedy5:
  csv: screen_model_actions1_greedy5.csv
  settings: "model_actions: 1 and noise_greedy_every: 5 (every 5th episode without noise; seed 4 stopped at episode 320)"
greedy5:
  csv: screen_greedy5.csv
  settings: "noise_greedy_every: 5"
