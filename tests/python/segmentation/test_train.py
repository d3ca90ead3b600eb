"""The trainer on tiny data: both ERFNet stages, weights-only checkpoints, resume, torchrun + DDP."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from hybridtrav.segmentation.checkpoint import load_checkpoint
from hybridtrav.segmentation.train import train
from hybridtrav.segmentation.train_config import TrainConfig

sys.path.insert(0, str(Path(__file__).parent))
from test_dataset import make_tiny_rellis  # noqa: E402

REPO = Path(__file__).resolve().parents[3]


def _config(root: Path, out: Path, **kw) -> TrainConfig:
    base = dict(
        data_root=root,
        out_dir=out,
        width=64,
        height=40,
        epochs=1,
        num_workers=0,
        progress=False,
        lr=5e-3,
        precision="fp32",  # the same path on every CPU; bf16 has its own tests below
    )
    base.update(kw)
    return TrainConfig(**base)


def test_two_stage_training_writes_weights_only_checkpoints_and_resumes(
    rellis_sample_dir, tmp_path
):
    root = make_tiny_rellis(rellis_sample_dir, tmp_path / "data")
    out = tmp_path / "run"
    results = train(_config(root, out))
    assert set(results) == {"encoder", "decoder"}
    enc, dec = load_checkpoint(results["encoder"]), load_checkpoint(results["decoder"])
    assert enc["encoder_only"] is True and dec["encoder_only"] is False
    assert 0.0 <= dec["miou"] <= 1.0
    # Stage two started from stage one's encoder: tensors the decoder stage never trains agree.
    assert torch.equal(
        enc["model"]["encoder.output_conv.weight"], dec["model"]["encoder.output_conv.weight"]
    )
    log = (out / "train.log").read_text()
    assert (
        "stage encoder: class weights (c=1.20)" in log
        and "stage decoder: class weights (c=1.10)" in log
    )
    assert "encoder tensors loaded" in log
    # Resume: one more epoch of the decoder stage continues from epoch 1.
    train(_config(root, out, stage="decoder", epochs=2, resume=True))
    last = load_checkpoint(out / "decoder" / "last.pt")
    assert last["epoch"] == 1 and "optimizer" in last and "scheduler" in last
    assert "resumed from" in (out / "train.log").read_text()
    with pytest.raises(ValueError, match="single stage"):
        _config(root, out, model="gscnn", stage="encoder")
    with pytest.raises(ValueError, match="multiples of 8"):
        _config(root, out, width=60)


def test_torchrun_two_cpu_processes_with_ddp(rellis_sample_dir, tmp_path):
    root = make_tiny_rellis(rellis_sample_dir, tmp_path / "data", copies=4)
    out = tmp_path / "ddp"
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"), OMP_NUM_THREADS="1")
    cmd = [
        sys.executable,
        "-m",
        "torch.distributed.run",
        "--standalone",
        "--nproc_per_node",
        "2",
        "-m",
        "hybridtrav",
        "train",
        str(root),
        "--out",
        str(out),
        "--stage",
        "encoder",
        "--epochs",
        "1",
        "--width",
        "64",
        "--height",
        "40",
        "--workers",
        "0",
        "--device",
        "cpu",
        "--no-progress",
    ]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-3000:]
    log = (out / "train.log").read_text()
    assert "world size 2" in log
    assert load_checkpoint(out / "encoder" / "best.pt")["encoder_only"] is True


def test_encoder_pretraining_on_an_image_folder_feeds_stage_two(tmp_path):
    import numpy as np
    from PIL import Image

    from hybridtrav.segmentation.checkpoint import load_encoder_weights
    from hybridtrav.segmentation.erfnet import ERFNet
    from hybridtrav.segmentation.imagefolder import ImageFolderDataset

    rng = np.random.default_rng(0)
    for split in ("train", "val"):
        for name, colour in (("red", (200, 0, 0)), ("blue", (0, 0, 200))):
            folder = tmp_path / "imf" / split / name
            folder.mkdir(parents=True)
            for i in range(2):
                noise = (rng.random((30, 40, 3)) * 50).astype(np.uint8)
                Image.fromarray(noise + np.array(colour, np.uint8)).save(folder / f"{i}.png")
    data = ImageFolderDataset(tmp_path / "imf" / "val", size=32)
    image, label = data[3]
    assert data.classes == ["blue", "red"] and image.shape == (3, 32, 32) and label == 1
    result = train(_config(tmp_path / "imf", tmp_path / "pre", stage="pretrain", max_batches=1))
    state = load_checkpoint(result["pretrain"])
    assert state["classes"] == ["blue", "red"] and all(
        k.startswith("encoder.") for k in state["model"]
    )
    net = ERFNet(19)
    assert load_encoder_weights(net, result["pretrain"]) > 200
    assert torch.equal(
        net.state_dict()["encoder.initial_block.conv.weight"],
        state["model"]["encoder.initial_block.conv.weight"],
    )


def test_gscnn_trains_with_the_same_trainer_and_exports(rellis_sample_dir, tmp_path):
    from hybridtrav.segmentation.export import export_model
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    root = make_tiny_rellis(rellis_sample_dir, tmp_path / "data")
    results = train(_config(root, tmp_path / "gs", model="gscnn"))
    assert set(results) == {"gscnn"}
    assert load_checkpoint(results["gscnn"])["model_name"] == "gscnn"
    model = export_model(results["gscnn"], tmp_path / "gscnn.pt")
    segmenter = TorchScriptSegmenter(model, optimize=False, warmup=0)
    import numpy as np

    mask = segmenter.segment(np.zeros((40, 64, 3), np.uint8))
    assert mask.shape == (40, 64) and segmenter.model_name == "gscnn"


def test_class_weight_c_overrides_the_recipe_for_every_stage(rellis_sample_dir, tmp_path):
    """c = 1.02 (ENet's): an absent class gets 1 / ln(1.02) = 50.50 instead of 1 / ln(1.10) = 10.49."""
    root = make_tiny_rellis(rellis_sample_dir, tmp_path / "data")
    out = tmp_path / "run"
    train(_config(root, out, stage="decoder", class_weight_c=1.02))
    line = next(x for x in (out / "train.log").read_text().splitlines() if "class weights" in x)
    assert "stage decoder: class weights (c=1.02)" in line
    weights = [float(w) for w in line.split("[", 1)[1].rstrip("]").split(",")]
    assert weights[0] == 0.0 and max(weights) == pytest.approx(50.50, abs=0.01)
    for bad in (1.0, 0.5, 3.0):
        with pytest.raises(ValueError, match="class_weight_c"):
            _config(root, out, class_weight_c=bad)


def test_training_precision_is_bf16_only_where_the_device_computes_it(monkeypatch):
    from hybridtrav.segmentation import cpu_inference
    from hybridtrav.segmentation.train_precision import resolve_precision

    cpu = torch.device("cpu")
    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: True)
    assert resolve_precision("auto", cpu) == "bf16" and resolve_precision("fp32", cpu) == "fp32"
    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: False)
    assert resolve_precision("auto", cpu) == "fp32"
    with pytest.raises(ValueError, match="needs native bfloat16"):
        resolve_precision("bf16", cpu)
    with pytest.raises(ValueError, match="precision must be one of"):
        resolve_precision("fp16", cpu)
    with pytest.raises(ValueError, match="precision must be one of"):
        TrainConfig(data_root=Path("."), out_dir=Path("."), precision="half")


