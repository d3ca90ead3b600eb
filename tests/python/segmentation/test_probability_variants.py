"""The probability output runs the variant the segmenter's tuning chose (segmentation/probabilities.py),
and a model file without a probability output is refused by name."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from torch import nn

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.pipeline.build import demo_model_path
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.segmentation.autotune import TuneReport
from hybridtrav.segmentation.cpu_inference import optimize_for_cpu
from hybridtrav.segmentation.probabilities import has_probabilities, probability_module
from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

IMAGE = (np.random.default_rng(7).random((400, 640, 3)) * 255).astype(np.uint8)


def with_variant(name: str) -> TorchScriptSegmenter:
    """The demo segmenter as if tuning had chosen ``name`` (built as variants.py builds it)."""
    segmenter = TorchScriptSegmenter(demo_model_path(), optimize=False, warmup=0)
    loaded = torch.jit.load(str(segmenter.path), map_location="cpu").eval()
    if name == "nchw":
        from hybridtrav.segmentation.variants import _nchw

        segmenter._module = _nchw(loaded)
    elif name == "frozen":
        segmenter._module = torch.jit.freeze(loaded)
    elif name == "frozen-ofi":
        segmenter._module = optimize_for_cpu(loaded, "fp32")[0]
    segmenter.tuning = TuneReport(chosen=name, threads=segmenter.num_threads, precision="fp32")
    return segmenter


def test_an_unfrozen_variant_shares_the_mask_paths_network():
    segmenter = with_variant("plain")
    head = probability_module(segmenter)
    shared = {p.data_ptr() for p in segmenter._module.net.parameters()}
    assert shared and {p.data_ptr() for p in head.net.parameters()} == shared  # nothing reloaded


@pytest.mark.parametrize("variant", ["frozen", "frozen-ofi"])
def test_frozen_variants_give_the_plain_probabilities(variant):
    plain = with_variant("plain").segment_probabilities(IMAGE, (640, 400))
    segmenter = with_variant(variant)
    result = segmenter.segment_probabilities(IMAGE, (640, 400))
    assert not hasattr(probability_module(segmenter), "net")  # frozen like the mask path: one graph
    np.testing.assert_allclose(result.probabilities, plain.probabilities, atol=1e-4)
    assert (result.mask == plain.mask).mean() > 0.999
    assert (result.mask == segmenter.segment(IMAGE, (640, 400))).mean() > 0.999


def test_channels_last_and_nchw_logits_give_the_same_probabilities():
    """plain feeds the network channels-last (its logits are channels-last: the softmax runs over their
    last axis, no copy), nchw feeds it contiguous input (softmax over dim 1, then a permute): both
    branches of the head, the same distribution per pixel."""
    plain = with_variant("plain").segment_probabilities(IMAGE, (640, 400))
    nchw = with_variant("nchw").segment_probabilities(IMAGE, (640, 400))
    assert plain.probabilities.shape == nchw.probabilities.shape == (200, 320, 19)
    assert plain.probabilities.dtype == np.float32 and plain.probabilities.flags["C_CONTIGUOUS"]
    np.testing.assert_allclose(plain.probabilities.sum(axis=2), 1.0, atol=1e-5)
    np.testing.assert_allclose(nchw.probabilities, plain.probabilities, atol=1e-5)
    assert (nchw.mask == plain.mask).mean() > 0.999


class MaskOnlyWrapper(nn.Module):
    """An exported-looking model whose wrapper has no `net` submodule: a mask, no class scores."""

    def __init__(self) -> None:
        super().__init__()
        self.register_buffer("table", torch.tensor([3], dtype=torch.uint8))

    def forward(self, image: torch.Tensor, out_height: int = 0, out_width: int = 0) -> torch.Tensor:
        height = out_height if out_height > 0 else image.shape[0]
        width = out_width if out_width > 0 else image.shape[1]
        return self.table[torch.zeros(height, width, dtype=torch.long)]


def test_a_model_without_a_probability_output_is_refused_by_name(tmp_path):
    from hybridtrav.segmentation.export import FORMAT
    from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES
    from hybridtrav.semantics.ontology import NUM_TRAIN_CLASSES, train_to_raw

    meta = {"format": FORMAT, "model_name": "erfnet", "input_width": 64, "input_height": 40,
            "num_classes": NUM_TRAIN_CLASSES, "class_names": list(TRAIN_CLASS_NAMES),
            "train_to_raw": train_to_raw(np.arange(NUM_TRAIN_CLASSES)).tolist()}
    path = tmp_path / "mask_only.pt"
    torch.jit.save(torch.jit.script(MaskOnlyWrapper()), str(path), _extra_files={"metadata.json": json.dumps(meta)})
    segmenter = TorchScriptSegmenter(path, optimize=False, warmup=0)
    assert segmenter.segment(IMAGE[:40, :64]).shape == (40, 64)  # the mask path works
    assert not has_probabilities(segmenter)
    with pytest.raises(ValueError, match="mask_only.pt: this model has no probability output"):
        segmenter.segment_probabilities(IMAGE[:40, :64])
    config = load_pipeline_config(overrides={"fusion": {"mode": "risk"}}, use_environment=False)
    with pytest.raises(ValueError, match="no probability output"):
        Pipeline(config, segmenter=segmenter)
