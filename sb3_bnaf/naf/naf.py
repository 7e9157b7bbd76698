"""NAF: continuous deep Q-learning with normalized advantage functions (Gu et al., 2016)."""

from __future__ import annotations

import os
import shutil
import warnings
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import FlattenExtractor
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, ReplayBufferSamples, Schedule
from stable_baselines3.common.utils import get_parameters_by_name, polyak_update
from stable_baselines3.common.vec_env import VecEnv

from sb3_bnaf.common.arguments import check_arguments, check_policy_options, check_unnormalised, require_problem
from sb3_bnaf.common.hjb import HJBResidual
from sb3_bnaf.common.loss import BellmanLoss, bellman_loss, compiled_bellman_loss, compiled_loss_and_gradients
from sb3_bnaf.common.model_actions import ModelTransitions
from sb3_bnaf.common.networks import NUMPY_ACTIVATIONS
from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise, learn_start
from sb3_bnaf.common.numerics import flush_denormals
from sb3_bnaf.common.policies import QuadraticPolicy, renamed_dt_k
from sb3_bnaf.common.q_network import QuadraticQNetwork
from sb3_bnaf.common.quadratic import QuadraticParts
from sb3_bnaf.common.selection import GreedyEpisodeSelection, ModelEpisodeSelection
from sb3_bnaf.naf.policies import MlpPolicy, NAFPolicy

SelfNAF = TypeVar("SelfNAF", bound="NAF")