def test_bf16_training_runs_the_forward_in_bf16_and_keeps_float32_weights(
    rellis_sample_dir, tmp_path, monkeypatch
):
    """Same data, seed and init: in the bf16 run every convolution's output is bf16 (autocast ran),
    the weights stay float32 and finite, the log and best.pt name the precision each run had."""
    from torch import nn

    from hybridtrav.segmentation import cpu_inference

    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: True)  # autocast runs on any CPU
    root = make_tiny_rellis(rellis_sample_dir, tmp_path / "data")
    weights, dtypes = {}, {}

    def record(module, inputs, output):
        if isinstance(module, nn.Conv2d) and module.training:
            dtypes[precision].add(output.dtype)

    hook = nn.modules.module.register_module_forward_hook(record)
    try:
        for precision in ("fp32", "bf16"):
            dtypes[precision] = set()
            out = tmp_path / precision
            cfg = _config(root, out, stage="decoder", precision=precision, device="cpu")
            best = load_checkpoint(train(cfg)["decoder"])
            weights[precision] = best["model"]
            assert best["precision"] == precision
            log = (out / "train.log").read_text()
            assert f"stage decoder: training precision {precision} (asked: {precision})" in log
    finally:
        hook.remove()
    assert dtypes == {"fp32": {torch.float32}, "bf16": {torch.bfloat16}}
    name = "decoder.output_conv.weight"
    a, b = weights["fp32"][name], weights["bf16"][name]
    assert a.dtype == b.dtype == torch.float32 and torch.isfinite(b).all()
    assert not torch.equal(a, b)


def test_bf16_is_refused_before_any_data_is_read(tmp_path, monkeypatch):
    from hybridtrav.segmentation import cpu_inference

    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: False)
    cfg = _config(tmp_path / "missing", tmp_path / "run", precision="bf16", device="cpu")
    with pytest.raises(ValueError, match="needs native bfloat16"):
        train(cfg)
    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: True)
    cfg = _config(tmp_path / "missing", tmp_path / "run", stage="pretrain", precision="bf16", device="cpu")
    with pytest.raises(ValueError, match="pretrain runs in fp32"):
        train(cfg)
