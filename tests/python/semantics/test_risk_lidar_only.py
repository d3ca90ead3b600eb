"""Issue 15: no cell that only the LIDAR saw reads as free (risk_cost 0) unless the prior says the
hazards are absent. A small simulated drive (seed 7, 3 frames) in fusion mode risk with the oracle."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.semantics.risk import RiskFusion
from small_risk_drive import small_risk_drive


def cvar(masses: list[tuple[float, float]], tail: float) -> float:
    """CVaR of (cost, mass) atoms: the mean of the worst ``tail`` of the mass, by hand."""
    taken, total = 0.0, 0.0
    for cost, mass in sorted(masses, reverse=True):
        take = min(mass, tail - taken)
        taken, total = taken + take, total + take * cost
        if taken >= tail:
            break
    return total / tail


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    return small_risk_drive(tmp_path_factory.mktemp("lidar_only") / "seq", seed=7)


def lidar_only(grid, evidence) -> np.ndarray:
    total = sum(np.nan_to_num(np.array(evidence[n]), nan=0.0) for n in evidence.layers if n.startswith("semantic_count_"))
    return np.isfinite(np.array(grid["elevation"])) & (total <= 0)


def test_no_lidar_only_cell_is_free_with_the_shipped_prior(drive):
    grid, evidence, fusion = drive
    only = lidar_only(grid, evidence)
    risk = np.array(grid["risk_cost"])
    # unknown stays unknown: NaN exactly where the geometric lethal probability or the safe cost is
    # (sparse cells at the edge of a 3-frame map), unless the cell is surely lethal (P_g = 1)
    p_geo = np.array(grid["geometric_lethal_probability"])
    unknown = np.isnan(p_geo) | (np.isnan(np.array(grid["geometric_safe_cost"])) & (p_geo != 1.0))
    np.testing.assert_array_equal(np.isnan(risk[only]), unknown[only])
    risk = risk[only & np.isfinite(risk)]
    assert risk.size > 10000
    # the cheapest a LIDAR-only cell can be: flat (P_g = 0, g = 0), priced by the least hazardous slope
    # bin's prior alone: atoms (1, lethal mass) and (a t_k, p_k), CVaR at 0.9
    a = fusion.semantic_weight
    floors = []
    for prior in fusion.slope_prior[1]:
        atoms = [(1.0 if c >= 1.0 else a * c, p) for c, p in zip(fusion.class_costs, prior) if p > 0]
        floors.append(cvar(atoms, 1.0 - fusion.cvar_alpha))
    assert min(floors) > 0.15  # the 1-3 deg bin: 0.76 % lethal + the next 9.2 % of mass (mud, grass): 0.193
    assert risk.min() >= min(floors) - 1e-5
    assert (risk > 0).all()


def test_a_prior_without_hazards_lets_flat_lidar_only_ground_be_cheap(drive):
    grid, evidence, fusion = drive
    calm = RiskFusion(fusion.cost_table, prior={"asphalt": 1.0}, cvar_alpha=0.9, geometry=fusion.geometry,
                      sigma_factor=fusion.sigma_factor)
    calm.compute(grid, evidence)
    only = lidar_only(grid, evidence) & np.isfinite(np.array(grid["risk_cost"]))
    p_geo = np.array(grid["geometric_lethal_probability"])[only]
    known = np.isfinite(p_geo)
    # no class hazard: the lethal mass is the geometric one alone, and flat ground costs a * 0.05
    np.testing.assert_allclose(np.array(grid["traversable_probability"])[only][known], 1.0 - p_geo[known], atol=1e-6)
    flat = known & (p_geo == 0.0) & (np.array(grid["geometric_safe_cost"])[only] == 0.0)
    if flat.any():
        np.testing.assert_allclose(np.array(grid["risk_cost"])[only][flat], 0.5 * 0.05, atol=1e-6)
    assert np.nanmin(np.array(grid["risk_cost"])[only]) < min(0.2, 1.0)
