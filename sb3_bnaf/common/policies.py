"""The policy around the quadratic Q-head: networks, target copy, action units, inspection API."""

from __future__ import annotations

import contextlib
import copy
import numbers
import warnings
from typing import Any, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from sb3_bnaf.common.q_network import QuadraticQNetwork
from sb3_bnaf.common.quadratic import (
    CholeskyPrecision,
    ControlCostPrecision,
    ControlTerms,
    GradientCentre,
    NetworkCentre,
    QuadraticHead,
    QuadraticParts,
)

DEFAULT_NET_ARCH = [256, 128]


def renamed_dt_k(dt: float | None, dt_k: float | None) -> float | None:
    """``dt_k`` given under its former name ``dt`` (models saved before the rename pass it): deprecated.

    Raises
    ------
    ValueError
        If both are given and differ.
    """
    if dt is None:
        return dt_k
    if dt_k is not None and dt_k != dt:
        raise ValueError(f"dt is the former name of dt_k: give one of them, got dt={dt!r} and dt_k={dt_k!r}")
    warnings.warn("policy_kwargs 'dt' is now called 'dt_k' (the environment step Δt_k)", FutureWarning, stacklevel=3)
    return dt


class QuadraticPolicy(BasePolicy):
    """Policy of the NAF family: a quadratic Q-network, its target copy, and the greedy action.

    Subclasses choose the parts of the head with three class attributes: ``free_centre`` (the
    paper's family, whose centre mu~ may leave U, instead of NAF's, whose centre is squashed
    into U), ``precision_from`` (``"network"`` or ``"control_cost"``) and ``centre_from``
    (``"network"`` or ``"gradient"``).

    Parameters
    ----------
    observation_space, action_space:
        The spaces; the action space must be a ``Box``.
    lr_schedule:
        Learning rate schedule (for the optimizer).
    net_arch:
        Hidden layers of each of the networks V, centre and L (default ``[256, 128]``).
    activation_fn:
        Activation (default ReLU).
    squash:
        ``"tanh"`` (default) or ``"clip"``: how the greedy action is put into U.
    create_graph:
        GB-BNAF: differentiate the loss through :math:`\\nabla_x V` (default False).
    n_value_networks:
        1 (default, the paper's) or more V networks, whose smallest target value is the Bellman
        target (clipped double V against over-optimism, as TD3's two critics; not in the paper).
    average_tau:
        None (default, the paper's): the greedy policy is the online network's. A number in (0, 1]:
        the policy acts (in rollouts and ``predict()``) with a Polyak average of the online network,
        updated by this coefficient after each gradient step (averaged iterates; not in the paper).
    scale_time:
        False (default, the paper's): the networks see the observation [t, x] as it is. True: they
        see [t / T, x], with T the problem's horizon, so the time input lies in [0, 1] like the
        states rather than in [0, 11] (Van der Pol); a fixed change of the networks' inputs, so V,
        grad_x V and the actions stay in the environment's units (not in the paper). Needs the
        problem and ``time_in_observation``.
    keep_best_greedy:
        False (default, the paper's). True: the policy also holds the best network of the noise-free
        training episodes (``q_net_best``, its return ``best_greedy_return``) and ``predict(deterministic=True)``
        acts with it, while the rollouts act with the online network; the algorithm fills it in
        (:class:`~sb3_bnaf.common.selection.GreedyEpisodeSelection`; needs ``noise_greedy_every``; not in the paper),
        and with the algorithm's ``model_selection_every`` also from greedy episodes of the problem's simulator.
    problem:
        A :class:`~sb3_bnaf.problems.ControlAffineProblem`; the algorithms fill it in from the
        environment. RB-BNAF and GB-BNAF read r and g from it.
    control_cost, control_matrix, dt_k:
        r, g and the environment step Δt_k for an environment without a problem (r and g:
        callables of (t, x) or constants).
    time_in_observation:
        Whether the observation is ``[t, x]`` (True for this package's problems).
    features_extractor_class, features_extractor_kwargs, normalize_images:
        As in SB3 (the gradient-based centre requires a flattening extractor).
    optimizer_class, optimizer_kwargs:
        The optimizer (default torch's Adam with ``fused=True``).
    dt:
        The former name of ``dt_k`` (models saved before the rename pass it): deprecated.
    """

    free_centre: ClassVar[bool] = False
    precision_from: ClassVar[str] = "network"
    centre_from: ClassVar[str] = "network"

    q_net: QuadraticQNetwork
    q_net_target: QuadraticQNetwork

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        squash: str = "tanh",
        create_graph: bool = False,
        n_value_networks: int = 1,
        average_tau: float | None = None,
        scale_time: bool = False,
        keep_best_greedy: bool = False,
        problem: Any = None,
        control_cost: Any = None,
        control_matrix: Any = None,
        dt_k: float | None = None,
        time_in_observation: bool = True,
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        dt: float | None = None,
    ) -> None:
        dt_k = renamed_dt_k(dt, dt_k)
        if not isinstance(action_space, spaces.Box):
            raise ValueError(f"{type(self).__name__} needs a Box action space, got {action_space}")
        if optimizer_kwargs is None and optimizer_class in (th.optim.Adam, th.optim.AdamW):
            # One fused kernel for all parameters, not a loop over the tensors (docs/benchmark/THROUGHPUT.md).
            optimizer_kwargs = {"fused": True}
        super().__init__(
            observation_space,
            action_space,
            features_extractor_class,
            features_extractor_kwargs,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            normalize_images=normalize_images,
            squash_output=False,
        )
        if net_arch is None:
            net_arch = list(DEFAULT_NET_ARCH)
        if any(int(width) < 1 for width in net_arch):
            raise ValueError(f"net_arch must list positive layer widths, got {net_arch}")
        self.net_arch = [int(width) for width in net_arch]
        if not (
            isinstance(n_value_networks, (int, np.integer))
            and not isinstance(n_value_networks, bool)
            and n_value_networks >= 1
        ):
            raise ValueError(f"n_value_networks must be an integer >= 1, got {n_value_networks!r}")
        self.n_value_networks = int(n_value_networks)
        if average_tau is not None and (
            isinstance(average_tau, bool) or not (isinstance(average_tau, numbers.Real) and 0 < average_tau <= 1)
        ):
            raise ValueError(f"average_tau must be in (0, 1] or None, got {average_tau!r}")
        self.average_tau = None if average_tau is None else float(average_tau)
        if not isinstance(scale_time, (bool, np.bool_)):
            raise ValueError(f"scale_time must be True or False, got {scale_time!r}")
        if scale_time and (problem is None or not time_in_observation):
            raise ValueError(
                "scale_time=True divides the time by the problem's horizon T: it needs the problem and observations "
                "[t, x] (time_in_observation=True); use an sb3_bnaf/... environment or pass policy_kwargs problem="
            )
        self.scale_time = bool(scale_time)
        if not isinstance(keep_best_greedy, (bool, np.bool_)):
            raise ValueError(f"keep_best_greedy must be True or False, got {keep_best_greedy!r}")
        self.keep_best_greedy = bool(keep_best_greedy)
        self.activation_fn = activation_fn
        self.squash = squash
        self.create_graph = create_graph
        self.problem = problem
        self.control_cost = control_cost
        self.control_matrix = control_matrix
        self.dt_k = dt_k
        self.time_in_observation = time_in_observation
        # Validates squash before any network is built.
        QuadraticHead(action_space.low, action_space.high, self.free_centre, squash)
        self._build(lr_schedule)

    # --------------------------------------------------------------- build
    def _control_terms(self) -> ControlTerms:
        """r, g and Δt_k from the problem, or from the explicit arguments (which take precedence)."""
        control_cost, control_matrix = self.control_cost, self.control_matrix
        if self.problem is not None:
            control_cost = self.problem.r if control_cost is None else control_cost
            control_matrix = self.problem.g if control_matrix is None else control_matrix
        missing = []
        if control_cost is None:
            missing.append("control_cost (r)")
        if self.centre_from == "gradient" and control_matrix is None:
            missing.append("control_matrix (g)")
        if self.dt_k is None:
            missing.append("dt_k (the environment step Δt_k)")
        if missing:
            raise ValueError(
                f"{type(self).__name__} needs the problem's {', '.join(missing)}: use an environment that exposes "
                "`problem` and `dt_k` (e.g. the sb3_bnaf/... environments) or pass them in policy_kwargs"
            )
        return ControlTerms(self.dt_k, control_cost, control_matrix, self.time_in_observation)

    def make_q_net(self) -> QuadraticQNetwork:
        action_dim = int(np.prod(self.action_space.shape))
        head = QuadraticHead(self.action_space.low, self.action_space.high, self.free_centre, self.squash)
        needs_terms = self.precision_from == "control_cost" or self.centre_from == "gradient"
        terms = self._control_terms() if needs_terms else None
        precision = CholeskyPrecision(action_dim) if self.precision_from == "network" else ControlCostPrecision(terms)
        centre = NetworkCentre(action_dim) if self.centre_from == "network" else GradientCentre(terms, self.create_graph)
        return QuadraticQNetwork(
            self.observation_space,
            self.normalize_images,
            self.make_features_extractor(),
            head,
            centre,
            precision,
            self.net_arch,
            self.activation_fn,
            self.n_value_networks,
            self._observation_scale(),
        ).to(self.device)

    def _observation_scale(self) -> np.ndarray | None:
        """The networks' input factors: 1/T for the time, 1 for the states (``scale_time``), or None."""
        if not self.scale_time:
            return None
        scale = np.ones(int(np.prod(self.observation_space.shape)), dtype=np.float32)
        scale[0] = 1.0 / float(self.problem.horizon)
        return scale

    def _build(self, lr_schedule: Schedule) -> None:
        self.q_net = self.make_q_net()
        self.q_net_target = self._frozen_copy(self.q_net)
        #: The averaged network the policy acts with (average_tau), or None: it acts with q_net.
        self.q_net_average: QuadraticQNetwork | None = None
        if self.average_tau is not None:
            self.q_net_average = self._frozen_copy(self.q_net)
        #: keep_best_greedy: the frozen copy that plays a noise-free episode, and the best such copy so far.
        self.q_net_candidate: QuadraticQNetwork | None = None
        self.q_net_best: QuadraticQNetwork | None = None
        #: Whether the rollouts act with q_net_candidate (set by the algorithm during a noise-free episode).
        self.playing_candidate = False
        if self.keep_best_greedy:
            self.q_net_candidate, self.q_net_best = (self._frozen_copy(self.acting_net) for _ in range(2))
            # A buffer, so that it is saved and loaded with the networks; -inf: no episode scored yet.
            self.register_buffer("best_greedy_return", th.tensor(float("-inf"), dtype=th.float64))
        self.optimizer = self.optimizer_class(self.q_net.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)
        # predict() computes the greedy action in numpy only where it is this package's own formula:
        # a subclass that overrides how the greedy action is made keeps its override.
        self._greedy_is_ours = (
            type(self)._predict is QuadraticPolicy._predict
            and type(self).greedy_actions is QuadraticPolicy.greedy_actions
            and type(self.q_net).greedy is QuadraticQNetwork.greedy
        )

    @staticmethod
    def _frozen_copy(net: QuadraticQNetwork) -> QuadraticQNetwork:
        """A copy that no optimizer steps (targets, averages, kept copies), in evaluation mode."""
        copied = copy.deepcopy(net)
        copied.requires_grad_(False)
        copied.train(False)
        return copied

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            activation_fn=self.activation_fn,
            squash=self.squash,
            create_graph=self.create_graph,
            n_value_networks=self.n_value_networks,
            average_tau=self.average_tau,
            scale_time=self.scale_time,
            keep_best_greedy=self.keep_best_greedy,
            problem=self.problem,
            control_cost=self.control_cost,
            control_matrix=self.control_matrix,
            dt_k=self.dt_k,
            time_in_observation=self.time_in_observation,
            features_extractor_class=self.features_extractor_class,
            features_extractor_kwargs=self.features_extractor_kwargs,
            normalize_images=self.normalize_images,
            optimizer_class=self.optimizer_class,
            optimizer_kwargs=self.optimizer_kwargs,
            lr_schedule=self._dummy_schedule,
        )
        return data

    # ----------------------------------------------------------- inference
    @property
    def head(self) -> QuadraticHead:
        return self.q_net.head

    @property
    def acting_net(self) -> QuadraticQNetwork:
        """The network whose greedy action the policy plays: the average (``average_tau``) or the online one."""
        return self.q_net if self.q_net_average is None else self.q_net_average

    def playing_net(self, deterministic: bool) -> QuadraticQNetwork:
        """The network ``predict()`` acts with: with ``keep_best_greedy``, the best kept copy where
        ``deterministic`` (once an episode was scored) and the candidate during a noise-free episode."""
        if self.q_net_best is not None:
            if deterministic and self.best_greedy_return.item() > -np.inf:
                return self.q_net_best
            if self.playing_candidate:
                return self.q_net_candidate  # type: ignore[return-value]
        return self.acting_net

    def _autograd_for_centre(self) -> contextlib.AbstractContextManager:
        # SB3's predict() runs under no_grad; the gradient-based centre needs autograd all the same.
        return th.enable_grad() if self.q_net.centre_source.needs_value_gradient else contextlib.nullcontext()

    def parts(self, obs: th.Tensor) -> QuadraticParts:
        """V, centre, greedy action and P at a batch of observations (real action units)."""
        with self._autograd_for_centre():
            return self.q_net(obs)

    def values(self, obs: th.Tensor) -> th.Tensor:
        """V(s) = max_u Q(s, u) (exactly so with clip and m = 1 or diagonal P), shape (B,)."""
        return self.q_net.value(obs)

    def q_values(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q(s, u) for actions u in the environment's units, shape (B,)."""
        return self.head.q_values(actions, self.parts(obs))

    def greedy_actions(self, obs: th.Tensor) -> th.Tensor:
        """The greedy action mu(s) in U, in the environment's units, shape (B, m)."""
        with self._autograd_for_centre():
            return self.acting_net.greedy(obs)

    def forward(self, obs: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self._predict(obs, deterministic=deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        # Always greedy: exploration noise is added by the algorithm, as for DDPG / TD3.
        if self.q_net_best is None:
            return self.greedy_actions(observation).detach()
        with self._autograd_for_centre():
            return self.playing_net(deterministic).greedy(observation).detach()

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        # SB3's predict() without the generality a flat Box observation does not need: SB3 calls it
        # at every environment step, and its conversions cost about as much as the greedy action.
        space = self.observation_space
        if not (isinstance(observation, np.ndarray) and self.q_net.flat_box_observation):
            return super().predict(observation, state, episode_start, deterministic)
        if observation.shape == space.shape:
            vectorized = False
        elif observation.shape[1:] == space.shape:
            vectorized = True
        else:
            return super().predict(observation, state, episode_start, deterministic)  # SB3's error message
        self.set_training_mode(False)
        observation = observation.reshape(-1, *space.shape)
        with th.no_grad():
            actions = self.playing_net(deterministic).greedy_numpy(observation) if self._greedy_is_ours else None
            if actions is None:
                # The head's buffer gives the device; SB3's `device` property walks all parameters (~30 us).
                obs_tensor = th.as_tensor(observation, device=self.q_net.head.low.device)
                actions = self._predict(obs_tensor, deterministic=deterministic).cpu().numpy()
        actions = actions.reshape(-1, *self.action_space.shape)
        # The greedy action is in U already; the clip is SB3's (a no-op here) for the same output.
        actions = np.clip(actions, self.action_space.low, self.action_space.high)
        return (actions if vectorized else actions[0]), state

    def set_training_mode(self, mode: bool) -> None:
        # SB3 calls this at every predict(); walking the modules only when the mode changes saves
        # a measurable part of each environment step.
        if mode != self.training:
            self.q_net.train(mode)
            self.training = mode
