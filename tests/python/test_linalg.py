"""smc.linalg against SciPy (when installed), Octave's numbers in tests/data, and residuals."""
import numpy as np
import pytest

import smc

try:
    import scipy.linalg
    import scipy.signal
except ImportError:  # SciPy is optional: the residual and reference checks still run.
    scipy = None

needs_scipy = pytest.mark.skipif(scipy is None, reason="SciPy is not installed")


def controllable(es_plants, full_rank_B=False):
    """(name, A, B) of each plant of the corpus whose (A, B) is controllable (and B of full
    column rank when asked): the systems every solver must handle."""
    for name, plant in es_plants.items():
        A = np.array(plant["A"], float)
        B = np.array(plant["B"], float).reshape(len(A), -1)  # One input: a flat list.
        n = len(A)
        reach = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(n)])
        if np.linalg.matrix_rank(reach) < n:
            continue
        if full_rank_B and np.linalg.matrix_rank(B) < B.shape[1]:
            continue
        yield name, A, B


def test_care_solves_its_equation_on_every_es_plant(es_plants):
    solved = 0
    for name, A, B in controllable(es_plants):
        n, m = B.shape
        Q, R = np.eye(n), np.eye(m)
        s = smc.linalg.care(A, B, Q, R)
        residual = A.T @ s.X + s.X @ A - s.X @ B @ np.linalg.solve(R, B.T) @ s.X + Q
        scale = np.linalg.norm(Q) + 2 * np.linalg.norm(A) * np.linalg.norm(s.X) + \
            np.linalg.norm(B @ B.T) * np.linalg.norm(s.X) ** 2
        assert np.linalg.norm(residual) / scale < 1e-12, name
        assert s.residual == pytest.approx(smc.linalg.care_residual(A, B, Q, R, s.X))
        np.testing.assert_allclose(s.X, s.X.T, atol=1e-12 * np.abs(s.X).max())
        assert np.all(np.linalg.eigvals(A - B @ s.K).real < 0), name  # Stabilizing.
        np.testing.assert_allclose(s.K, np.linalg.solve(R, B.T @ s.X), rtol=1e-10, atol=1e-12)
        solved += 1
    assert solved >= 5


@needs_scipy
def test_care_matches_scipy_on_every_es_plant(es_plants):
    for name, A, B in controllable(es_plants):
        Q, R = np.eye(A.shape[0]), 2.0 * np.eye(B.shape[1])
        X = smc.linalg.care(A, B, Q, R).X
        reference = scipy.linalg.solve_continuous_are(A, B, Q, R)
        np.testing.assert_allclose(X, reference, rtol=1e-8, atol=1e-10 * np.abs(reference).max(),
                                   err_msg=name)


def test_care_of_the_reduced_aircraft_matches_octave(aircraft_reference):
    # The LQR surface of example 2 (Q = I_8): the CARE of (A11, A12) built from Octave's own T.
    ref = aircraft_reference
    A, T = np.array(ref["A"]), np.array(ref["example2"]["T"])
    Abar = T @ A @ T.T
    A11, A12 = Abar[:6, :6], Abar[:6, 6:]
    X = smc.linalg.care(A11, A12, np.eye(6), np.eye(2)).X
    np.testing.assert_allclose(X, np.array(ref["example2"]["riccati_P"]), rtol=1e-9, atol=1e-11)


def test_lyap_and_sylvester_residuals(es_plants):
    rng = np.random.default_rng(7)
    for name, plant in es_plants.items():
        A = np.array(plant["A"], float)
        A = A - (np.abs(np.linalg.eigvals(A).real).max() + 1.0) * np.eye(len(A))  # Hurwitz.
        Q = rng.standard_normal(A.shape)
        Q = Q @ Q.T
        X = smc.linalg.lyap(A, Q)
        assert np.linalg.norm(A @ X + X @ A.T + Q) / (
            2 * np.linalg.norm(A) * np.linalg.norm(X) + np.linalg.norm(Q)) < 1e-13, name
        assert smc.linalg.lyap_residual(A, Q, X) < 1e-13
        C = rng.standard_normal(A.shape)
        Y = smc.linalg.sylvester(A, A.T, C)
        np.testing.assert_allclose(A @ Y + Y @ A.T, C, atol=1e-9 * np.abs(C).max())
        if scipy is not None:
            np.testing.assert_allclose(X, scipy.linalg.solve_continuous_lyapunov(A, -Q),
                                       rtol=1e-8, atol=1e-10 * np.abs(X).max(), err_msg=name)


def test_lyap_of_the_papers_lambda3_matches_octave(aircraft_reference):
    ex = aircraft_reference["example2"]
    Lambda = np.diag(ex["lambda3_star"])
    P1 = smc.linalg.lyap(Lambda.T, np.eye(2))
    np.testing.assert_allclose(P1, np.array(ex["P1"]), rtol=1e-14)


def test_place_reaches_the_requested_poles_on_every_es_plant(es_plants):
    placed = 0
    for name, A, B in controllable(es_plants, full_rank_B=True):
        n, m = B.shape
        poles = -np.arange(1.0, n + 1.0)
        r = smc.linalg.place(A, B, poles)
        achieved = np.sort_complex(np.linalg.eigvals(A - B @ r.K))
        np.testing.assert_allclose(achieved, np.sort_complex(poles.astype(complex)), rtol=1e-6,
                                   atol=1e-6, err_msg=name)
        assert r.max_pole_error < 1e-6
        placed += 1
    assert placed >= 5


