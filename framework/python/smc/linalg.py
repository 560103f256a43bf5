"""The linear algebra of control design, NumPy in and out.

care(A, B, Q, R)         stabilizing solution of the continuous algebraic Riccati equation
dare(A, B, Q, R, N=None) stabilizing solution of the discrete algebraic Riccati equation
lyap(A, Q)               A X + X A^T + Q = 0 (MATLAB's convention)
sylvester(A, B, C)       A X + X B = C
place(A, B, poles)       robust pole placement: eig(A - B K) = poles
regular_form(A, B)       the orthogonal T with T B = [0; B2], and T A T^T in blocks
expm(A)                  the matrix exponential (scaling and squaring, Pade)
c2d(A, B, T)             exact zero-order-hold discretization: Phi, Gamma
care_residual, dare_residual, lyap_residual   normalized residuals, to check a solution
"""
from ._smc.linalg import (CareSolution, DareSolution, PlaceResult, RegularForm, SampledModel, c2d,
                          care, care_residual, dare, dare_residual, expm, lyap, lyap_residual,
                          place, regular_form, sylvester)

__all__ = ["care", "care_residual", "dare", "dare_residual", "lyap", "lyap_residual", "sylvester",
           "place", "regular_form", "expm", "c2d", "CareSolution", "DareSolution", "PlaceResult",
           "RegularForm", "SampledModel"]
