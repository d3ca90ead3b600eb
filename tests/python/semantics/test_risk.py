"""Risk fusion (semantics/risk.py, C++ risk_fusion.hpp) against hand-computed cost distributions.

Cost model (docs/risk.md): p_k = (c_k + s0 pi_k) / (sum c + s0); lethal mass P_g + (1 - P_g) sum_lethal p_k;
non-lethal atoms (1 - P_g) p_k at a t_k + b g; risk_cost = CVaR at cvar_alpha. Costs: grass 0.1, bush 0.8,
water 1.0 (lethal).
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav import GridMap
from hybridtrav.layers import (EXPECTED_COST, GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST, RISK_COST,
                               SEMANTIC_COST_STD, SEMANTIC_EXPECTED_COST, TRAVERSABLE_PROBABILITY,
                               semantic_count_layer)
from hybridtrav.semantics.risk import RiskFusion, load_class_prior

GRASS, WATER, BUSH = 3, 6, 19
FIFTY = sum(0.9**k for k in range(50))  # decayed count after 50 frames of the same class (decay 0.9)


def one_cell(counts: dict[int, float], p_geo: float = 0.0, safe: float = 0.0) -> GridMap:
    grid = GridMap(length=(1.0, 1.0), resolution=1.0, center=(0.5, 0.5))
    grid.add_layer("elevation", 0.0)
    grid.add_layer(GEOMETRIC_LETHAL_PROBABILITY, p_geo)
    grid.add_layer(GEOMETRIC_SAFE_COST, safe)
    for raw, count in counts.items():
        grid.add_layer(semantic_count_layer(raw), count)
    return grid


def cell(grid: GridMap, layer: str) -> float:
    return float(np.array(grid[layer])[0, 0])


HALF_WATER = {"grass": 0.5, "water": 0.5}


def test_seen_once_against_seen_fifty_times():
    fusion = RiskFusion(prior=HALF_WATER, prior_strength=1.0, cvar_alpha=0.9)
    once = fusion.compute(one_cell({GRASS: 1.0}))
    # p_grass = (1 + 0.5) / 2 = 0.75, p_water = 0.25; grass atom 0.5 * 0.1 + 0.5 * 0 = 0.05
    assert cell(once, TRAVERSABLE_PROBABILITY) == pytest.approx(0.75, abs=1e-6)
    assert cell(once, EXPECTED_COST) == pytest.approx(0.25 + 0.75 * 0.05, abs=1e-6)
    assert cell(once, RISK_COST) == pytest.approx(1.0)  # the worst 10 % lies inside the 25 % water mass
    assert cell(once, SEMANTIC_EXPECTED_COST) == pytest.approx(0.25 + 0.075, abs=1e-6)
    assert cell(once, SEMANTIC_COST_STD) == pytest.approx(np.sqrt(0.25 + 0.0075 - 0.325**2), abs=1e-6)
    fifty = fusion.compute(one_cell({GRASS: FIFTY}))
    water = 0.5 / (FIFTY + 1.0)  # 0.0457
    assert cell(fifty, TRAVERSABLE_PROBABILITY) == pytest.approx(1.0 - water, abs=1e-6)
    assert cell(fifty, RISK_COST) == pytest.approx((water + (0.1 - water) * 0.05) / 0.1, abs=1e-5)  # 0.4838
    assert cell(fifty, SEMANTIC_COST_STD) < cell(once, SEMANTIC_COST_STD)


def test_two_conflicting_classes():
    fusion = RiskFusion(prior={"grass": 1.0}, prior_strength=1.0, cvar_alpha=0.9)
    grid = fusion.compute(one_cell({GRASS: 1.0, BUSH: 1.0}, safe=0.2))
    # p_grass = 2/3, p_bush = 1/3; atoms: bush 0.5 * 0.8 + 0.5 * 0.2 = 0.5, grass 0.05 + 0.1 = 0.15
    assert cell(grid, TRAVERSABLE_PROBABILITY) == pytest.approx(1.0)
    assert cell(grid, EXPECTED_COST) == pytest.approx(0.5 / 3 + 0.15 * 2 / 3, abs=1e-6)
    assert cell(grid, RISK_COST) == pytest.approx(0.5, abs=1e-6)  # the worst 10 % is all bush
    assert cell(grid, SEMANTIC_EXPECTED_COST) == pytest.approx(2 / 30 + 0.8 / 3, abs=1e-6)
    assert cell(grid, SEMANTIC_COST_STD) == pytest.approx(np.sqrt(0.02 / 3 + 0.64 / 3 - (1 / 3) ** 2), abs=1e-6)
    median = RiskFusion(prior={"grass": 1.0}, cvar_alpha=0.5).compute(one_cell({GRASS: 1.0, BUSH: 1.0}, safe=0.2))
    assert cell(median, RISK_COST) == pytest.approx((0.5 / 3 + (0.5 - 1 / 3) * 0.15) / 0.5, abs=1e-6)


def test_geometric_lethal_probability_adds_to_the_lethal_mass():
    fusion = RiskFusion(prior={"grass": 1.0})
    grid = fusion.compute(one_cell({GRASS: 5.0}, p_geo=0.3, safe=0.4))
    # class certainly grass (prior is grass too): lethal 0.3, else 0.5 * 0.1 + 0.5 * 0.4 = 0.25
    assert cell(grid, TRAVERSABLE_PROBABILITY) == pytest.approx(0.7, abs=1e-6)
    assert cell(grid, EXPECTED_COST) == pytest.approx(0.3 + 0.7 * 0.25, abs=1e-6)
    assert cell(grid, RISK_COST) == pytest.approx(1.0)


def test_lidar_only_cell_takes_the_prior_and_is_never_free():
    prior = {"grass": 0.97, "water": 0.02, "rubble": 0.01}
    grid = RiskFusion(prior=prior).compute(one_cell({}))  # no count layers at all: never seen by the camera
    assert cell(grid, TRAVERSABLE_PROBABILITY) == pytest.approx(0.97, abs=1e-6)
    assert cell(grid, RISK_COST) == pytest.approx((0.03 + 0.07 * 0.05) / 0.1, abs=1e-5)
    safe_site = RiskFusion(prior={"grass": 1.0}).compute(one_cell({}))
    assert cell(safe_site, RISK_COST) == pytest.approx(0.05, abs=1e-6)  # hazards absent by the prior: grass only


def test_unknown_stays_unknown_and_camera_only_uses_the_class():
    grid = one_cell({}, p_geo=np.nan, safe=np.nan)
    RiskFusion(prior=HALF_WATER).compute(grid)
    assert np.isnan(cell(grid, RISK_COST)) and np.isnan(cell(grid, TRAVERSABLE_PROBABILITY))
    seen = RiskFusion(prior=HALF_WATER).compute(one_cell({GRASS: FIFTY}, p_geo=np.nan, safe=np.nan))
    water = 0.5 / (FIFTY + 1.0)
    assert cell(seen, EXPECTED_COST) == pytest.approx(water + (1 - water) * 0.1, abs=1e-6)  # t_t alone
    no_elevation = one_cell({GRASS: 1.0})
    no_elevation["elevation"] = np.full((1, 1), np.nan, np.float32)
    assert np.isnan(cell(RiskFusion(prior=HALF_WATER).compute(no_elevation), RISK_COST))


def test_shipped_prior_sums_to_one_and_prices_hazards():
    fusion = RiskFusion()
    lethal = sum(p for p, c in zip(fusion.prior, fusion.class_costs) if c >= 1.0)
    assert fusion.prior.sum() == pytest.approx(1.0) and 0.005 < lethal < 0.2
    grid = fusion.compute(one_cell({}))
    assert cell(grid, RISK_COST) > 0.1 and cell(grid, TRAVERSABLE_PROBABILITY) == pytest.approx(1 - lethal, abs=1e-5)


@pytest.mark.parametrize("alpha", [0.0, 1.0, -0.1, 1.5, float("nan")])
def test_cvar_alpha_outside_the_open_interval_is_refused(alpha):
    with pytest.raises(ValueError, match="cvar_alpha"):
        RiskFusion(cvar_alpha=alpha)


def test_bad_priors_are_refused():
    with pytest.raises(ValueError, match="sum to 1"):
        RiskFusion(prior={"grass": 0.5, "water": 0.4})
    with pytest.raises(ValueError, match="sky"):
        RiskFusion(prior={"grass": 0.5, "sky": 0.5})
    with pytest.raises(ValueError, match="finite"):
        RiskFusion(prior={"grass": float("nan")})
    with pytest.raises(ValueError, match="must sum to 1"):
        load_class_prior({"grass": 2.0}, RiskFusion().cost_table)


def test_missing_geometric_layers_are_named():
    grid = GridMap(length=(1.0, 1.0), resolution=1.0, center=(0.5, 0.5))
    grid.add_layer("elevation", 0.0)
    with pytest.raises(ValueError, match="geometric_lethal_probability"):
        RiskFusion().compute(grid)
