"""Every kernel integrates to 1, has an odd derivative that matches dW/dx."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from solver.kernels import KERNELS, w_dw


@pytest.mark.parametrize("name", sorted(KERNELS))
@pytest.mark.parametrize("h", [0.003, 1.0])
def test_kernel_integrates_to_one(name, h):
    kind, support = KERNELS[name]
    reach = (8.0 if math.isinf(support) else support) * h
    pts = [-h, 0.0, h] + ([-2 * h, 2 * h] if support >= 2 else [])
    total, err = quad(lambda x: w_dw(kind, x, h)[0], -reach, reach, points=pts, limit=200)
    assert total == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_kernel_derivative_is_odd_and_consistent(name):
    kind, _ = KERNELS[name]
    h = 0.7
    xs = np.linspace(0.013, 2.9 * h, 97)
    for x in xs:
        w_p, dw_p = w_dw(kind, x, h)
        w_m, dw_m = w_dw(kind, -x, h)
        assert w_p == pytest.approx(w_m, abs=1e-15)
        assert dw_p == pytest.approx(-dw_m, abs=1e-15)
        eps = 1e-6
        if abs(x - 3 * h) > 1e-3:  # the truncated Gaussian jumps at 3h
            fd = (w_dw(kind, x + eps, h)[0] - w_dw(kind, x - eps, h)[0]) / (2 * eps)
            assert dw_p == pytest.approx(fd, abs=1e-6)
    assert w_dw(kind, 0.0, h)[1] == 0.0


def test_gaussian_is_paper_eq_11():
    h = 0.003
    for x in (0.0, 0.001, -0.004):
        assert w_dw(0, x, h)[0] == pytest.approx(math.exp(-(x / h) ** 2) / (h * math.sqrt(math.pi)), rel=1e-14)
