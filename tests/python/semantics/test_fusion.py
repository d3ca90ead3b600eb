"""fuse_costs (eq. 5): hand-computed costs, lethal override, unknown policies, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav import fuse_costs

NAN = np.nan


def test_hand_computed_weighted_sum():
    semantic = np.array([0.1, 0.8, 0.5, 0.0], dtype=np.float32)
    geometric = np.array([0.3, 0.2, 0.5, 0.9], dtype=np.float32)
    # alpha 0.7, beta 0.3: 0.07 + 0.09 = 0.16; 0.56 + 0.06 = 0.62; 0.5; 0.27
    np.testing.assert_allclose(fuse_costs(semantic, geometric, 0.7, 0.3), [0.16, 0.62, 0.5, 0.27], atol=1e-6)
    # Weights are normalised: (7, 3) is the same as (0.7, 0.3); (2, 0) is the semantic cost alone.
    np.testing.assert_allclose(fuse_costs(semantic, geometric, 7, 3), [0.16, 0.62, 0.5, 0.27], atol=1e-6)
    np.testing.assert_allclose(fuse_costs(semantic, geometric, 2, 0), semantic)
    assert fuse_costs(semantic, geometric).dtype == np.float32


def test_lethal_wins_whatever_the_weights():
    semantic = np.array([1.0, 0.1, 1.0, NAN, 0.2], dtype=np.float32)
    geometric = np.array([0.0, 1.0, NAN, 1.0, 0.4], dtype=np.float32)
    fused = fuse_costs(semantic, geometric, 0.5, 0.5, one_known="unknown")
    np.testing.assert_allclose(fused, [1.0, 1.0, 1.0, 1.0, 0.3], atol=1e-6)
    # A lower lethal threshold: 0.9 on either side is lethal.
    np.testing.assert_allclose(fuse_costs(np.float32([0.9]), np.float32([0.0]), lethal=0.9), [1.0])


def test_one_known_policies():
    semantic = np.array([[0.4, NAN], [NAN, 0.2]], dtype=np.float32)
    geometric = np.array([[NAN, 0.6], [NAN, 0.0]], dtype=np.float32)
    used = fuse_costs(semantic, geometric, 0.5, 0.5)
    np.testing.assert_allclose(used, [[0.4, 0.6], [NAN, 0.1]], atol=1e-6)
    unknown = fuse_costs(semantic, geometric, 0.5, 0.5, one_known="unknown")
    np.testing.assert_allclose(unknown, [[NAN, NAN], [NAN, 0.1]], atol=1e-6)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"alpha": -0.1}, ValueError, "alpha must be finite and >= 0"),
        ({"beta": float("inf")}, ValueError, "beta must be finite"),
        ({"alpha": 0.0, "beta": 0.0}, ValueError, "alpha \\+ beta must be > 0"),
        ({"alpha": "0.5"}, TypeError, "alpha must be a number"),
        ({"one_known": "guess"}, ValueError, "one_known must be one of"),
        ({"lethal": 0.0}, ValueError, "lethal must lie in"),
    ],
)
def test_refuses_bad_parameters(kwargs, error, message):
    with pytest.raises(error, match=message):
        fuse_costs(np.zeros(2, np.float32), np.zeros(2, np.float32), **kwargs)


def test_refuses_bad_arrays():
    with pytest.raises(ValueError, match="same shape"):
        fuse_costs(np.zeros(2, np.float32), np.zeros(3, np.float32))
    with pytest.raises(ValueError, match=r"semantic_cost must hold costs in \[0, 1\]"):
        fuse_costs(np.float32([1.2]), np.float32([0.0]))
    with pytest.raises(ValueError, match="geometric_cost"):
        fuse_costs(np.float32([0.2]), np.float32([np.inf]))
    with pytest.raises(TypeError, match="float array"):
        fuse_costs(np.array([0, 1]), np.float32([0.0, 0.0]))