class NAF(OffPolicyAlgorithm):
    """Normalized Advantage Functions (NAF), and the base of the BNAF family.

    Q-learning with Q(s, u) = V(s) - (u - mu(s))^T P(s) (u - mu(s)), so that max_u Q = V and
    argmax_u Q = mu in closed form. The Bellman target is y = r + gamma (1 - done) V_target(s'),
    with V_target a Polyak average of V. Defaults are the settings of the BNAF authors' runs.

    Paper: Gu, Lillicrap, Sutskever, Levine, "Continuous Deep Q-Learning with Model-based
    Acceleration", ICML 2016. https://arxiv.org/abs/1603.00748

    :param policy: The policy model to use (``"MlpPolicy"`` or a :class:`QuadraticPolicy` subclass)
    :param env: The environment to learn from (if registered in Gym, can be str)
    :param learning_rate: learning rate for the Adam optimizer (or a schedule of the remaining progress)
    :param buffer_size: size of the replay buffer
    :param learning_starts: how many steps to collect (with random actions) before learning starts;
        ``None`` means one batch (the authors' setting)
    :param batch_size: minibatch size for each gradient update (>= 1)
    :param tau: the Polyak coefficient of the target network, in (0, 1]
    :param gamma: the discount factor, in [0, 1] (1 for the paper's finite-horizon problems)
    :param train_freq: update the model every ``train_freq`` steps (or ``(n, "episode")``)
    :param gradient_steps: gradient steps after each rollout (-1: as many as environment steps)
    :param action_noise: exploration noise, e.g. :class:`~sb3_bnaf.common.noise.DecayingOrnsteinUhlenbeckNoise`
    :param replay_buffer_class: replay buffer class (default :class:`ReplayBuffer`)
    :param replay_buffer_kwargs: keyword arguments for the replay buffer
    :param optimize_memory_usage: the memory-efficient replay buffer variant
    :param n_steps: n-step returns (1 by default)
    :param loss: ``"mse"`` (default) or ``"huber"``
    :param max_grad_norm: clip the gradient norm to this value (None: no clipping)
    :param centre_penalty: beyond the paper, off by default (0): the weight of a penalty on the centre mu~
        outside U, the mean over the batch of sum_j max(0, abs(mu~_j - c_j) / s_j - 1)^2 (in half-ranges s of U).
        For the paper's family only (NAF's centre is in U); GB-BNAF needs ``create_graph=True`` for it
    :param centre_penalty_start: beyond the paper, 0 by default: the fraction of the run, in [0, 1), before which
        ``centre_penalty`` is off (1 - SB3's progress remaining, so 0.5 of ``learn(50_000)``: from step 25,000 on),
        so that the large controls a swing-up needs are learned before the centre is pulled back into U
    :param hjb_weight: beyond the paper, off by default (0): the weight of the squared residual of the
        Hamilton-Jacobi-Bellman equation of V at the replayed states, times Δt_k (:class:`~sb3_bnaf.common.hjb.HJBResidual`);
        needs the environment's problem (f, g, q, r, a diagonal r) and the time in the observation
    :param model_actions: beyond the paper, off by default (0): K actions per replayed state drawn uniformly
        from U, stepped by the problem's model, and fitted by the same Bellman loss
        (:class:`~sb3_bnaf.common.model_actions.ModelTransitions`; model-based: it reads f, g, q, r and sigma)
    :param model_states: beyond the paper, off by default (0; needs ``model_actions``): M observations per batch
        drawn off the visited ones (the time on the episode's grid, the state in the batch's bounding box), each
        with its ``model_actions`` model transitions: exploring starts for the model
    :param target_value_max: beyond the paper, off by default (None): an upper bound on the return to come that
        clips V_target(s') in the Bellman target against over-optimism (0 on the sb3_bnaf problems: every running
        reward -(q + u^T r u) dt and every terminal reward sigma there is <= 0)
    :param centre_smoothness: beyond the paper, off by default (0): the weight of the mean squared step of the
        centre between the consecutive states of a replayed transition, ||(mu~(s') - mu~(s)) / s_U||^2 in
        half-ranges of U (CAPS' temporal term, on the centre; NAF's centre is mu). GB-BNAF needs ``create_graph=True``
    :param model_selection_every: beyond the paper, off by default (0; needs ``keep_best_greedy=True``): every k steps the
        acting network plays a greedy episode of the problem's model, kept if the best (``ModelEpisodeSelection``)
    :param torch_compile: compile the update with ``torch.compile``: the loss and, by ``torch.func.grad``, its
        gradient in one graph (GB-BNAF: the loss, then ``backward()``). See docs/benchmark/THROUGHPUT.md for the
        measured gain on CPU; the first update of a process compiles for 8-30 s; needs a C++ compiler
    :param stats_window_size: window for the rollout statistics
    :param tensorboard_log: the log location for tensorboard (if None, no logging)
    :param policy_kwargs: additional arguments for the policy (``net_arch``, ``squash``, ...)
    :param verbose: 0 no output, 1 info, 2 debug
    :param seed: seed for the pseudo random generators
    :param device: ``"auto"``, ``"cpu"`` or ``"cuda"``
    :param _init_setup_model: whether to build the networks at the creation of the instance
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    policy: QuadraticPolicy
    q_net: QuadraticQNetwork
    q_net_target: QuadraticQNetwork

    def __init__(
        self,
        policy: str | type[NAFPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        learning_starts: int | None = None,
        batch_size: int = 128,
        tau: float = 0.01,
        gamma: float = 1.0,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        action_noise: ActionNoise | None = None,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        n_steps: int = 1,
        loss: str = "mse",
        max_grad_norm: float | None = None,
        centre_penalty: float = 0.0,
        centre_penalty_start: float = 0.0,
        hjb_weight: float = 0.0,
        model_actions: int = 0,
        model_states: int = 0,
        target_value_max: float | None = None,
        centre_smoothness: float = 0.0,
        model_selection_every: int = 0,
        torch_compile: bool = False,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        check_arguments(
            batch_size=batch_size, tau=tau, gamma=gamma, loss=loss, max_grad_norm=max_grad_norm, centre_penalty=centre_penalty,
            centre_penalty_start=centre_penalty_start, hjb_weight=hjb_weight, target_value_max=target_value_max,
            optimize_memory_usage=optimize_memory_usage, model_actions=model_actions, model_states=model_states,
            n_steps=n_steps, centre_smoothness=centre_smoothness, model_selection_every=model_selection_every,
        )  # fmt: skip
        if learning_starts is None:
            learning_starts = int(batch_size)
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size,
            learning_starts,
            batch_size,
            tau,
            gamma,
            train_freq,
            gradient_steps,
            action_noise=action_noise,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            n_steps=n_steps,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            sde_support=False,
            supported_action_spaces=(spaces.Box,),
            support_multi_env=True,
        )
        self.loss = loss
        self.max_grad_norm = max_grad_norm
        self.centre_penalty = float(centre_penalty)
        self.centre_penalty_start = float(centre_penalty_start)
        self.hjb_weight = float(hjb_weight)
        self.model_actions = int(model_actions)
        self.model_states = int(model_states)
        self.target_value_max = None if target_value_max is None else float(target_value_max)
        self.centre_smoothness = float(centre_smoothness)
        self.model_selection_every = int(model_selection_every)
        #: The environment's (integrator, substeps), for model_actions' transitions (kept when saved).
        self.model_integrator: tuple[str, int] | None = None
        self.torch_compile = bool(torch_compile)
        self._last_parts: QuadraticParts | None = None
        if _init_setup_model:
            self._setup_model()

    @staticmethod
    def _wrap_env(env: GymEnv, verbose: int = 0, monitor_wrapper: bool = True) -> VecEnv:
        # Checked here so that a wrong action space is a ValueError, not SB3's bare assertion.
        if not isinstance(env.action_space, spaces.Box):
            raise ValueError(f"the NAF family needs a continuous (Box) action space, got {env.action_space}")
        return OffPolicyAlgorithm._wrap_env(env, verbose, monitor_wrapper)

    def _setup_model(self) -> None:
        if "dt" in self.policy_kwargs:
            # A model saved before dt was renamed dt_k: translated once here (saved again, it has dt_k).
            kwargs = dict(self.policy_kwargs)
            kwargs["dt_k"] = renamed_dt_k(kwargs.pop("dt"), kwargs.get("dt_k"))
            self.policy_kwargs = kwargs
        # Here, not in __init__, so that load() of a model saved with torch_compile=True checks too.
        compiles = self.torch_compile and self.policy_class.centre_from != "gradient"  # GB-BNAF: eager (see below)
        if compiles and self.device.type == "cpu" and shutil.which(os.environ.get("CXX", "g++")) is None:
            raise ValueError("torch_compile=True needs a C++ compiler for torch.compile on the CPU (g++, or the one in $CXX)")
        self._fill_in_problem()
        super()._setup_model()
        self.q_net = self.policy.q_net
        self.q_net_target = self.policy.q_net_target
        check_policy_options(self.policy, self.centre_penalty, type(self).__name__, self.centre_smoothness)
        self._hjb = self._make_hjb_residual() if self.hjb_weight else None
        self._model_transitions = self._make_model_transitions() if self.model_actions else None
        compile_loss = self.torch_compile
        if compile_loss and self._hjb is not None:
            # The residual takes grad V by autograd inside the loss, as GB-BNAF's centre does (below).
            warnings.warn(
                f"{type(self).__name__}: torch_compile=True is not used with hjb_weight > 0 "
                "(an option of the eager loss); training with the eager loss",
                stacklevel=2,
            )
            compile_loss = False
        if compile_loss and self.q_net.centre_source.needs_value_gradient:
            # GB-BNAF takes grad_x V by autograd inside the loss: the graph breaks there, torch.func.grad does not
            # apply, and the compiled loss measured slower than the eager one (docs/benchmark/THROUGHPUT.md). With
            # create_graph=True it cannot compile at all, and its retain_graph=True needs AOTAutograd's donated
            # buffers off, a process-wide switch. So GB-BNAF always trains with the eager loss.
            warnings.warn(
                f"{type(self).__name__}: torch_compile=True is not used (the centre grad_x V is taken by autograd "
                "inside the loss, which the compiled loss ran slower than the eager one); training with the eager loss",
                stacklevel=2,
            )
            compile_loss = False
        # torch.compile fuses the loss's forward and backward (one graph instead of ~100 small ops); compiled,
        # torch.func.grad makes forward and backward one graph.
        self._loss_function = compiled_bellman_loss() if compile_loss else bellman_loss
        self._loss_and_gradients = compiled_loss_and_gradients() if compile_loss else None
        self._bellman_loss_module = BellmanLoss(self.q_net, self.q_net_target, self._model_transitions)
        self._params = list(self.q_net.parameters())
        self._target_params = list(self.q_net_target.parameters())
        average = self.policy.q_net_average
        self._average_params = [] if average is None else list(average.parameters())
        self._mode_dependent = not (
            type(self.q_net.features_extractor) is FlattenExtractor and type(self.q_net.mlp.activation) in NUMPY_ACTIVATIONS
        )
        # Running statistics (batch norm in a features extractor) are copied to the target, as in TD3.
        self._batch_norm_stats = get_parameters_by_name(self.q_net, ["running_"])
        self._batch_norm_stats_target = get_parameters_by_name(self.q_net_target, ["running_"])
        self._batch_norm_stats_average = [] if average is None else get_parameters_by_name(average, ["running_"])
        self._greedy_selection = GreedyEpisodeSelection(self.policy) if self.policy.keep_best_greedy else None
        every = self.model_selection_every
        self._model_selection = ModelEpisodeSelection(self.policy, every) if every else None

    def _make_hjb_residual(self) -> HJBResidual:
        require_problem(self.policy, "hjb_weight > 0")
        return HJBResidual(self.policy.problem, self.policy.dt_k).to(self.device)

    def _make_model_transitions(self) -> ModelTransitions:
        require_problem(self.policy, "model_actions > 0 (it steps the problem's model)")
        if self.env is not None and self.env.has_attr("integrator"):
            self.model_integrator = (self.env.get_attr("integrator", [0])[0], int(self.env.get_attr("substeps", [0])[0]))
        integrator, substeps = self.model_integrator or ("rk4", 10)
        return ModelTransitions(
            self.policy.problem, self.policy.dt_k, self.model_actions, integrator, substeps, self.model_states
        ).to(self.device)

    def _fill_in_problem(self) -> None:
        """Give the policy the environment's problem and Δt_k (RB-BNAF and GB-BNAF read r and g from it)."""
        if self.env is None:
            return  # loading: the saved policy_kwargs already hold them
        self.policy_kwargs = dict(self.policy_kwargs)  # SB3 keeps the caller's dict: do not fill theirs in
        # The HJB term evaluates f, g, q, r at the observation and compares V with the raw rewards, as RB/GB do.
        reads_model = (
            self.policy_class.precision_from == "control_cost"
            or self.policy_class.centre_from == "gradient"
            or self.hjb_weight > 0
            or self.model_actions > 0
        )
        if reads_model:
            check_unnormalised(type(self).__name__, self._vec_normalize_env)
        if "problem" not in self.policy_kwargs and self.env.has_attr("problem"):
            self.policy_kwargs["problem"] = self.env.get_attr("problem", [0])[0]
        if "dt_k" not in self.policy_kwargs and self.env.has_attr("dt_k"):
            self.policy_kwargs["dt_k"] = self.env.get_attr("dt_k", [0])[0]

    def train(self, gradient_steps: int, batch_size: int = 128) -> None:
        # As TD3, the online network trains in training mode (batch norm, dropout in an extractor); the default networks
        # behave the same in both modes and skip the switch, which walks the modules twice a step.
        if self._mode_dependent:
            self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        with flush_denormals():  # see flush_denormals: Adam's moments of dead units turn subnormal
            loss_value = self._gradient_steps(gradient_steps, batch_size)
        if not np.isfinite(loss_value):
            raise FloatingPointError(
                f"{type(self).__name__}: the loss became {loss_value} after {self._n_updates} updates; "
                f"lower the learning_rate (now {self.lr_schedule(self._current_progress_remaining):g}) or set max_grad_norm"
            )
        if self._model_selection is not None:
            self._model_selection.after_updates(self.num_timesteps)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", loss_value)

    def _gradient_steps(self, gradient_steps: int, batch_size: int) -> float:
        """``gradient_steps`` updates of the Q-network and its target; returns their mean loss."""
        losses = []
        for _ in range(gradient_steps):
            replay_data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            loss, parts = self._loss_with_gradients(replay_data)
            if self.max_grad_norm is not None:
                th.nn.utils.clip_grad_norm_(self._params, self.max_grad_norm)
            self.policy.optimizer.step()
            with th.no_grad():
                # Polyak averaging, theta' <- (1 - tau) theta' + tau theta: one lerp per tensor (the
                # stacked networks hold a few large tensors), SB3's polyak_update takes two.
                for target, online in zip(self._target_params, self._params):
                    target.lerp_(online, self.tau)
                for average, online in zip(self._average_params, self._params):  # average_tau's network
                    average.lerp_(online, self.policy.average_tau)
            if self._batch_norm_stats:  # none in the default networks: no call on the hot path
                polyak_update(self._batch_norm_stats, self._batch_norm_stats_target, 1.0)
                if self._batch_norm_stats_average:
                    polyak_update(self._batch_norm_stats, self._batch_norm_stats_average, 1.0)
            losses.append(loss.detach())
        self._n_updates += gradient_steps
        # Kept for the head statistics, which are only computed when the logs are written.
        self._last_parts = QuadraticParts(*(None if part is None else part.detach() for part in parts))
        return (losses[0] if len(losses) == 1 else th.stack(losses).mean()).item()

    def _loss_with_gradients(self, replay_data: ReplayBufferSamples) -> tuple[th.Tensor, QuadraticParts]:
        """The loss and the parts of Q on a batch, with the loss's gradient in the parameters' ``.grad``."""
        # torch.func.grad differentiates every parameter it is given: a frozen one (requires_grad
        # False) would get a gradient and be stepped, so then autograd's backward() does it.
        if self._loss_and_gradients is not None and all(p.requires_grad for p in self._params):
            loss, parts, gradients = self._loss_and_gradients(
                self._bellman_loss_module, tuple(p.detach() for p in self._params), replay_data, self.gamma, self.loss,
                self._active_centre_penalty(), self.target_value_max, self.centre_smoothness,
            )  # fmt: skip
            for parameter, gradient in zip(self._params, gradients):
                parameter.grad = gradient
            return loss, parts
        loss, parts = self._loss_function(
            self.q_net, self.q_net_target, replay_data, self.gamma, self.loss, self._active_centre_penalty(),
            self._hjb, self.hjb_weight, self._model_transitions, self.target_value_max, self.centre_smoothness,
        )  # fmt: skip
        self.policy.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        return loss, parts

    def _active_centre_penalty(self) -> float:
        """``centre_penalty``, or 0 while the run is short of ``centre_penalty_start`` (a fraction of it)."""
        if self.centre_penalty_start and 1.0 - self._current_progress_remaining < self.centre_penalty_start:
            return 0.0
        return self.centre_penalty

    def dump_logs(self) -> None:
        if self._last_parts is not None:
            self._record_head_statistics(self._last_parts)
        super().dump_logs()

    def _record_head_statistics(self, parts: QuadraticParts) -> None:
        """Mean V, mean |mu~ - mu| and the range of P's eigenvalues over the last training batch."""
        with th.no_grad(), flush_denormals():
            eigenvalues = th.linalg.eigvalsh(parts.precision) if parts.precision.shape[-1] > 1 else parts.precision[..., 0]
            self.logger.record("train/value_mean", parts.value.mean().item())
            self.logger.record("train/centre_gap", (parts.centre - parts.greedy).norm(dim=-1).mean().item())
            self.logger.record("train/precision_eig_min", eigenvalues.min().item())
            self.logger.record("train/precision_eig_max", eigenvalues.max().item())

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, BaseCallback]:
        # One decaying noise for several environments: copies that share its episode count.
        if isinstance(self.action_noise, DecayingOrnsteinUhlenbeckNoise) and self.n_envs > 1:
            self.action_noise = self.action_noise.vectorized(self.n_envs)
        # SB3 resets the noise here; that is not an episode's end, and a continued episode keeps its noise.
        episode_continues = not reset_num_timesteps and self._last_obs is not None
        if self._greedy_selection is not None:
            self._greedy_selection.check(self.action_noise, self.n_envs)
        if self._model_selection is not None:
            self._model_selection.bind(self.env, self._vec_normalize_env)  # type: ignore[arg-type]
        with learn_start(self.action_noise, episode_continues):
            return super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)

    def _sample_action(
        self, learning_starts: int, action_noise: ActionNoise | None = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        if self._greedy_selection is not None:  # keep_best_greedy: a noise-free episode plays a frozen copy
            self._greedy_selection.before_action(action_noise, self.num_timesteps >= learning_starts)  # type: ignore[arg-type]
        return super()._sample_action(learning_starts, action_noise, n_envs)

    def _store_transition(
        self, replay_buffer: ReplayBuffer, buffer_action: np.ndarray, new_obs: Any, reward: np.ndarray, dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:  # fmt: skip
        if self._greedy_selection is not None:  # scored before SB3 resets the noise at an episode's end
            original = self._vec_normalize_env.get_original_reward() if self._vec_normalize_env is not None else reward
            self._greedy_selection.after_step(original, dones)
        super()._store_transition(replay_buffer, buffer_action, new_obs, reward, dones, infos)

    def learn(
        self: SelfNAF,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfNAF:
        try:
            return super().learn(
                total_timesteps=total_timesteps,
                callback=callback,
                log_interval=log_interval,
                tb_log_name=type(self).__name__ if tb_log_name is None else tb_log_name,
                reset_num_timesteps=reset_num_timesteps,
                progress_bar=progress_bar,
            )
        finally:  # keep_best_greedy: a learn() that ends inside a quiet episode leaves predict() the online network
            self.policy.playing_candidate = False

    def _excluded_save_params(self) -> list[str]:
        excluded = [
            "q_net", "q_net_target", "_params", "_target_params", "_average_params", "_batch_norm_stats",
            "_batch_norm_stats_target", "_mode_dependent", "_last_parts", "_loss_function", "_loss_and_gradients",
            "_bellman_loss_module", "_hjb", "_model_transitions", "_greedy_selection", "_model_selection",
        ]  # fmt: skip
        return [*super()._excluded_save_params(), *excluded]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy", "policy.optimizer"], []
