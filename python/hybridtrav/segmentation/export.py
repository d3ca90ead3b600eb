"""Export a trained network as ONE self-contained TorchScript file (``hybridtrav export-model``).

The file holds a scripted :class:`SegmentationWrapper`: the network plus its preprocessing and class
metadata, so ``torch.jit.load`` alone runs it, from Python or C++ (libtorch). Its ``forward(image,
out_height=0, out_width=0)`` takes an (H, W, 3) uint8 RGB tensor and returns an (H, W) uint8 mask of
raw RELLIS-3D ids (or out_height x out_width when both are > 0). Inside: scale to [0, 1] (no
mean/std, as in training), bilinear resize with antialiasing to the network size (as PIL's bilinear
resize of the training loader), channels-last, the network, the argmax at network resolution, a
nearest (``nearest-exact``, pixel-centre aligned) upsampling of the class ids to the output size,
and the train-id -> raw-id table. Taking the argmax before upsampling is far cheaper on a CPU than
upsampling 19 logit planes; it differs from "upsample logits, then argmax" only along class
boundaries, by at most one network pixel. Attributes readable after loading: ``format``,
``model_name``, ``input_width``, ``input_height``, ``num_classes``, ``class_names`` (by train id),
``train_to_raw``; the same metadata is stored as ``extra/metadata.json``.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import torch
from torch import nn
from torch.nn import functional as F

from hybridtrav.segmentation.checkpoint import _default_permissions, load_checkpoint
from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES
from hybridtrav.segmentation.train_config import build_model
from hybridtrav.semantics.ontology import NUM_TRAIN_CLASSES, train_to_raw

__all__ = [
    "FORMAT",
    "SegmentationWrapper",
    "export_module",
    "export_model",
    "load_exported_weights",
]

FORMAT = "hybridtrav-segmenter-1"


class _FirstOutput(nn.Module):
    """Keep only the segmentation logits of a network that also returns auxiliary outputs."""

    def __init__(self, net: nn.Module) -> None:
        super().__init__()
        self.net = net

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)[0]


class SegmentationWrapper(nn.Module):
    """uint8 RGB image -> uint8 raw-id mask; see the module docstring for every step."""

    def __init__(
        self,
        net: nn.Module,
        model_name: str,
        input_width: int,
        input_height: int,
        channels_last: bool = True,
    ) -> None:
        super().__init__()
        if input_width % 8 or input_height % 8:
            raise ValueError(
                f"network input size must be divisible by 8, got {input_width}x{input_height}"
            )
        self.net = net
        self.format = FORMAT
        self.model_name = model_name
        self.input_width = int(input_width)
        self.input_height = int(input_height)
        # NCHW input is a variant that the autotuner times (segmentation/autotune.py).
        self.channels_last = bool(channels_last)
        self.num_classes = NUM_TRAIN_CLASSES
        self.class_names = list(TRAIN_CLASS_NAMES)
        self.register_buffer(
            "train_to_raw", torch.from_numpy(train_to_raw(torch.arange(NUM_TRAIN_CLASSES).numpy()))
        )
        # Follows the network's dtype when the CPU path converts the module to bfloat16.
        self.register_buffer("dtype_probe", torch.zeros(1))

    def forward(self, image: torch.Tensor, out_height: int = 0, out_width: int = 0) -> torch.Tensor:
        if image.dim() != 3 or image.shape[2] != 3:
            raise ValueError(f"image must be an (H, W, 3) RGB tensor, got shape {image.shape}")
        if image.dtype != torch.uint8:
            raise TypeError(f"image must be uint8, got {image.dtype}")
        if (out_height > 0) != (out_width > 0):
            raise ValueError("give both out_height and out_width, or neither")
        height, width = image.shape[0], image.shape[1]
        if out_height <= 0:
            out_height, out_width = height, width
        # unsqueeze before permute: a (1, 3, H, W) view with channels-last strides and a proper
        # batch stride (permute-then-unsqueeze gives batch stride 3, which oneDNN reorders slowly).
        x = image.unsqueeze(0).permute(0, 3, 1, 2).float() / 255.0
        if height != self.input_height or width != self.input_width:
            x = F.interpolate(
                x,
                size=[self.input_height, self.input_width],
                mode="bilinear",
                align_corners=False,
                antialias=True,
            )
        x = x.to(self.dtype_probe.dtype)
        if self.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        else:
            x = x.contiguous()
        ids = self.net(x).argmax(dim=1, keepdim=True).float()
        if out_height != self.input_height or out_width != self.input_width:
            ids = F.interpolate(ids, size=[out_height, out_width], mode="nearest-exact")
        return self.train_to_raw[ids[0, 0].long()]


def _metadata(wrapper: SegmentationWrapper) -> dict:
    return {
        "format": FORMAT,
        "model_name": wrapper.model_name,
        "input_width": wrapper.input_width,
        "input_height": wrapper.input_height,
        "num_classes": wrapper.num_classes,
        "class_names": wrapper.class_names,
        "train_to_raw": wrapper.train_to_raw.tolist(),
    }


def export_module(
    net: nn.Module, output: Path, model_name: str, input_width: int = 640, input_height: int = 400
) -> Path:
    """Script ``net`` (eval mode, CPU, float32) inside the wrapper and write it atomically to ``output``."""
    net = net.cpu().float().eval()
    if isinstance(getattr(net, "encoder_only", None), bool) and net.encoder_only:
        raise ValueError(
            "cannot export an encoder-only network: train (or load) the full network first"
        )
    if model_name == "gscnn":
        net = _FirstOutput(net)
    wrapper = SegmentationWrapper(net, model_name, input_width, input_height).eval()
    scripted = torch.jit.script(wrapper)
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=output.name, suffix=".tmp", dir=output.parent)
    os.close(fd)
    try:
        torch.jit.save(
            scripted, tmp, _extra_files={"metadata.json": json.dumps(_metadata(wrapper))}
        )
        torch.jit.load(tmp)  # the file must load on its own before it replaces anything
        _default_permissions(tmp)
        os.replace(tmp, output)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return output


def export_model(
    checkpoint: Path, output: Path, width: int | None = None, height: int | None = None
) -> Path:
    """Export the weights of a training checkpoint (``best.pt``) to one TorchScript file."""
    state = load_checkpoint(checkpoint)
    model_name = str(state.get("model_name", "erfnet"))
    if state.get("encoder_only"):
        raise ValueError(
            f"{checkpoint} holds an encoder-stage network; export the decoder stage's best.pt"
        )
    net = build_model(model_name, int(state.get("num_classes", NUM_TRAIN_CLASSES)))
    net.load_state_dict(state["model"])
    width = int(width or state.get("width", 640))
    height = int(height or state.get("height", 400))
    return export_module(net, output, model_name, width, height)


def load_exported_weights(net: nn.Module, path: Path, model_name: str) -> int:
    """Copy the network weights of an exported model file into ``net``; return how many tensors.

    For fine-tuning a shipped model (``hybridtrav train --init-model``). The file is checked as
    ``TorchScriptSegmenter`` checks it (zip, TorchScript code, hybridtrav metadata) before loading;
    the model kind and every tensor's shape must match ``net``.
    """
    from hybridtrav.segmentation.segmenter import _read_metadata

    path = Path(path)
    meta = _read_metadata(path)
    if meta.get("model_name") != model_name:
        raise ValueError(f"{path} holds a {meta.get('model_name')!r} model, not {model_name!r}")
    exported = torch.jit.load(str(path), map_location="cpu")
    state = exported.net.state_dict()
    if model_name == "gscnn":  # exported inside _FirstOutput
        state = {k.removeprefix("net."): v for k, v in state.items()}
    try:
        net.load_state_dict({k: v.float() for k, v in state.items()})
    except RuntimeError as error:
        raise ValueError(f"{path}: weights do not fit the network: {str(error).splitlines()[0]}")
    return len(state)
