# RB-BNAF settings found by Optuna through the Zoo integration. They are not the authors' settings:
# those are in hyperparams/rb_bnaf.yml, and the paper benchmark uses them. Train with
#   python -m sb3_bnaf.train --algo rb_bnaf --env sb3_bnaf/VanDerPol-v0 --conf-file hyperparams/tuned/rb_bnaf.yml
# The study (20 trials of 200 episodes, TPE sampler, median pruner, one greedy evaluation episode):
#   python -m sb3_bnaf.train --algo rb_bnaf --env sb3_bnaf/VanDerPol-v0 -optimize --n-trials 20 -n 22000 \
#       --n-evaluations 5 --eval-episodes 1 --num-threads 1 --sampler tpe --pruner median --no-optim-plots \
#       --storage hyperparams/tuned/studies/rb_bnaf_vanderpol.log --study-name rb_bnaf_vanderpol --seed 0 -f logs/optuna
# The entry below was written by
#   python benchmarks/tuned_file.py --storage hyperparams/tuned/studies/rb_bnaf_vanderpol.log \
#       --study-name rb_bnaf_vanderpol --algo rb_bnaf --env sb3_bnaf/VanDerPol-v0 --episodes 1000
# Checked at 1000 episodes (docs/benchmark/TUNING.md §4D, benchmarks/results/tuning/rb_bnaf_tuned.csv).
# Final greedy returns on seeds 0, 1, 2: -0.057, -0.550, -0.345 (median -0.345). The authors' settings
# gave -0.755, -0.462, -0.278 (median -0.462). That is better on the median, but only on seed 0 of the
# three seeds, and still 0.31 from J* = -0.0335.
# sb3_bnaf/VanDerPol-v0: trial 8 of the Optuna study 'rb_bnaf_vanderpol', value -0.295353 (the
# greedy return at the trial's end; 14 of 20 trials completed).
sb3_bnaf/VanDerPol-v0:
  n_timesteps: 110000
  policy: MlpPolicy
  learning_rate: 0.0009444008385704331
  batch_size: 64
  tau: 0.009297223832398767
  gamma: 1.0
  learning_starts: 64
  train_freq: 1
  gradient_steps: 1
  noise_type: decaying-ornstein-uhlenbeck
  noise_std: 0.5431006277180846
  policy_kwargs: dict(net_arch=[256, 128], squash='clip')
  noise_decay_fraction: 0.43080568304310685
