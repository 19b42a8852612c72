"""The LSTM over sparse inputs: its input product from the input's nonzero entries only.

The agent input is ~97% zeros (about 27 of its 837 values are set on the test task: one
plane per occupied cell, the carried block, the previous action and a few fields), yet a dense
input product ``x @ W_ih.T`` costs all 837 columns, and it is most of the LSTM's arithmetic.
Here the product is an ``embedding_bag`` over the nonzero entries (their values as weights)
and its weight gradient a sparse-dense ``mm``; the recurrence then runs step by step from those
gates (``lstm_step``). Same function as ``nn.LSTM`` (PyTorch's gate order and biases): the sums
are taken in another order, so results agree to float rounding (``tests/test_sparse_input.py``).
The rollout step and the pass over whole episodes share this arithmetic, so the pass reproduces
the rollout's embeddings bit for bit.
"""

import torch
import torch.nn.functional as F
from torch import nn


class SparseInputProduct(torch.autograd.Function):
    """``x @ table`` for a ``[N, D]`` ``x`` that is mostly zeros and a contiguous ``[D, G]`` table."""

    @staticmethod
    def forward(ctx, x: torch.Tensor, table: torch.Tensor) -> torch.Tensor:
        rows, cols = x.nonzero(as_tuple=True)
        values = x[rows, cols]
        offsets = torch.zeros(x.shape[0], dtype=torch.long, device=x.device)
        offsets[1:] = torch.bincount(rows, minlength=x.shape[0]).cumsum(0)[:-1]
        ctx.save_for_backward(table, rows, cols, values)
        ctx.n_rows = x.shape[0]
        return F.embedding_bag(cols, table, offsets, mode="sum", per_sample_weights=values)

    @staticmethod
    def backward(ctx, grad: torch.Tensor):
        table, rows, cols, values = ctx.saved_tensors
        grad_x = grad @ table.t() if ctx.needs_input_grad[0] else None
        grad_table = None
        if ctx.needs_input_grad[1]:  # x.T @ grad, with x.T as a sparse matrix: ~5x faster than dense
            sparse_t = torch.sparse_coo_tensor(
                torch.stack([cols, rows]), values, (table.shape[0], ctx.n_rows), check_invariants=False
            )  # valid: from nonzero()
            grad_table = torch.sparse.mm(sparse_t, grad.contiguous())
        return grad_x, grad_table


def input_table(lstm: nn.LSTM) -> torch.Tensor:
    """``W_ih.T``, contiguous: ``embedding_bag``'s fast kernel needs a contiguous table (a strided one is
    ~5x slower). Made once per episode; differentiable."""
    return lstm.weight_ih_l0.t().contiguous()


def input_gates(lstm: nn.LSTM, x: torch.Tensor, table: torch.Tensor | None = None) -> torch.Tensor:
    """``x @ W_ih.T + b_ih + b_hh`` over the last dimension of ``x``, from its nonzero entries
    (``table``: ``input_table(lstm)``, if already made)."""
    flat = x.reshape(-1, x.shape[-1])
    table = input_table(lstm) if table is None else table
    gates = SparseInputProduct.apply(flat, table) + (lstm.bias_ih_l0 + lstm.bias_hh_l0)
    return gates.view(*x.shape[:-1], gates.shape[-1])


def lstm_step(lstm: nn.LSTM, gates_x: torch.Tensor, h: torch.Tensor, c: torch.Tensor):
    """One LSTM step from its ``[B, 4H]`` input gates and ``[B, H]`` state; returns ``(h, c)``."""
    gates = torch.addmm(gates_x, h, lstm.weight_hh_l0.t())
    i, f, g, o = gates.chunk(4, 1)
    c = torch.sigmoid(f) * c + torch.sigmoid(i) * torch.tanh(g)
    return torch.sigmoid(o) * torch.tanh(c), c


def sparse_lstm(lstm: nn.LSTM, x: torch.Tensor) -> torch.Tensor:
    """``lstm(x)[0]`` for ``[B, T, D]`` batch-first episodes from a zero state, via ``input_gates``."""
    if lstm.num_layers != 1 or lstm.bidirectional or lstm.proj_size or not lstm.batch_first:
        raise ValueError("sparse_lstm runs one batch-first, unidirectional layer without projection")
    batch = x.shape[0]
    h = c = torch.zeros(batch, lstm.hidden_size, device=x.device, dtype=x.dtype)
    outputs = []
    for gates_x in input_gates(lstm, x).unbind(1):  # unbind: one backward node, not T selects
        h, c = lstm_step(lstm, gates_x, h, c)
        outputs.append(h)
    return torch.stack(outputs, dim=1)