@needs_scipy
def test_place_matches_scipy(es_plants):
    for name, A, B in controllable(es_plants, full_rank_B=True):
        n, m = B.shape
        poles = np.array([-1.0 - 1.0j, -1.0 + 1.0j] + [-2.0 - k for k in range(n - 2)])
        K = smc.linalg.place(A, B, poles).K
        theirs = scipy.signal.place_poles(A, B, poles).gain_matrix
        if m == 1:  # The single-input gain is unique.
            np.testing.assert_allclose(K, theirs, rtol=1e-6, atol=1e-8, err_msg=name)
        # Several inputs: the gain is not unique; the closed-loop poles are.
        for gain in (K, theirs):
            np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A - B @ gain)),
                                       np.sort_complex(poles), rtol=1e-6, atol=1e-6,
                                       err_msg=name)


def test_regular_form_identities(aircraft_reference):
    A, B = np.array(aircraft_reference["A"]), np.array(aircraft_reference["B"])
    rf = smc.linalg.regular_form(A, B)
    n, m = B.shape
    np.testing.assert_allclose(rf.T @ rf.T.T, np.eye(n), atol=1e-14)
    TB = rf.T @ B
    np.testing.assert_allclose(TB[: n - m], 0, atol=1e-14 * np.abs(B).max())
    np.testing.assert_allclose(TB[n - m:], rf.B2, atol=1e-14 * np.abs(B).max())
    Abar = rf.T @ A @ rf.T.T
    for block, part in ((rf.A11, Abar[: n - m, : n - m]), (rf.A12, Abar[: n - m, n - m:]),
                        (rf.A21, Abar[n - m:, : n - m]), (rf.A22, Abar[n - m:, n - m:])):
        np.testing.assert_allclose(block, part, atol=1e-12 * np.abs(A).max())
    # Octave's T differs at most by the signs of its rows (Householder choices): |T| agrees.
    np.testing.assert_allclose(np.abs(rf.T), np.abs(np.array(aircraft_reference["example2"]["T"])),
                               atol=1e-12)


def test_bad_matrices_raise_invalid_argument():
    with pytest.raises(smc.InvalidArgument, match="size|rows|square"):
        smc.linalg.care(np.eye(3), np.eye(2), np.eye(3), np.eye(2))
    with pytest.raises(smc.InvalidArgument):
        smc.linalg.lyap(np.array([[np.nan, 0], [0, -1.0]]), np.eye(2))
    with pytest.raises(smc.InvalidArgument, match="rank"):
        smc.linalg.regular_form(np.eye(3), np.zeros((3, 1)))
    with pytest.raises(smc.InvalidArgument, match="conjugate|pair"):
        smc.linalg.place(np.eye(2), np.eye(2), np.array([-1 + 1j, -2.0]))


def test_the_residuals_check_their_sizes():
    with pytest.raises(smc.InvalidArgument, match="X must be 2x2"):
        smc.linalg.lyap_residual(np.eye(2), np.eye(2), np.eye(3))
    with pytest.raises(smc.InvalidArgument, match="B must have 1 rows"):
        smc.linalg.care_residual(np.eye(1), np.ones((20000, 1)), np.eye(1), np.eye(1), np.eye(1))
    with pytest.raises(smc.InvalidArgument, match="X must be 2x2"):
        smc.linalg.care_residual(np.eye(2), np.eye(2), np.eye(2), np.eye(2), np.eye(1))


def test_c2d_and_dare_match_scipy(es_plants):
    import scipy.linalg
    import scipy.signal
    checked = 0
    for _, A, B in controllable(es_plants, full_rank_B=True):
        n, m = B.shape
        for T in (0.01, 0.1):
            Phi, Gamma, *_ = scipy.signal.cont2discrete((A, B, np.eye(n), np.zeros((n, m))), T)
            sampled = smc.linalg.c2d(A, B, T)
            assert np.allclose(sampled.Phi, Phi, rtol=1e-12, atol=1e-14 * np.abs(Phi).max())
            assert np.allclose(sampled.Gamma, Gamma, rtol=1e-11, atol=1e-14 * np.abs(Gamma).max())
            Q, R = np.eye(n), np.eye(m)
            s = smc.linalg.dare(sampled.Phi, sampled.Gamma, Q, R)
            X = scipy.linalg.solve_discrete_are(sampled.Phi, sampled.Gamma, Q, R)
            assert np.allclose(s.X, X, rtol=1e-8, atol=1e-10 * np.abs(X).max())
            assert np.all(np.abs(s.closed_loop_poles) < 1.0)
            assert s.residual == pytest.approx(
                smc.linalg.dare_residual(sampled.Phi, sampled.Gamma, Q, R, s.X))
            checked += 1
    assert checked >= 6
    assert np.allclose(smc.linalg.expm(np.array([[0.0, 1.0], [-1.0, 0.0]])),
                       [[np.cos(1), np.sin(1)], [-np.sin(1), np.cos(1)]], atol=1e-15)
