"""The actor architecture as a pure function of a flat parameter vector."""

from typing import Union

import numpy as np
import torch as th
from torch import nn

ArrayOrTensor = Union[np.ndarray, th.Tensor]


class FunctionalPolicy:
    """
    A deterministic fully connected policy ``obs -> action`` written as a pure function of a flat
    parameter vector: ReLU between layers, tanh at the end, so actions lie in [-1, 1]
    (the algorithm rescales them to the action bounds, as SB3's TD3 does).

    The flat layout is the one of ``parameters_to_vector(nn.Sequential(nn.Linear, ...))``: for every
    layer its weight ``(out, in)`` row-major, then its bias ``(out,)``. This is the only place that
    knows how a vector maps to layers; rollouts, embeddings and actor updates all go through it.

    :param obs_dim: Number of inputs
    :param action_dim: Number of outputs
    :param hidden_sizes: Width of each hidden layer
    """

    def __init__(self, obs_dim: int, action_dim: int, hidden_sizes: list[int]) -> None:
        self.obs_dim = obs_dim
        self.action_dim = action_dim
        self.hidden_sizes = list(hidden_sizes)
        self.layer_sizes = [obs_dim, *self.hidden_sizes, action_dim]
        # (weight_start, bias_start, bias_end, n_in, n_out) for each layer
        self.layers: list[tuple[int, int, int, int, int]] = []
        offset = 0
        for n_in, n_out in zip(self.layer_sizes[:-1], self.layer_sizes[1:]):
            bias_start = offset + n_in * n_out
            self.layers.append((offset, bias_start, bias_start + n_out, n_in, n_out))
            offset = bias_start + n_out
        self.n_params = offset

    @property
    def n_layers(self) -> int:
        """Number of weight layers (hidden layers + 1)."""
        return len(self.layers)

    def layer_params(self, params: th.Tensor, index: int) -> tuple[th.Tensor, th.Tensor]:
        """
        Weights and biases of one layer for a batch of parameter vectors.

        :param params: Parameter vectors ``(..., n_params)``
        :param index: Layer index
        :return: weight ``(..., n_out, n_in)`` and bias ``(..., n_out)``
        """
        weight_start, bias_start, bias_end, n_in, n_out = self.layers[index]
        batch_shape = params.shape[:-1]
        weight = params[..., weight_start:bias_start].reshape(*batch_shape, n_out, n_in)
        return weight, params[..., bias_start:bias_end]

    def forward(self, params: ArrayOrTensor, obs: ArrayOrTensor) -> ArrayOrTensor:
        """
        Actions of one policy or of a batch of policies, as torch tensors (differentiable in both
        arguments) or numpy arrays (for cheap rollouts).

        - ``params (P,)`` and ``obs (N, obs_dim)``: one policy, returns ``(N, action_dim)``;
        - ``params (B, P)`` and ``obs (N, obs_dim)``: B policies on shared inputs, returns ``(B, N, action_dim)``;
        - ``params (B, P)`` and ``obs (B, N, obs_dim)``: B policies on their own inputs, returns ``(B, N, action_dim)``.

        :param params: Flat parameter vector(s)
        :param obs: Observations
        :return: Actions in [-1, 1]
        """
        if isinstance(params, th.Tensor):
            return self._forward_torch(params, obs)  # type: ignore[arg-type]
        return self.apply_numpy_layers(self.numpy_layers(params), obs)  # type: ignore[arg-type]

    def numpy_layers(self, params: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """
        The layers of numpy parameter vectors in the form :meth:`apply_numpy_layers` takes: a rollout
        computes them once per exploration policy instead of once per step.

        :param params: Flat parameter vector(s) ``(..., P)``
        :return: For every layer, the transposed weight ``(..., n_in, n_out)`` and the bias ``(..., 1, n_out)``
        """
        layers = []
        for index in range(self.n_layers):
            weight, bias = self.layer_params(params, index)  # type: ignore[arg-type]
            layers.append((np.ascontiguousarray(weight.swapaxes(-1, -2)), bias[..., None, :].copy()))
        return layers

    def apply_numpy_layers(self, layers: list[tuple[np.ndarray, np.ndarray]], obs: np.ndarray) -> np.ndarray:
        """
        :param layers: Output of :meth:`numpy_layers`
        :param obs: Observations, shaped as for :meth:`forward`
        :return: Actions in [-1, 1]
        """
        hidden = obs
        for index, (weight_t, bias) in enumerate(layers):
            hidden = hidden @ weight_t + bias
            if index < self.n_layers - 1:
                np.maximum(hidden, 0, out=hidden)
        return np.tanh(hidden, out=hidden)

    def _forward_torch(self, params: th.Tensor, obs: th.Tensor) -> th.Tensor:
        # Features-first layout (..., features, N) lets every layer be one fused addmm / baddbmm:
        # about 4x faster forward and backward than broadcasting (..., N, features) matmuls on CPU.
        hidden = obs.transpose(-1, -2)
        for index in range(self.n_layers):
            weight, bias = self.layer_params(params, index)
            if params.ndim == 1:
                hidden = th.addmm(bias[:, None], weight, hidden)
            elif hidden.ndim == 2:
                # Shared inputs: the B policies' first layers stacked into one matrix product
                n_policies, n_out, n_in = weight.shape
                hidden = th.addmm(bias.reshape(-1, 1), weight.reshape(-1, n_in), hidden).view(n_policies, n_out, -1)
            else:
                hidden = th.baddbmm(bias[..., None], weight, hidden)
            if index < self.n_layers - 1:
                hidden = th.relu(hidden)
        return th.tanh(hidden).transpose(-1, -2)

    def make_module(self) -> nn.Sequential:
        """
        The same architecture as an ``nn.Module``, initialised with PyTorch's default ``nn.Linear``
        initialiser (uniform in +-1/sqrt(fan_in) for weights and biases).

        :return: ``nn.Sequential`` whose ``parameters_to_vector`` is a valid parameter vector
        """
        modules: list[nn.Module] = []
        for index, (_, _, _, n_in, n_out) in enumerate(self.layers):
            modules.append(nn.Linear(n_in, n_out))
            modules.append(nn.ReLU() if index < self.n_layers - 1 else nn.Tanh())
        return nn.Sequential(*modules)

    def init_params(self, n_policies: int = 1, device: Union[th.device, str] = "cpu") -> th.Tensor:
        """
        Freshly initialised parameter vectors, drawn like PyTorch's ``nn.Linear`` default:
        every weight and bias uniform in ``[-1/sqrt(fan_in), 1/sqrt(fan_in)]``.

        :param n_policies: Number of vectors
        :param device: Torch device
        :return: ``(n_policies, n_params)``
        """
        params = th.empty(n_policies, self.n_params, device=device)
        for weight_start, _, bias_end, n_in, _ in self.layers:
            bound = 1.0 / np.sqrt(n_in)
            params[:, weight_start:bias_end].uniform_(-bound, bound)
        return params
