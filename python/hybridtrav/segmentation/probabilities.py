"""Per-pixel class probabilities from a segmenter, for the risk fusion (issue 15, docs/risk.md).

``ClassProbabilities``: the mask (as ``segment`` returns it) plus, optionally, an (h, w, K) float32
array of class probabilities whose channel j is raw class ``channel_ids[j]``; ``probabilities=None``
means one-hot of the mask (the oracle: the projector's mask path is exactly that, and cheaper).

For an exported TorchScript model the probabilities are the softmax of the logits **at the network's
resolution** (e.g. 320 x 200 for the demo model): upsampling 19 planes to the mask size would cost more
than the softmax, and the projector reads them through a camera scaled to that resolution instead. The
module runs **the variant the segmenter's autotuning chose** for its mask path (segmentation/autotune.py,
``TorchScriptSegmenter.tuning``), at the same thread count: where that variant keeps the exported
wrapper's ``net`` submodule (plain, nchw, int8, CUDA) the head wraps that very network (weights shared,
nothing reloaded); the frozen variants (frozen, frozen-ofi, bf16) fold the network into one graph, so
the head is built on a fresh copy of the file's ``net`` and frozen / optimised the same way. (Before,
the head was always frozen + optimize_for_inference, which on an AVX2-only CPU made it 1.3-1.7x the
mask path.) Files written by any ``export-model`` work; a file without ``net`` has no probability
output (``has_probabilities`` is False, ``segment_probabilities`` raises ValueError naming the file).
Its mask is the argmax of the same logits, upsampled as the exported wrapper does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Protocol, runtime_checkable

import numpy as np

__all__ = ["ClassProbabilities", "ProbabilisticSegmenter", "has_probabilities", "probability_module",
           "torchscript_probabilities"]


@dataclass(frozen=True)
class ClassProbabilities:
    """A segmenter's output with class probabilities (see the module docstring)."""

    mask: np.ndarray
    probabilities: Optional[np.ndarray] = None
    channel_ids: tuple[int, ...] = ()

    def one_hot(self) -> tuple[np.ndarray, tuple[int, ...]]:
        """(probabilities, channel_ids): the stored ones, or the one-hot of the mask over its classes."""
        if self.probabilities is not None:
            return self.probabilities, self.channel_ids
        ids = tuple(int(i) for i in np.unique(self.mask))
        lut = np.zeros(256, np.int64)
        lut[list(ids)] = np.arange(len(ids))
        one_hot = np.zeros(self.mask.shape + (len(ids),), np.float32)
        np.put_along_axis(one_hot, lut[self.mask][..., None], 1.0, axis=2)
        return one_hot, ids


@runtime_checkable
class ProbabilisticSegmenter(Protocol):
    """A segmenter that can also return class probabilities."""

    def segment_probabilities(self, image: np.ndarray, output_size: tuple[int, int] | None = None, *,
                              labels: np.ndarray | None = None) -> ClassProbabilities | None:
        ...


def has_probabilities(segmenter: Any) -> bool:
    """True when ``segmenter`` has a probability output: a ``segment_probabilities`` method, and for an
    exported TorchScript model a ``net`` submodule to take the class scores from (checked by building
    the probability module, which is then cached)."""
    if not callable(getattr(segmenter, "segment_probabilities", None)):
        return False
    if _is_torchscript_segmenter(segmenter):
        try:
            probability_module(segmenter)
        except ValueError:
            return False
    return True


def _is_torchscript_segmenter(segmenter: Any) -> bool:
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    return isinstance(segmenter, TorchScriptSegmenter)


