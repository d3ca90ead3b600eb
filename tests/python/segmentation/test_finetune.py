"""Fine-tuning starts from an exported model's weights (hybridtrav train --init-model)."""

from __future__ import annotations

import logging

import pytest
import torch

from hybridtrav.segmentation.distributed import DistContext
from hybridtrav.segmentation.erfnet import ERFNet
from hybridtrav.segmentation.export import export_module, load_exported_weights
from hybridtrav.segmentation.train_config import TrainConfig
from hybridtrav.segmentation.train_loop import StageSpec, _prepare_model


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    torch.manual_seed(3)
    net = ERFNet(19).eval()
    return net, export_module(net, tmp_path_factory.mktemp("m") / "e.pt", "erfnet", 64, 40)


def test_decoder_stage_starts_from_every_exported_weight(exported, tmp_path):
    net, path = exported
    cfg = TrainConfig(data_root=tmp_path, out_dir=tmp_path, stage="decoder", init_model=path)
    spec = StageSpec("decoder", encoder_only=False, c=1.1, init_encoder=None)
    model = _prepare_model(cfg, DistContext(0, 1, torch.device("cpu")), spec, logging.getLogger())
    expected = net.state_dict()
    assert model.state_dict().keys() == expected.keys()
    assert all(torch.equal(v, expected[k]) for k, v in model.state_dict().items())


def test_bad_init_models_are_refused(exported, tmp_path):
    _, path = exported
    with pytest.raises(ValueError, match="use it with stage 'decoder'"):
        TrainConfig(data_root=tmp_path, out_dir=tmp_path, init_model=path)
    with pytest.raises(FileNotFoundError, match="init_model not found"):
        TrainConfig(
            data_root=tmp_path, out_dir=tmp_path, stage="decoder", init_model=tmp_path / "x"
        )
    with pytest.raises(ValueError, match="not 'gscnn'"):
        load_exported_weights(ERFNet(19), path, "gscnn")
    with pytest.raises(ValueError, match="do not fit the network"):
        load_exported_weights(ERFNet(5), path, "erfnet")
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    with pytest.raises(ValueError, match="not a TorchScript model"):
        load_exported_weights(ERFNet(19), tmp_path / "junk.pt", "erfnet")
