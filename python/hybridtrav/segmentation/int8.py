"""An int8 variant of an exported ERFNet (PyTorch quantisation, fbgemm engine, FX graph mode), and its check.

``quantize_int8(module, calibration)`` rebuilds the eager ERFNet from the weights inside an exported
TorchScript file, quantises it statically for fbgemm (per-channel int8 weights, per-tensor
uint8 activations whose ranges come from the calibration frames; Conv+BatchNorm+ReLU fused), wraps
it in the same preprocessing as the export (so it takes the same uint8 image and gives the same
raw-id mask) and scripts it. ``pixel_agreement`` is the fraction of pixels on which two segmenters give the
same id, over a set of frames. An int8 model is worth using only where its masks agree with fp32's
on held-out frames (``MIN_AGREEMENT``); :mod:`hybridtrav.segmentation.autotune` checks that before
it times the variant.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Callable, Sequence

import numpy as np
import torch
from torch import nn

__all__ = [
    "MIN_AGREEMENT",
    "quantize_int8",
    "pixel_agreement",
    "int8_supported",
    "int8_engine",
    "int8_reduce_range",
]

MIN_AGREEMENT = 0.98  # fraction of pixels on which int8 and fp32 must give the same class


def int8_supported() -> bool:
    """True when this torch build has an x86 quantised engine (fbgemm, or x86 which wraps it)."""
    return int8_engine() is not None


def int8_engine(engines: Sequence[str] | None = None) -> str | None:
    """The quantised engine the int8 path uses: fbgemm where this torch has it, else x86, else None.

    Not ``x86`` first: that engine hands some operators to oneDNN on CPUs with AVX-512 VNNI / AMX,
    and there the int8 ERFNet's masks agreed with fp32 on 0.4 % of the pixels (Intel Xeon with
    amx_int8, torch 2.13; oneDNN refuses the upsampler's transposed convolution with output padding
    when asked directly). fbgemm, the engine ``x86`` wraps, gave 98.3-99.1 % on the same frames,
    and is what ``x86`` runs on AVX2-only CPUs anyway.
    """
    engines = torch.backends.quantized.supported_engines if engines is None else engines
    for engine in ("fbgemm", "x86"):
        if engine in engines:
            return engine
    return None


def int8_reduce_range(flags: set[str] | None = None) -> bool:
    """Whether activations use 7 bits instead of 8: needed where the int8 dot product is AVX2's
    ``vpmaddubsw``, whose int16 sums saturate; not where the CPU has AVX-512 VNNI (int32 sums), where
    the full range gave 99.1 % agreement against 98.3 % reduced (same frames as ``int8_engine``).
    AVX-VNNI without AVX-512 (some desktop CPUs) does not count: fbgemm's VNNI kernels are AVX-512's."""
    from hybridtrav.segmentation.cpu_inference import cpu_flags

    flags = cpu_flags() if flags is None else flags
    return "avx512_vnni" not in set(flags)


class _Body(nn.Module):
    """ERFNet's encoder and decoder without the input-shape check (FX cannot trace the check)."""

    def __init__(self, net: nn.Module) -> None:
        super().__init__()
        self.encoder = net.encoder
        self.decoder = net.decoder

    # No annotations: FX prints them into its generated code as names TorchScript cannot resolve.
    def forward(self, x):  # noqa: ANN001, ANN201
        return self.decoder(self.encoder(x))


def _eager_erfnet(module: torch.jit.ScriptModule) -> nn.Module:
    from hybridtrav.segmentation.erfnet import ERFNet

    if getattr(module, "model_name", None) != "erfnet":
        name = getattr(module, "model_name", "?")
        raise ValueError(f"the int8 path is for ERFNet models, this one is {name!r}")
    state = {k: v.float() for k, v in module.net.state_dict().items()}
    net = ERFNet(int(module.num_classes))
    net.load_state_dict(state)
    return _Body(net).eval()


