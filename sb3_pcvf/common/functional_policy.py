"""The actor architecture as a pure function of a flat parameter vector."""

from typing import Any, Optional, Union

import numpy as np
import torch as th
from torch import nn
from torch.autograd.function import once_differentiable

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
        if params.ndim == 2 and obs.ndim == 2:
            return _SharedInputsForward.apply(params, obs, self).transpose(-1, -2)
        # Features-first layout (..., features, N) lets every layer be one fused addmm / baddbmm:
        # about 4x faster forward and backward than broadcasting (..., N, features) matmuls on CPU.
        hidden = obs.transpose(-1, -2)
        for index in range(self.n_layers):
            weight, bias = self.layer_params(params, index)
            if params.ndim == 1:
                hidden = th.addmm(bias[:, None], weight, hidden)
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


class _SharedInputsForward(th.autograd.Function):
    """
    ``B`` policies on shared inputs (a fingerprint's probe states), features first. The first layers
    of all policies are one stacked ``addmm``, the next ones a ``baddbmm`` each, activations are
    computed in place, and the backward is written by hand:

    - the inputs are copied features first and contiguous, so that their gradient is one
      ``(obs_dim, B * H) x (B * H, N)`` product: on their transposed view autograd computes it as
      ``(N, B * H) x (B * H, obs_dim)``, about 12x slower on CPU (2.7 against 0.22 ms for 23 policies
      3-64-1 at 512 probes);
    - with one hidden layer and no gradient to the parameters (a critic step: the policies come from
      the replay buffer, only the probe states learn), the input gradient
      ``sum_b W0_b^T ((W1_b^T G_b) * M_b)`` is reordered as ``sum_b ((W0_b * W1_b^T)^T M_b) * G_b``:
      one batched product with the ReLU masks ``M``, kept in place of the hidden activations, instead
      of materialising the ``(B, H, N)`` gradient of the hidden layer and masking it;
    - otherwise the usual chain rule, with ``threshold_backward`` for the ReLUs and, where a layer has
      one output, an outer product by broadcasting (4 to 6x faster than a boolean mask, 2.5x faster
      than a ``bmm`` over one column).

    Forward and backward of the fingerprint of a Table 1 critic step (28 policies 3-64-1 at 512
    probes, gradient to the probes) take 1.7 ms on one core, against 3.6 ms with autograd on
    contiguous inputs and 7.0 ms with autograd on the transposed view.
    """

    @staticmethod
    def forward(ctx: Any, params: th.Tensor, obs: th.Tensor, policy: FunctionalPolicy) -> th.Tensor:
        """
        :param ctx: Autograd context
        :param params: Parameter vectors ``(B, P)``
        :param obs: Shared inputs ``(N, obs_dim)``
        :param policy: The architecture
        :return: Actions in [-1, 1], features first ``(B, action_dim, N)``
        """
        n_policies = params.shape[0]
        inputs = obs.t().contiguous()
        hiddens = []
        hidden = inputs
        for index in range(policy.n_layers):
            weight, bias = policy.layer_params(params, index)
            if index == 0:
                n_out, n_in = weight.shape[1:]
                hidden = th.addmm(bias.reshape(-1, 1), weight.reshape(-1, n_in), hidden).view(n_policies, n_out, -1)
            else:
                hidden = th.baddbmm(bias[..., None], weight, hidden)
            if index < policy.n_layers - 1:
                hiddens.append(hidden.relu_())
        actions = hidden.tanh_()
        ctx.policy = policy
        ctx.reordered = policy.n_layers == 2 and not ctx.needs_input_grad[0]
        if not ctx.reordered:
            ctx.save_for_backward(params, inputs, actions, *hiddens)
        elif ctx.needs_input_grad[1]:
            # The hidden activations are only needed through their ReLU mask: sign() of a ReLU output
            ctx.save_for_backward(params, actions, hiddens[0].sign_())
        return actions

    @staticmethod
    @once_differentiable
    def backward(ctx: Any, grad_actions: th.Tensor) -> tuple[Optional[th.Tensor], Optional[th.Tensor], None]:
        """
        :param ctx: Autograd context
        :param grad_actions: Gradient of the actions ``(B, action_dim, N)``
        :return: Gradients of the parameters and of the inputs (None where not needed)
        """
        policy: FunctionalPolicy = ctx.policy
        if ctx.reordered:
            # Only the inputs need a gradient
            params, actions, mask = ctx.saved_tensors
            grad = grad_actions * (1 - actions * actions)
            return None, _input_grad_through_masks(policy, params, mask, grad).t(), None
        needs_params, needs_obs = ctx.needs_input_grad[:2]
        params, inputs, actions, *hiddens = ctx.saved_tensors
        n_policies = params.shape[0]
        grad = grad_actions * (1 - actions * actions)
        grad_layers: list[th.Tensor] = []
        grad_inputs = None
        for index in reversed(range(policy.n_layers)):
            weight, _ = policy.layer_params(params, index)
            layer_inputs = hiddens[index - 1] if index > 0 else inputs
            if needs_params:
                grad_weight = th.bmm(grad, layer_inputs.transpose(1, 2)) if index > 0 else th.matmul(grad, inputs.t())
                grad_layers = [grad_weight.reshape(n_policies, -1), grad.sum(-1), *grad_layers]
            if index == 0:
                if needs_obs:
                    grad_inputs = th.mm(weight.reshape(-1, weight.shape[-1]).t(), grad.reshape(-1, grad.shape[-1]))
                break
            weight_t = weight.transpose(1, 2)
            grad_hidden = weight_t * grad if weight.shape[1] == 1 else th.bmm(weight_t, grad)
            grad = th.ops.aten.threshold_backward(grad_hidden, layer_inputs, 0)
        grad_params = th.cat(grad_layers, dim=1) if needs_params else None
        return grad_params, None if grad_inputs is None else grad_inputs.t(), None


def _input_grad_through_masks(policy: FunctionalPolicy, params: th.Tensor, mask: th.Tensor, grad: th.Tensor) -> th.Tensor:
    """
    Gradient of the shared inputs of one-hidden-layer policies, without materialising the gradient
    of the hidden layer.

    :param policy: The architecture
    :param params: Parameter vectors ``(B, P)``
    :param mask: ReLU masks of the hidden layer, 1.0 where active ``(B, H, N)``
    :param grad: Gradient of the output layer's pre-activations ``(B, A, N)``
    :return: Gradient of the inputs, features first ``(obs_dim, N)``
    """
    first_weight, _ = policy.layer_params(params, 0)
    second_weight, _ = policy.layer_params(params, 1)
    n_policies, n_actions, n_hidden = second_weight.shape
    # (B, obs_dim * A, H): every input weight of a hidden neuron times each of its output weights
    paths = (first_weight.transpose(1, 2)[:, :, None, :] * second_weight[:, None, :, :]).reshape(n_policies, -1, n_hidden)
    per_policy = th.bmm(paths, mask).view(n_policies, -1, n_actions, mask.shape[-1])
    return (per_policy * grad[:, None]).sum(dim=(0, 2))
