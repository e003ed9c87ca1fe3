"""Clarabel through cvxpy, with a parameterised problem's cone rows ordered in time linear in its size.

When cvxpy compiles a DPP problem (one with :class:`cvxpy.Parameter` data, :mod:`ueejam.dpp`)
it keeps a tensor that maps the parameters to the solver's matrix, of shape
(rows x (variables + 1), parameters + 1). Before a conic solver gets it, the rows of each
second-order cone are interleaved into the solver's order (t first, then x, cone by cone).
cvxpy 1.9 does this by a sparse product with a matrix whose column count is variables x
parameters: tens of millions for the subproblem at N = 400, a product that costs a few
seconds per cone constraint (20 s in all at N = 400, for a solve that takes 0.4 s).

Every one of these reorderings (zero, nonnegative and second-order cone rows) is a
signed permutation of the rows, so :class:`Clarabel` applies it to the tensor's
coordinates directly: the same tensor, entry for entry (tests/test_subproblem.py checks
it against cvxpy's own), in time proportional to its nonzeros. Other cones fall back to
cvxpy's code. It is Clarabel in every other respect, under a name of its own, as cvxpy
requires of a custom solver.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from cvxpy import settings as s
from cvxpy.constraints import SOC, NonNeg, Zero
from cvxpy.reductions.dcp2cone.cone_matrix_stuffing import ParamConeProg
from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL

#: cvxpy's name for the solver of :class:`Clarabel` (a custom solver needs a name of its own).
NAME = "UEEJAM_CLARABEL"


def cone_row_order(constraints) -> tuple[np.ndarray, np.ndarray] | None:
    """(destination row, sign) of every row of ``constraints`` in the solver's order; None for other cones.

    Zero rows are negated (cvxpy's A x + b == 0 becomes the solver's), nonnegative rows kept,
    and each second-order cone's rows (its t entries, then its x entries column by column)
    interleaved as t[0], x[:, 0], t[1], x[:, 1], ...
    """
    dest, sign, offset = [], [], 0
    for c in constraints:
        height = sum(arg.size for arg in c.args)
        rows = np.arange(height)
        if type(c) is Zero:
            dest.append(offset + rows)
            sign.append(-np.ones(height))
        elif type(c) is NonNeg:
            dest.append(offset + rows)
            sign.append(np.ones(height))
        elif type(c) is SOC and c.axis == 0:
            cones = c.args[0].size
            x_dim = c.args[1].shape[0] if c.args[1].shape else 1
            x = rows[cones:] - cones
            t_rows = rows[:cones] * (x_dim + 1)
            x_rows = (x // x_dim) * (x_dim + 1) + 1 + x % x_dim
            dest.append(offset + np.concatenate([t_rows, x_rows]))
            sign.append(np.ones(height))
        else:
            return None
        offset += height
    if not dest:
        return None
    return np.concatenate(dest).astype(np.int64), np.concatenate(sign)


def reorder_tensor(A, order: tuple[np.ndarray, np.ndarray]):
    """The tensor A (rows m (n + 1), parameters + 1) with each block of m rows reordered by ``order`` (COO)."""
    dest, sign = order
    m = dest.size
    coo = A.tocoo()
    row = coo.row.astype(np.int64)
    i, k = row % m, row // m
    return type(coo)((coo.data * sign[i], (dest[i] + m * k, coo.col.astype(np.int64))), shape=A.shape)


class Clarabel(CLARABEL):
    """cvxpy's Clarabel interface with :func:`cone_row_order` for the cone rows of a parameterised problem.

    It also drops the explicit zeros of the matrices it hands Clarabel: a parameterised
    problem keeps an entry for every coefficient a parameter could make nonzero (a
    velocity's y component on a straight east-west line, for instance), and Clarabel's
    factorisation orders its pivots by the stored pattern, so the zeros would make its
    rounding, and so its iterates, differ from those of the same problem written with
    constants.
    """

    def name(self) -> str:
        return NAME

    def __reduce__(self):
        # a pickled compiled problem (ueejam.compiled_store) names the one solver instance: cvxpy keys a
        # problem's compiled form by its solver object, and a copy would make it compile again
        return _solver, ()

    def solve_via_data(self, data, warm_start: bool, verbose: bool, solver_opts, solver_cache=None):
        data = dict(data)
        for key in (s.A, s.P):
            if key in data and sp.issparse(data[key]):
                matrix = data[key].copy()
                matrix.eliminate_zeros()
                data[key] = matrix
        return super().solve_via_data(data, warm_start, verbose, solver_opts, solver_cache)

    @classmethod
    def format_constraints(cls, problem, exp_cone_order):
        """cvxpy's formatted problem, its tensor's cone rows reordered by :func:`cone_row_order` (cvxpy's own
        method for other cones)."""
        order = cone_row_order(problem.constraints)
        if order is None:
            return super().format_constraints(problem, exp_cone_order)
        return ParamConeProg(  # as cvxpy's own method makes it, with the tensor reordered
            problem.q,
            problem.x,
            reorder_tensor(problem.A, order),
            problem.variables,
            problem.var_id_to_col,
            problem.constraints,
            problem.parameters,
            problem.param_id_to_col,
            P=problem.P,
            formatted=True,
            lower_bounds=problem.lower_bounds,
            upper_bounds=problem.upper_bounds,
            lb_tensor=problem.lb_tensor,
            ub_tensor=problem.ub_tensor,
            dir_cones=problem.dir_cones,
        )


#: The solver instance every solve of the library uses.
SOLVER = Clarabel()


def _solver() -> Clarabel:
    """:data:`SOLVER` (what a pickled :class:`Clarabel` loads as)."""
    return SOLVER
