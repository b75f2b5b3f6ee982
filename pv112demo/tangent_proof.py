"""The slide's argument for the normal matrix, with a tangent: why normals need (M^-1)^T.

A tangent t of the surface and its normal n are perpendicular, t . n = 0. The model matrix M
moves the surface, so its tangent becomes M t. The normal must stay perpendicular to it:

- by M itself, M t . M n = t^T M^T M n, which is 0 only when M^T M is a multiple of the
  identity (rotations, uniform scales): after glScalef(2, 0.5, 1) it is not;
- by the inverse transpose, M t . (M^-1)^T n = t^T M^T M^-T n = t^T n = 0 for every M.

Pure and headless: the vectors come from the core's own matrices
(:func:`pv112demo.transforms.model_matrix`, :func:`pv112demo.normals.normal_matrix`), never a
second copy of them; :mod:`pv112demo.ui.tangent_view` draws what this computes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pv112demo.normals import normal_matrix
from pv112demo.scene import Model
from pv112demo.transforms import model_matrix

#: The model-space normal and tangent drawn: the surface at 45 degrees between x and y (a
#: sphere's point there), where a scale of x against y turns M n furthest from the truth.
NORMAL = (1.0, 1.0, 0.0)
TANGENT = (-1.0, 1.0, 0.0)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    """The angle between two vectors, in degrees."""
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


@dataclass(frozen=True)
class TangentProof:
    """A tangent and a normal before and after the model matrix.

    Attributes:
        t: The tangent, model space (unit).
        n: The normal, model space (unit), perpendicular to ``t``.
        mt: M t, the tangent moved with the surface (M's upper 3x3).
        mn: M n, the normal by M itself (the mistake).
        nn: (M^-1)^T n, the normal by the normal matrix.
    """

    t: np.ndarray
    n: np.ndarray
    mt: np.ndarray
    mn: np.ndarray
    nn: np.ndarray

    @property
    def t_dot_n(self) -> float:
        """The tangent . the normal, t . n (0: the normal is perpendicular to the surface)."""
        return float(np.dot(self.t, self.n))

    @property
    def mt_dot_mn(self) -> float:
        """M t . M n: not 0 after a non-uniform scale."""
        return float(np.dot(self.mt, self.mn))

    @property
    def mt_dot_nn(self) -> float:
        """M t . (M^-1)^T n: 0 for every invertible M (t^T n)."""
        return float(np.dot(self.mt, self.nn))


def tangent_proof(model: Model, normal=NORMAL, tangent=TANGENT) -> TangentProof:
    """The argument's vectors for ``model``'s matrix M (T R S).

    Args:
        model: The scene's model (its translation, orientation and scale).
        normal: The model-space normal (normalized here).
        tangent: A model-space tangent perpendicular to it (normalized here).

    Raises:
        SingularMatrixError: M is singular (a zero scale).
    """
    m = model_matrix(model)
    t, n = _unit(tangent), _unit(normal)
    m3 = m[:3, :3]
    return TangentProof(t=t, n=n, mt=m3 @ t, mn=m3 @ n, nn=normal_matrix(m) @ n)


def number(x: float) -> str:
    """A dot product as drawn: three decimals, no "-0.000"."""
    text = f"{x:.3f}"
    return "0.000" if text == "-0.000" else text
