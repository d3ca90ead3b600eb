"""The shipped synthetic model warns once when it meets data that is not from the simulator."""

from __future__ import annotations

import logging
from pathlib import Path
from types import SimpleNamespace

import pytest

from hybridtrav.pipeline.build import demo_model_path
from hybridtrav.segmentation import domain_warning
from hybridtrav.segmentation.domain_warning import (
    SIM_MARKER,
    source_is_simulated,
    warn_if_out_of_domain,
)


@pytest.fixture(autouse=True)
def _fresh_process(monkeypatch):
    monkeypatch.setattr(domain_warning, "_warned", False)


@pytest.fixture
def folders(tmp_path):
    sim, real = tmp_path / "sim", tmp_path / "real"
    (sim / "pylon_camera_node").mkdir(parents=True)
    (real / "pylon_camera_node").mkdir(parents=True)
    (sim / SIM_MARKER).write_text("seed: 0\n")
    return sim, real


def test_the_simulator_marker_decides_the_source(folders):
    sim, real = folders
    assert source_is_simulated(sim) and source_is_simulated(str(sim))
    assert not source_is_simulated(real) and not source_is_simulated(None)
    assert not source_is_simulated(real / "x.bag")


def test_a_real_simulated_sequence_carries_the_marker(tmp_path):
    from hybridtrav.sim.writer import write_static

    write_static(tmp_path, {"seed": 3})
    assert source_is_simulated(tmp_path)


def test_shipped_model_on_real_data_warns_once_and_names_the_training_command(folders, caplog):
    sim, real = folders
    shipped = SimpleNamespace(path=demo_model_path())
    with caplog.at_level(logging.WARNING, logger="hybridtrav.segmentation"):
        assert not warn_if_out_of_domain(shipped, sim)  # the simulator's own data: silent
        assert warn_if_out_of_domain(shipped, real)
        assert not warn_if_out_of_domain(shipped, real)  # once per process
        assert not warn_if_out_of_domain(shipped, None)
    messages = [r.getMessage() for r in caplog.records]
    assert len(messages) == 1
    assert "trained on synthetic worlds" in messages[0] and "hybridtrav train" in messages[0]
    assert "Training ERFNet" in messages[0] and str(real) in messages[0]


def test_live_data_counts_as_real_and_other_models_are_not_warned_about(folders, caplog):
    _, real = folders
    with caplog.at_level(logging.WARNING, logger="hybridtrav.segmentation"):
        assert not warn_if_out_of_domain(SimpleNamespace(path=Path("models/rellis.pt")), real)
        assert not warn_if_out_of_domain(None, real)  # segmentation kind none/oracle
        assert warn_if_out_of_domain(SimpleNamespace(path=demo_model_path()), None)
    assert len(caplog.records) == 1 and "live data" in caplog.records[0].getMessage()
