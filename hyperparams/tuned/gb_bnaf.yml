# GB-BNAF on the Dubins car: the authors' settings with create_graph=True (the loss also trains
# grad_x V). They are not the authors' settings: those are in hyperparams/gb_bnaf.yml, and the paper
# benchmark uses them. Train with
#   python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/DubinsCar-v0 --conf-file hyperparams/tuned/gb_bnaf.yml
# They were checked at 1000 episodes on seeds 0-4 (docs/benchmark/TUNING.md §3B,
# benchmarks/results/tuning/gb_create_graph.csv): final greedy returns -0.502, -0.649, -0.299,
# -0.360, -0.261 (median -0.360, 0.207 from J* = -0.1535; last-10 median -0.451), against -1.457
# with the authors' settings and -0.564 for DDPG. Better at the end on all 5 seeds.
# In the Optuna study below they are trial 18 (enqueued as the reference). The study's own best,
# trial 22, was worse at five seeds (median -0.693; TUNING.md §4F), so it is not recorded here.
# The study (GB-BNAF on the Dubins car, full 1000-episode trials, TPE sampler, median pruner, 20
# evaluations of one greedy episode, a trial's value the mean of its last 5; two workers at once):
#   python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/DubinsCar-v0 -optimize --n-trials 100 --max-total-trials 60 \
#       -n 63000 --n-evaluations 20 --objective-window 5 --eval-episodes 1 --num-threads 1 --sampler tpe --pruner median \
#       --no-optim-plots --storage hyperparams/tuned/studies/gb_bnaf_dubins.log --study-name gb_bnaf_dubins --seed 0 \
#       -f logs/optuna --hyperparams torch_compile:True
# The entry below was written by
#   python benchmarks/tuned_file.py --storage hyperparams/tuned/studies/gb_bnaf_dubins.log \
#       --study-name gb_bnaf_dubins --algo gb_bnaf --env sb3_bnaf/DubinsCar-v0 --episodes 1000 --trial-id 18
# sb3_bnaf/DubinsCar-v0: trial 18 of the Optuna study 'gb_bnaf_dubins', value -0.493182 (the
# mean greedy return of its last 5 evaluations; 24 of 37 trials completed).
sb3_bnaf/DubinsCar-v0:
  n_timesteps: 63000
  policy: MlpPolicy
  learning_rate: 0.001
  batch_size: 128
  tau: 0.01
  gamma: 1.0
  learning_starts: 128
  train_freq: 1
  gradient_steps: 1
  noise_type: decaying-ornstein-uhlenbeck
  noise_std: 0.3
  policy_kwargs: dict(net_arch=[256, 128], squash='tanh', create_graph=True)
  noise_decay_fraction: 1.0
