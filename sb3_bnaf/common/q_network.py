"""The quadratic Q-network: the networks V, centre and L in one stacked pass, and the head that makes Q of them."""

from __future__ import annotations

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.preprocessing import is_image_space, preprocess_obs
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor
from torch import nn

from sb3_bnaf.common.networks import StackedMLP
from sb3_bnaf.common.quadratic import QuadraticHead, QuadraticParts

__all__ = ["QuadraticQNetwork"]


class QuadraticQNetwork(nn.Module):
    """Q(s, u) = V(s) + A(s, u): the networks V (and those of the centre and of L) and the head.

    The networks are separate (no shared layer, as in the authors' code) and evaluated in one
    batched pass by a :class:`StackedMLP`; V is always network 0.

    Parameters
    ----------
    features_extractor:
        Maps observations to flat features (SB3's ``FlattenExtractor`` by default).
    head:
        The quadratic head (family, squash, action box).
    centre_source, precision_source:
        Where the centre and P come from (network outputs or the problem).
    net_arch, activation_fn:
        Hidden layers of each network.
    n_value_networks:
        How many V networks (networks 0 to K - 1): with K > 1 the Bellman target takes the
        smallest of their target values (clipped double V, as TD3's critics); V is network 0.
    observation_scale:
        None, or a fixed factor per observation component that multiplies the observation before
        the networks (e.g. 1/T for the time): a change of the networks' inputs only, so V, its
        gradient in x and the greedy action stay in the environment's own units.
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        normalize_images: bool,
        features_extractor: BaseFeaturesExtractor,
        head: QuadraticHead,
        centre_source: nn.Module,
        precision_source: nn.Module,
        net_arch: list[int],
        activation_fn: type[nn.Module],
        n_value_networks: int = 1,
        observation_scale: np.ndarray | None = None,
    ) -> None:
        super().__init__()
        self.observation_scale: th.Tensor | None
        self.register_buffer(
            "observation_scale", None if observation_scale is None else th.as_tensor(observation_scale, dtype=th.float32)
        )
        self.features_extractor = features_extractor
        self.observation_space = observation_space
        self.normalize_images = normalize_images
        #: A flat Box observation needs no preprocessing beyond a float cast (predict's fast path too).
        self.flat_box_observation = isinstance(observation_space, spaces.Box) and not is_image_space(observation_space)
        self.head = head
        self.centre_source = centre_source
        self.precision_source = precision_source
        self.n_value_networks = n_value_networks
        output_dims = [1] * n_value_networks
        self._centre_index = self._precision_index = None
        if centre_source.num_outputs:
            self._centre_index = len(output_dims)
            output_dims.append(centre_source.num_outputs)
        if precision_source.num_outputs:
            self._precision_index = len(output_dims)
            output_dims.append(precision_source.num_outputs)
        self.mlp = StackedMLP(features_extractor.features_dim, net_arch, output_dims, activation_fn)
        # predict() may compute the greedy action in numpy: it needs a centre network (not grad_x V),
        # the plain flattening of a Box observation, and an activation numpy knows.
        self._numpy_greedy = (
            self._centre_index is not None
            and self.flat_box_observation
            and type(features_extractor) is FlattenExtractor
            and self.mlp.numpy_inference
        )

    def features(self, obs: th.Tensor) -> th.Tensor:
        """SB3's preprocessing (float cast for Box, one-hot for discrete) and the features extractor."""
        dtype = self.mlp.dtype
        if self.flat_box_observation:
            # What preprocess_obs does for a Box (a float cast), but to the networks' dtype: a
            # float64 network (e.g. for gradient checks) must not see float32-rounded inputs.
            obs = obs.to(dtype)
            if self.observation_scale is not None:
                obs = obs * self.observation_scale.to(dtype)
            return self.features_extractor(obs)
        return self.features_extractor(preprocess_obs(obs, self.observation_space, self.normalize_images).to(dtype))

    def value(self, obs: th.Tensor) -> th.Tensor:
        """V(s) of value network 0, shape (B,) (the Bellman target uses :meth:`target_value`, which takes all K)."""
        return self.mlp(self.features(obs), nets=slice(0, 1))[0, :, 0]

    def target_value(self, obs: th.Tensor) -> th.Tensor:
        """The value of the Bellman target: V(s), or the smallest of the K value networks' values, shape (B,)."""
        if self.n_value_networks == 1:
            return self.value(obs)
        return self.mlp(self.features(obs), nets=slice(0, self.n_value_networks))[:, :, 0].min(dim=0).values

    def greedy(self, obs: th.Tensor) -> th.Tensor:
        """mu(s), shape (B, m); a centre network alone gives it (V and L are not evaluated)."""
        return self.centre_and_greedy(obs)[1]

    def centre_and_greedy(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The centre mu~(s) and the greedy action mu(s), each (B, m); a centre network alone gives them."""
        if self._centre_index is None:
            parts = self(obs)
            return parts.centre, parts.greedy
        i = self._centre_index
        if th.is_grad_enabled():
            raw_centre = self.mlp(self.features(obs), nets=slice(i, i + 1))[0]
        else:  # predict(): the lighter inference path of the same network
            raw_centre = self.mlp.forward_one(self.features(obs), i)
        return self.head.centre_and_greedy(raw_centre[:, : self.centre_source.num_outputs])

    def greedy_numpy(self, obs: np.ndarray) -> np.ndarray | None:
        """mu(s) of a batch of flat observations, computed in numpy; None where it must be torch.

        The same network and squash as :meth:`greedy` (to float rounding), for ``predict()``: for one
        observation, numpy's per-call cost is a few microseconds against torch's tens. None (use
        :meth:`greedy`) for a centre made from grad_x V, another features extractor or activation,
        or networks that are not float32 on the CPU. Call it under ``torch.no_grad()``.
        """
        if not (self._numpy_greedy and self.mlp.accepts_numpy(np.float32) and self.head.low.device.type == "cpu"):
            return None
        features = np.asarray(obs, dtype=np.float32).reshape(len(obs), -1)  # FlattenExtractor, as a view
        if self.observation_scale is not None:
            features = features * self.observation_scale.numpy()
        raw_centre = self.mlp.forward_one(features, self._centre_index)  # type: ignore[arg-type]
        return self.head.centre_and_greedy(raw_centre[:, : self.centre_source.num_outputs])[1]

    def forward(self, obs: th.Tensor) -> QuadraticParts:
        """All parts of Q at a batch of observations."""
        if self.centre_source.needs_value_gradient:
            # The centre differentiates V with respect to the observation.
            obs = obs.detach().requires_grad_(True)
        out = self.mlp(self.features(obs))
        value = out[0, :, 0]
        raw_centre = None if self._centre_index is None else out[self._centre_index, :, : self.centre_source.num_outputs]
        raw_precision = (
            None if self._precision_index is None else out[self._precision_index, :, : self.precision_source.num_outputs]
        )
        centre, greedy = self.head.centre_and_greedy(self.centre_source(raw_centre, obs, value))
        precision = self.precision_source(raw_precision, obs)
        extra_values = out[1 : self.n_value_networks, :, 0] if self.n_value_networks > 1 else None
        return QuadraticParts(value=value, centre=centre, greedy=greedy, precision=precision, extra_values=extra_values)
