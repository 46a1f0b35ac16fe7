"""Second-order refinement of a design solution whose criterion is a quadratic of the paths.

With the joint paths free, Q (``q_paper``) has saddle points on the closure:
the ``exact`` tracker's least-displacement paths of a symmetric design are
one (the gradient along the limbs' self-motion vanishes there, and the
curvature along it is negative, about -1e-7 rad^2/s^4 per rad^2, where Q
itself is about 1e-9). IPOPT's Hessian regularisation, sized in its own
scaling, swamps such a curvature, so from those paths it either stops on the
spot (``Error_In_Step_Computation``) or escapes, depending on the last
digits of its start; and where it escapes it stops short of the optimum.

This refinement works in the closure's tangent space instead. At each step:

1. the null space Z of the closure's Jacobian, built block by block (one
   block per limb and path point, plus a column per free parameter), so it
   costs milliseconds;
2. the multipliers of the closure by least squares, and the reduced Hessian
   of the Lagrangian ``Z^T (H + sum_i lambda_i grad^2 c_i) Z`` with its
   eigenvalues;
3. where an eigenvalue is negative, a step along its eigenvector (both signs
   tried, lengths doubling while Q falls); otherwise the Newton step on the
   positive eigenvalues (the directions of zero curvature, paths whose
   accelerations change by a constant, are left alone);
4. the step taken back onto the closure by minimum-norm Gauss-Newton
   corrections of the joint values, and kept only when it lowers Q.

Parameters at a bound stay there unless the reduced gradient pulls them
inside. Where a joint sits at its limit or a margin or moving-limit row is
active, the refinement stops: it handles the closure and the parameters'
bounds only. The linear algebra is NumPy and SciPy on blocks of a few
hundred rows. CasADi's own SQP method (``sqpmethod`` with ``qrqp``), tried
from the same points, stopped at once with a search direction too small.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import splu

from dualarm_opt.arrays import FloatArray

#: Steps at most.
MAX_STEPS = 60
#: A step is kept only when it lowers Q by more than this fraction of Q.
MIN_DECREASE = 1e-12
#: Largest closure residual (scaled, as in the NLP) a refined point may have.
RESIDUAL_TOL = 1e-13
#: A start whose residual exceeds this (IPOPT's constraint tolerance) is left as it is.
START_TOL = 1e-12
#: Eigenvalues of the reduced Hessian within this fraction of the largest count as zero.
ZERO_CURVATURE = 1e-13
#: Distance [rad], [mm] under which a variable or a row counts as at its bound.
ACTIVE_TOL = 1e-12
#: First length of a step along a direction of negative curvature (unit reduced coordinates).
ESCAPE_STEP = 1e-4


@dataclass(frozen=True)
class Refined:
    """What the refinement did.

    Attributes
    ----------
    design
        The refined ``[p; vec(q)]``.
    objective
        Q there.
    steps
        Steps taken (0 when none lowered Q).
    """

    design: FloatArray
    objective: float
    steps: int


class Refiner:
    """The refinement of one design problem, its derivative functions built once.

    Parameters
    ----------
    value
        The criterion of ``[p; vec(q)]``, quadratic in it.
    rows
        The constraint rows of ``[p; vec(q)]`` (closure, margin bound, moving limits).
    rows_lower, rows_upper
        Their bounds (equal for the closure rows).
    n_parameters
        How many leading entries are design parameters.
    """

    def __init__(self, value: ca.Function, rows: ca.Function, rows_lower: FloatArray,
                 rows_upper: FloatArray, n_parameters: int) -> None:
        z = ca.SX.sym("z", value.size1_in(0))
        multipliers = ca.SX.sym("lambda", rows.size1_out(0))
        hessian, gradient = ca.hessian(value(z), z)
        constraints = rows(z)
        self._terms_function = ca.Function("refine_terms", [z], [
            gradient, constraints, ca.jacobian(constraints, z)])
        self._curvature = ca.Function("constraint_curvature", [z, multipliers], [
            ca.hessian(ca.dot(multipliers, constraints), z)[0]])
        self._hessian = _sparse(ca.Function("h", [z], [hessian])(np.zeros(z.numel())))
        self._value = value
        self._lower, self._upper = np.asarray(rows_lower), np.asarray(rows_upper)
        self._equal = self._lower == self._upper
        self._n_p = n_parameters

    def closes(self, design: FloatArray) -> bool:
        """Whether ``design`` meets the closure and inequality rows within :data:`START_TOL`."""
        return self._violation(np.asarray(design, dtype=float)) <= START_TOL

    def refine(self, design: FloatArray, lower: FloatArray, upper: FloatArray) -> Refined:
        """Refine a closing ``design`` within the variable bounds ``lower``, ``upper``.

        A design that does not close (:meth:`closes`) is returned as it is.
        """
        z = np.asarray(design, dtype=float).copy()
        best = float(self._value(z))
        steps = 0
        if not (self.closes(z) and np.isfinite(best)):
            return Refined(z, best, steps)
        for _ in range(MAX_STEPS):
            candidate = self._step(z, lower, upper)
            if candidate is None:
                break
            value = float(self._value(candidate))
            if not value < best - MIN_DECREASE * abs(best):
                break
            z, best, steps = candidate, value, steps + 1
        return Refined(z, best, steps)

    # ----------------------------------------------------------- one step
    def _terms(self, z: FloatArray) -> tuple[FloatArray, FloatArray, sp.csc_matrix]:
        gradient, rows, jacobian = self._terms_function(z)
        return (np.asarray(gradient, dtype=float).ravel(), np.asarray(rows, dtype=float).ravel(),
                _sparse(jacobian))

    def _violation(self, z: FloatArray) -> float:
        rows = np.asarray(self._terms_function(z)[1], dtype=float).ravel()
        excess = np.maximum(self._lower - rows, rows - self._upper)
        return float(np.max(excess, initial=0.0))

    def _step(self, z: FloatArray, lower: FloatArray, upper: FloatArray) -> FloatArray | None:
        """The next point, or None when no step lowers Q (or a limit or bound row is active)."""
        gradient, rows, jacobian = self._terms(z)
        touching = ~self._equal & ((rows - self._lower <= ACTIVE_TOL)
                                   | (self._upper - rows <= ACTIVE_TOL))
        at_lower, at_upper = z - lower <= ACTIVE_TOL, upper - z <= ACTIVE_TOL
        if touching.any() or (at_lower | at_upper)[self._n_p:].any():
            return None
        closure = jacobian[np.flatnonzero(self._equal)]
        multipliers = np.zeros(len(rows))
        multipliers[self._equal] = _least_squares_multipliers(closure, gradient)
        hessian = self._hessian + _sparse(self._curvature(z, multipliers))
        null, motions = self._tangent(closure)
        slopes = motions.T @ gradient  # dQ/dp_i along the closure
        held = (at_lower[: self._n_p] & (slopes >= 0)) | (at_upper[: self._n_p] & (slopes <= 0))
        basis = sp.hstack([null, motions[:, np.flatnonzero(~held)]]).tocsc()
        if basis.shape[1] == 0:
            return None
        reduced_gradient = basis.T @ gradient
        reduced = (basis.T @ (hessian @ basis)).toarray()
        eigenvalues, vectors = np.linalg.eigh((reduced + reduced.T) / 2)
        scale = max(float(np.abs(eigenvalues).max(initial=0.0)), np.finfo(float).tiny)
        if eigenvalues[0] < -ZERO_CURVATURE * scale:
            return self._escape(z, basis @ vectors[:, 0], lower, upper)
        positive = eigenvalues > ZERO_CURVATURE * scale
        components = vectors[:, positive].T @ reduced_gradient
        direction = basis @ (-(vectors[:, positive] @ (components / eigenvalues[positive])))
        return self._line_search(z, direction, lower, upper)

    def _tangent(self, closure: sp.csc_matrix) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """The closure's tangent space: its null space, and each parameter's closing motion.

        The null space holds the parameters; a parameter's motion keeps the
        chain closed as it moves. The joint block of the closure's Jacobian splits into independent
        blocks (a limb at a point); each block's null space comes from its
        SVD. A parameter's column is its unit step with the minimum-norm
        joint motion that cancels it, block by block. Returns (n_z, k) and (n_z, n_p).
        """
        n_p, a_q = self._n_p, closure[:, self._n_p:].tocsr()
        n_q = a_q.shape[1]
        a_p = closure[:, :n_p].toarray()
        null = []
        motions = np.zeros((n_p + n_q, n_p))
        motions[:n_p] = np.eye(n_p)
        for rows_b, cols_b in _blocks(a_q):
            block = a_q[rows_b][:, cols_b].toarray()
            if rows_b.size == 0:  # joints no closure row involves move freely
                vt, rank = np.eye(cols_b.size), 0
            else:
                _, sigma, vt = np.linalg.svd(block)
                rank = int(np.sum(sigma > 1e-12 * max(float(sigma.max(initial=0.0)), 1.0)))
            for v in vt[rank:]:
                column = np.zeros(n_p + n_q)
                column[n_p + cols_b] = v
                null.append(column)
            motions[n_p + cols_b] -= np.linalg.pinv(block) @ a_p[rows_b]
        null_matrix = np.array(null).T if null else np.zeros((n_p + n_q, 0))
        return sp.csc_matrix(null_matrix), sp.csc_matrix(motions)

    def _escape(self, z: FloatArray, direction: FloatArray, lower: FloatArray,
                upper: FloatArray) -> FloatArray | None:
        """The best point along +- a direction of negative curvature, lengths doubling."""
        start = float(self._value(z))
        best, best_value = None, start
        for sign in (1.0, -1.0):
            length = ESCAPE_STEP
            while length < 1.0:
                candidate = self._correct(z + sign * length * direction, lower, upper)
                value = float(self._value(candidate)) if candidate is not None else np.inf
                if not value < best_value:
                    break
                best, best_value = candidate, value
                length *= 2
        return best

    def _line_search(self, z: FloatArray, direction: FloatArray, lower: FloatArray,
                     upper: FloatArray) -> FloatArray | None:
        """The longest step (halved up to 10 times) that, corrected, closes and lowers Q."""
        start = float(self._value(z))
        alpha = min(1.0, _room(z, direction, lower, upper))
        for _ in range(10):
            candidate = self._correct(z + alpha * direction, lower, upper)
            if candidate is not None and float(self._value(candidate)) < start:
                return candidate
            alpha /= 2
        return None

    def _correct(self, z: FloatArray, lower: FloatArray, upper: FloatArray) -> FloatArray | None:
        """Minimum-norm Gauss-Newton corrections of the joint values back onto the closure.

        None when they do not close the chain within :data:`RESIDUAL_TOL` or
        leave the bounds.
        """
        z = z.copy()
        if np.any(z < lower) or np.any(z > upper):
            return None
        equal = np.flatnonzero(self._equal)
        for _ in range(8):
            _, rows, jacobian = self._terms(z)
            residual = rows[equal] - self._lower[equal]
            if np.max(np.abs(residual), initial=0.0) <= RESIDUAL_TOL / 10:
                break
            a = jacobian[equal][:, self._n_p:]
            try:
                z[self._n_p:] -= a.T @ splu((a @ a.T).tocsc()).solve(residual)
            except RuntimeError:  # singular: the chain is at a singular configuration
                return None
        inside = np.all(z >= lower) and np.all(z <= upper)
        return z if inside and self._violation(z) <= RESIDUAL_TOL else None


def _least_squares_multipliers(closure: sp.csc_matrix, gradient: FloatArray) -> FloatArray:
    """The closure's multipliers: the least-squares solution of ``A^T lambda = -grad Q``."""
    normal = (closure @ closure.T).tocsc()
    return np.asarray(splu(normal).solve(-(closure @ gradient)), dtype=float)


