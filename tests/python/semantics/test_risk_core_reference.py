"""The core's risk layers (geometric_uncertainty.hpp LethalEvent::kDefinition, risk_fusion.hpp with slope
priors and confusion) against the Python reference (risk_reference.py, what the pipeline ran in Python
until session 4) on a simulated drive: the same cells known, every value within TOLERANCE. The drive's
map has the mapper's centre_height, which both read for the step (docs/lethal.md fix 6).

Why 2e-6 and not bit for bit: the reference's normal tail is Abramowitz & Stegun 7.1.26 (within 1.5e-7
of erfc) against the core's tabulated one (within 4e-8); it works partly in float64 where the core works
in float32 (tan(s_crit) rounded to float is 3e-8 off, which a gradient spread of a few thousandths turns
into 1e-6 of probability for a slope at its limit); and it maps the counts with a BLAS matrix product
(another summation order), which the CVaR's division by 1 - alpha = 0.1 magnifies. Measured on this
drive (seed 13): slope_exceed_probability 1.4e-6 (2 cells above 1e-6), every other layer <= 9e-7."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.config.loading import shipped_config
from hybridtrav.semantics.risk import RiskFusion
from risk_reference import reference_pipeline_risk, wheel_window_range
from small_risk_drive import small_risk_drive

TOLERANCE = 2e-6
RISK_LAYERS = ("step_exceed_probability", "slope_exceed_probability", "roughness_exceed_probability",
               "geometric_lethal_probability", "geometric_safe_cost", "traversable_probability", "expected_cost",
               "risk_cost", "semantic_expected_cost", "semantic_cost_std")


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    return small_risk_drive(tmp_path_factory.mktemp("core_reference") / "seq", seed=13)


def layers(grid) -> dict[str, np.ndarray]:
    return {name: np.array(grid[name], dtype=np.float64) for name in RISK_LAYERS}


@pytest.mark.parametrize("with_confusion", [False, True], ids=["oracle", "erfnet_confusion"])
def test_the_core_equals_the_python_reference_on_a_simulated_drive(drive, with_confusion):
    grid, evidence, fusion = drive
    from_pipeline = layers(grid)
    if with_confusion:  # the shipped network's measured confusion, applied to the oracle's counts
        fusion = RiskFusion(fusion.cost_table, cvar_alpha=fusion.cvar_alpha, geometry=fusion.geometry,
                            sigma_factor=fusion.sigma_factor,
                            confusion=shipped_config("class_confusion_erfnet_demo.yaml"))
    core = layers(fusion.compute(grid, evidence))
    if not with_confusion:  # the pipeline ran the core: the same call gives the same layers
        for name in RISK_LAYERS:
            np.testing.assert_array_equal(core[name], from_pipeline[name], err_msg=name)
    reference = layers(reference_pipeline_risk(fusion, grid, evidence))
    known = np.isfinite(core["traversable_probability"])
    seen = sum(np.nan_to_num(np.array(evidence[n]), nan=0.0) for n in evidence.layers
               if n.startswith("semantic_count_")) > 0
    assert known.sum() > 5000 and (known & seen).sum() > 500 and (known & ~seen).sum() > 2000
    slope = np.array(grid["slope"])
    assert len(np.unique(np.digitize(slope[known & np.isfinite(slope)], fusion.slope_prior[0]))) >= 3
    assert 0 < np.count_nonzero(core["step_exceed_probability"] > 0.01) < known.sum()
    # the step is the cost layer's: on this drive the centre heights raise it on some cells
    z, centre = np.array(grid["elevation"]), np.array(grid["centre_height"])
    centre = np.where(np.isfinite(z) & np.isfinite(centre), centre, z)
    assert np.count_nonzero(wheel_window_range(centre, 1) > wheel_window_range(z, 1) + 0.01) > 10
    for name in RISK_LAYERS:
        np.testing.assert_array_equal(np.isnan(core[name]), np.isnan(reference[name]), err_msg=name)
        np.testing.assert_allclose(core[name], reference[name], rtol=0, atol=TOLERANCE, equal_nan=True, err_msg=name)