def quantize_int8(
    module: torch.jit.ScriptModule, calibration: Sequence[np.ndarray]
) -> torch.jit.ScriptModule:
    """The int8 TorchScript twin of the exported ERFNet ``module`` (see the module docstring).

    ``calibration``: (H, W, 3) uint8 RGB frames like those the model will see (a few suffice).
    Raises ValueError for a non-ERFNet model or no frames, RuntimeError where this torch has no
    x86 quantised kernels. Sets ``torch.backends.quantized.engine`` only while it quantises.
    """
    if not calibration:
        raise ValueError("quantize_int8 needs at least one calibration frame")
    engine = int8_engine()
    if engine is None:
        raise RuntimeError("this torch build has no x86 quantised kernels (fbgemm or x86 engine)")
    previous = torch.backends.quantized.engine
    torch.backends.quantized.engine = engine  # packs the weights for this engine
    try:
        return _quantize(module, calibration)
    finally:  # the process's other quantised code keeps its engine
        torch.backends.quantized.engine = previous


def _quantize(
    module: torch.jit.ScriptModule, calibration: Sequence[np.ndarray]
) -> torch.jit.ScriptModule:
    from torch.ao.quantization import QConfig, QConfigMapping
    from torch.ao.quantization.observer import MinMaxObserver, PerChannelMinMaxObserver
    from torch.ao.quantization.quantize_fx import convert_fx, prepare_fx

    from hybridtrav.segmentation.export import SegmentationWrapper

    # ERFNet's downsampler concatenates a convolution and a max-pool whose int8 scales differ;
    # the quantised cat requantises them and torch warns on every call. The agreement check
    # measures the effect (docs/segmentation.md has the figures per CPU).
    warnings.filterwarnings("ignore", message="All inputs of this cat operator must share")
    body = _eager_erfnet(module)
    width, height = int(module.input_width), int(module.input_height)
    # MinMax observers: the histogram observer of the default mapping costs about a minute per
    # frame on a 2-core CPU and gave no better agreement on the synthetic frames.
    activation = MinMaxObserver.with_args(dtype=torch.quint8, reduce_range=int8_reduce_range())
    per_channel = QConfig(
        activation=activation,
        weight=PerChannelMinMaxObserver.with_args(
            dtype=torch.qint8, qscheme=torch.per_channel_symmetric
        ),
    )
    # The quantised transposed convolution takes per-tensor weights only.
    per_tensor = QConfig(
        activation=activation,
        weight=MinMaxObserver.with_args(dtype=torch.qint8, qscheme=torch.per_tensor_symmetric),
    )
    mapping = QConfigMapping().set_global(per_channel)
    mapping = mapping.set_object_type(nn.ConvTranspose2d, per_tensor)
    # The first block (3 input channels: little work) and the last layer (the logits whose argmax is
    # the mask) stay fp32: with both in int8, 1.9 % of a real frame's pixels changed class on the
    # Xeon, with them in fp32 1.2 % (3.5 % -> 2.7 % with AVX2's 7-bit activations), same frames.
    for fp32_layer in ("encoder.initial_block", "decoder.output_conv"):
        mapping = mapping.set_module_name(fp32_layer, None)
    example = (torch.zeros(1, 3, height, width),)
    with warnings.catch_warnings():  # FX quantisation is deprecated upstream in favour of torchao
        warnings.simplefilter("ignore")
        prepared = prepare_fx(copy.deepcopy(body), mapping, example)
        calibrating = SegmentationWrapper(prepared, "erfnet", width, height).eval()
        with torch.inference_mode():
            for frame in calibration:
                calibrating(torch.from_numpy(np.ascontiguousarray(frame)))
        quantized = convert_fx(prepared)
        wrapper = SegmentationWrapper(quantized, "erfnet", width, height).eval()
        return torch.jit.script(wrapper)


def pixel_agreement(
    reference: Callable[..., torch.Tensor],
    candidate: Callable[..., torch.Tensor],
    frames: Sequence[np.ndarray],
) -> float:
    """Fraction of pixels, over all ``frames``, where both modules' raw-id masks are equal."""
    if not frames:
        raise ValueError("pixel_agreement needs at least one frame")
    same = total = 0
    with torch.inference_mode():
        for frame in frames:
            image = torch.from_numpy(np.ascontiguousarray(frame))
            a, b = reference(image, 0, 0), candidate(image, 0, 0)
            if a.shape != b.shape:
                raise ValueError(f"masks differ in shape: {tuple(a.shape)} vs {tuple(b.shape)}")
            same += int((a == b).sum())
            total += a.numel()
    return same / total