def _blocks(matrix: sp.csr_matrix) -> list[tuple[np.ndarray, np.ndarray]]:
    """The independent blocks (rows, columns) of a sparse matrix (its bipartite components)."""
    n_rows = matrix.shape[0]
    graph = sp.bmat([[None, matrix], [matrix.T, None]], format="csr")
    _, labels = connected_components(graph, directed=False)
    row_labels, col_labels = labels[:n_rows], labels[n_rows:]
    return [(np.flatnonzero(row_labels == k), np.flatnonzero(col_labels == k))
            for k in np.unique(col_labels)]


def _room(z: FloatArray, direction: FloatArray, lower: FloatArray, upper: FloatArray) -> float:
    """The largest step along ``direction`` that stays within the bounds."""
    with np.errstate(divide="ignore", invalid="ignore"):
        limits = np.where(direction > 0, (upper - z) / direction,
                          np.where(direction < 0, (lower - z) / direction, np.inf))
    return float(np.min(limits, initial=np.inf))


def _sparse(matrix: ca.DM) -> sp.csc_matrix:
    """A CasADi matrix as a SciPy CSC matrix (CasADi stores column-compressed too)."""
    sparsity = matrix.sparsity()
    return sp.csc_matrix((np.asarray(matrix.nonzeros(), dtype=float), sparsity.row(),
                          sparsity.colind()), shape=matrix.shape)
