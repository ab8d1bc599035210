"""Checks shared by the vehicle tests."""

import numpy as np
import pytest


def _rows_solve_the_eigenproblem(d, rows):
    """At ``rows`` of the vehicle diagram ``d``, the quasi-linear bogie at the wheelsets' own
    amplitudes has the eigenvalue j omega of the row (eigenvalues of A(V, Y), an independent
    route), and that eigenvector gives back the row's amplitude ratio Y_2 / Y_1."""
    Y = np.stack([d.coordinate_amplitude("y_1"), d.coordinate_amplitude("y_2")], -1)[rows]
    ev, vec = np.linalg.eig(d.model.state_matrix(d.speed[rows], Y))
    k = np.argmin(np.abs(ev - 1j * d.frequency[rows, None]), axis=-1)
    lam = ev[np.arange(rows.size), k]
    np.testing.assert_allclose(lam.imag, d.frequency[rows], rtol=1e-9)
    assert np.all(np.abs(lam.real) < 1e-9 * d.frequency[rows])
    states = d.vehicle.state_names
    v = vec[np.arange(rows.size), :, k]
    ratio = np.abs(v[:, states.index("y_2")] / v[:, states.index("y_1")])
    np.testing.assert_allclose(ratio, Y[:, 1] / Y[:, 0], rtol=1e-8)


@pytest.fixture(scope="session")
def rows_solve_the_eigenproblem():
    """:func:`_rows_solve_the_eigenproblem`, for the tests of this directory."""
    return _rows_solve_the_eigenproblem
