"""TorchScript export/load equality, the CPU fast path's agreement with fp32, and refusals."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import torch
from PIL import Image
from torch.nn import functional as F

from hybridtrav.segmentation.erfnet import ERFNet
from hybridtrav.segmentation.export import export_model, export_module
from hybridtrav.segmentation.segmenter import OracleSegmenter, Segmenter, TorchScriptSegmenter
from hybridtrav.semantics.ontology import raw_to_train, train_to_raw

STEM = "frame000104-1581624663_149"
NET_W, NET_H = 64, 40


@pytest.fixture(scope="module")
def sample(rellis_sample_dir):
    image = np.array(Image.open(rellis_sample_dir / f"{STEM}.jpg").convert("RGB"))
    label = np.asarray(Image.open(rellis_sample_dir / f"{STEM}.png"))
    return image, label


@pytest.fixture(scope="module")
def trained_model(sample, tmp_path_factory):
    """ERFNet fitted for a few dozen steps to the real frame at 64x40, exported.

    A freshly initialised network has nearly tied logits, so bf16 rounding would flip many argmaxes
    and an agreement test on it would measure noise; a fitted network has the margins a real model
    has, and the test checks that it is fitted before trusting the agreement figure.
    """
    torch.manual_seed(0)
    image, label = sample
    small = np.array(Image.fromarray(image).resize((NET_W, NET_H), Image.BILINEAR))
    target = raw_to_train(np.asarray(Image.fromarray(label).resize((NET_W, NET_H), Image.NEAREST)))
    x = torch.from_numpy(small).permute(2, 0, 1)[None].float() / 255
    y = torch.from_numpy(target)[None].long()
    net = ERFNet(19)
    opt = torch.optim.Adam(net.parameters(), lr=5e-3)
    valid = y != 0
    for step in range(1, 81):
        net.train()
        loss = F.cross_entropy(net(x), y, ignore_index=0)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % 10 == 0:  # stop once fitted (a fixed step count for a given seed and build)
            net.eval()
            with torch.no_grad():
                if (net(x).argmax(1) == y)[valid].float().mean() > 0.85:
                    break
    net.eval()
    path = export_module(
        net, tmp_path_factory.mktemp("model") / "erfnet.pt", "erfnet", NET_W, NET_H
    )
    return net, path


def _reference_mask(net: torch.nn.Module, image: np.ndarray) -> np.ndarray:
    """The exported pipeline written out by hand in eager mode (float32)."""
    x = torch.from_numpy(image).permute(2, 0, 1)[None].float() / 255
    x = F.interpolate(x, size=[NET_H, NET_W], mode="bilinear", align_corners=False, antialias=True)
    with torch.no_grad():
        ids = net(x).argmax(1, keepdim=True).float()
    ids = F.interpolate(ids, size=list(image.shape[:2]), mode="nearest-exact")[0, 0].long().numpy()
    return train_to_raw(ids)


def test_export_load_equality_and_metadata(trained_model, sample):
    net, path = trained_model
    image, _ = sample
    loaded = torch.jit.load(str(path))  # torch.jit.load alone: no hybridtrav code needed
    assert loaded.model_name == "erfnet" and (loaded.input_width, loaded.input_height) == (
        NET_W,
        NET_H,
    )
    assert loaded.class_names[1] == "grass" and loaded.train_to_raw.tolist()[16] == 31
    with torch.no_grad():
        mask = loaded(torch.from_numpy(image)).numpy()
        resized = loaded(torch.from_numpy(image), 400, 640).numpy()
    assert mask.shape == (1200, 1920) and mask.dtype == np.uint8
    assert np.array_equal(mask, _reference_mask(net, image))
    assert resized.shape == (400, 640)
    plain = TorchScriptSegmenter(path, optimize=False, warmup=0)
    assert isinstance(plain, Segmenter)
    assert np.array_equal(plain.segment(image), mask)
    assert np.array_equal(plain.segment(image, output_size=(640, 400)), resized)


def test_cpu_fast_path_agrees_with_fp32_on_a_fitted_model(trained_model, sample):
    _, path = trained_model
    image, label = sample
    fp32 = TorchScriptSegmenter(path, precision="fp32", warmup=0).segment(image)
    fast = TorchScriptSegmenter(path, precision="auto", warmup=0)
    mask = fast.segment(image)
    valid = raw_to_train(label) != 0
    assert (fp32 == label)[valid].mean() > 0.75  # the model is fitted: margins are real
    if fast.precision == "bf16":
        assert (mask == fp32).mean() >= 0.99
    else:  # a CPU without native bf16 runs the frozen fp32 graph, which must match exactly
        assert np.array_equal(mask, fp32)


def test_export_from_checkpoint_refuses_encoder_stage(tmp_path):
    from hybridtrav.segmentation.checkpoint import save_checkpoint

    net = ERFNet(19, encoder_only=True)
    save_checkpoint(
        {"model": net.state_dict(), "model_name": "erfnet", "encoder_only": True},
        tmp_path / "enc.pt",
    )
    with pytest.raises(ValueError, match="encoder-stage"):
        export_model(tmp_path / "enc.pt", tmp_path / "out.pt")
    assert not (tmp_path / "out.pt").exists()
    full = ERFNet(19)
    save_checkpoint(
        {"model": full.state_dict(), "model_name": "erfnet", "width": 64, "height": 40},
        tmp_path / "full.pt",
    )
    out = export_model(tmp_path / "full.pt", tmp_path / "out.pt")
    assert TorchScriptSegmenter(out, optimize=False, warmup=0).input_size == (64, 40)


class _Boom:
    def __reduce__(self):
        return (print, ("unpickled!",))


def test_bad_model_files_are_refused_without_unpickling(tmp_path, trained_model, capsys):
    random_bytes = tmp_path / "random.pt"
    random_bytes.write_bytes(
        np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8).tobytes()
    )
    with pytest.raises(ValueError, match="not a zip archive"):
        TorchScriptSegmenter(random_bytes)
    pickled = tmp_path / "pickle.pt"
    pickled.write_bytes(pickle.dumps(_Boom()))
    with pytest.raises(ValueError, match="not a TorchScript model"):
        TorchScriptSegmenter(pickled)
    checkpoint = tmp_path / "checkpoint.pt"
    torch.save({"model": ERFNet(19).state_dict(), "evil": _Boom()}, checkpoint)
    with pytest.raises(ValueError, match="no code/ entries"):
        TorchScriptSegmenter(checkpoint)
    assert "unpickled!" not in capsys.readouterr().out
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(trained_model[1].read_bytes()[:20000])
    with pytest.raises(ValueError):
        TorchScriptSegmenter(truncated)
    other = tmp_path / "other.pt"
    torch.jit.save(torch.jit.script(torch.nn.Linear(2, 2)), str(other))
    with pytest.raises(ValueError, match="not written by hybridtrav"):
        TorchScriptSegmenter(other)
    with pytest.raises(FileNotFoundError):
        TorchScriptSegmenter(tmp_path / "missing.pt")


def test_bad_images_are_refused(trained_model):
    segmenter = TorchScriptSegmenter(trained_model[1], optimize=False, warmup=0)
    good = np.zeros((40, 64, 3), dtype=np.uint8)
    with pytest.raises(TypeError, match="uint8"):
        segmenter.segment(good.astype(np.float32))
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        segmenter.segment(np.zeros((40, 64, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        segmenter.segment(np.zeros((40, 64), dtype=np.uint8))
    with pytest.raises(TypeError, match="numpy array"):
        segmenter.segment([[0, 0, 0]])
    with pytest.raises(ValueError, match="output_size"):
        segmenter.segment(good, output_size=(0, 10))
    module = torch.jit.load(str(trained_model[1]))
    with pytest.raises(Exception, match="uint8"):
        module(torch.zeros(40, 64, 3))


def test_oracle_returns_labels_in_order_or_by_key(rellis_sample_dir, sample, tmp_path):
    image, label = sample
    second = tmp_path / "second.png"
    Image.fromarray(np.full_like(label, 7)).save(second)
    oracle = OracleSegmenter([rellis_sample_dir / f"{STEM}.png", second])
    assert isinstance(oracle, Segmenter)
    assert np.array_equal(oracle.segment(image), label)
    assert (oracle.segment(image) == 7).all()
    with pytest.raises(IndexError, match="no more labels"):
        oracle.segment(image)
    small = oracle.segment(image, output_size=(640, 400), key=STEM)
    assert small.shape == (400, 640) and set(np.unique(small)) <= set(np.unique(label))
    with pytest.raises(ValueError, match="label .* is 1920x1200"):
        oracle.segment(np.zeros((400, 640, 3), np.uint8), key=STEM)
    with pytest.raises(KeyError):
        oracle.segment(image, key="nope")


def test_exported_file_runs_in_a_process_without_hybridtrav(trained_model, tmp_path):
    import subprocess
    import sys

    code = (
        "import sys, torch\n"
        "assert 'hybridtrav' not in sys.modules\n"
        "m = torch.jit.load(sys.argv[1])\n"
        "out = m(torch.zeros(120, 192, 3, dtype=torch.uint8))\n"
        "print(tuple(out.shape), out.dtype, m.model_name, m.class_names[16])\n"
    )
    env = {"PATH": "/usr/bin:/bin", "PYTHONNOUSERSITE": "1"}
    done = subprocess.run(
        [sys.executable, "-c", code, str(trained_model[1])],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split("\n")[-2] == "(120, 192) torch.uint8 erfnet puddle"