def _head_class():
    import torch
    from torch import nn
    from torch.nn import functional as F

    class ProbabilityHead(nn.Module):
        """uint8 RGB -> (mask at the output size, (h, w, K) float32 softmax at the network size)."""

        def __init__(self, net: nn.Module, input_width: int, input_height: int, train_to_raw: torch.Tensor,
                     channels_last: bool = True, dtype: torch.dtype = torch.float32) -> None:
            super().__init__()
            self.net = net
            self.input_width = int(input_width)
            self.input_height = int(input_height)
            self.channels_last = bool(channels_last)  # as the tuned variant feeds the network
            self.register_buffer("train_to_raw", train_to_raw.clone())
            self.register_buffer("dtype_probe", torch.zeros(1, dtype=dtype))

        def forward(self, image: torch.Tensor, out_height: int, out_width: int) -> tuple[torch.Tensor, torch.Tensor]:
            height, width = image.shape[0], image.shape[1]
            if out_height <= 0:
                out_height, out_width = height, width
            x = image.unsqueeze(0).permute(0, 3, 1, 2).float() / 255.0
            if height != self.input_height or width != self.input_width:
                x = F.interpolate(x, size=[self.input_height, self.input_width], mode="bilinear",
                                  align_corners=False, antialias=True)
            x = x.to(self.dtype_probe.dtype)
            if self.channels_last:
                x = x.contiguous(memory_format=torch.channels_last)
            else:
                x = x.contiguous()
            logits = self.net(x)
            ids = logits.argmax(dim=1, keepdim=True).float()
            if out_height != self.input_height or out_width != self.input_width:
                ids = F.interpolate(ids, size=[out_height, out_width], mode="nearest-exact")
            # The softmax over the channel axis where it lies in memory: channels-last logits (what the
            # channels-last and bf16 variants give) take the last-dim kernel and need no copy after it;
            # a softmax over dim 1 of them and a permute copy cost 2.2x as much (Xeon, 320 x 200 x 19).
            if logits.is_contiguous(memory_format=torch.channels_last):
                probabilities = torch.softmax(logits.permute(0, 2, 3, 1), dim=-1, dtype=torch.float32)[0]
            else:
                probabilities = torch.softmax(logits.float(), dim=1)[0].permute(1, 2, 0)
            probabilities = probabilities.contiguous()
            return self.train_to_raw[ids[0, 0].long()], probabilities

    return ProbabilityHead


# Variants whose module keeps the wrapper's `net` (the head can wrap it) and those that fold it away.
_FROZEN_VARIANTS = ("frozen", "frozen-ofi", "bf16")


def _build_module(segmenter: Any) -> Any:
    """The probability module for the variant the segmenter runs (see the module docstring)."""
    import torch

    from hybridtrav.segmentation.cpu_inference import optimize_for_cpu

    chosen = segmenter.tuning.chosen if segmenter.tuning is not None else "plain"
    head_class = _head_class()
    train_to_raw = torch.from_numpy(np.asarray(segmenter.train_to_raw, dtype=np.uint8))
    width, height = segmenter.input_size
    tuned = segmenter._module
    tuned_net = None if chosen in _FROZEN_VARIANTS else getattr(tuned, "net", None)
    if tuned_net is not None:  # the very network the mask path runs (weights shared)
        probe = getattr(tuned, "dtype_probe", None)
        dtype = probe.dtype if isinstance(probe, torch.Tensor) else torch.float32
        head = head_class(tuned_net, width, height, train_to_raw, channels_last=chosen != "nchw", dtype=dtype)
        return torch.jit.script(head.eval()).to(segmenter.device)
    loaded = torch.jit.load(str(segmenter.path), map_location="cpu")
    net = getattr(loaded, "net", None)
    if net is None:
        raise ValueError(f"{segmenter.path}: this model has no probability output (no 'net' submodule in the "
                         "exported wrapper); re-export it with `hybridtrav export-model`, or use fusion.mode eq5")
    module = torch.jit.script(head_class(net, width, height, train_to_raw).eval())
    if chosen == "frozen":
        return torch.jit.freeze(module)
    if chosen in ("frozen-ofi", "bf16"):
        return optimize_for_cpu(module, segmenter.precision)[0]
    return module.to(segmenter.device)


def probability_module(segmenter: Any) -> Any:
    """The segmenter's probability module, built on first use and cached on it."""
    module = getattr(segmenter, "_probability_module", None)
    if module is None:
        module = _build_module(segmenter)
        segmenter._probability_module = module
    return module


def torchscript_probabilities(segmenter: Any, image: np.ndarray, output_size: tuple[int, int] | None) -> ClassProbabilities:
    """ClassProbabilities of a TorchScriptSegmenter (module built and cached on first use)."""
    from hybridtrav.segmentation.segmenter import _check_output_size, check_image

    check_image(image)
    _check_output_size(output_size)
    module = probability_module(segmenter)
    torch = segmenter._torch
    out_w, out_h = (int(output_size[0]), int(output_size[1])) if output_size is not None else (0, 0)
    with torch.inference_mode():
        tensor = torch.from_numpy(np.ascontiguousarray(image)).to(segmenter.device)
        mask, probabilities = module(tensor, out_h, out_w)
    return ClassProbabilities(
        np.ascontiguousarray(mask.cpu().numpy(), dtype=np.uint8),
        np.ascontiguousarray(probabilities.cpu().numpy(), dtype=np.float32),
        tuple(int(i) for i in np.asarray(segmenter.train_to_raw)),
    )
