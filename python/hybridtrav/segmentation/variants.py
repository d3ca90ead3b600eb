"""The candidate ways to run an exported segmenter, and the choice among them for a device.

See :mod:`hybridtrav.segmentation.autotune` for how they are timed and chosen. Each candidate's
``build`` loads its own copy of the module (bf16 conversion changes a module in place).

- ``plain``: the TorchScript module as exported (fp32, channels-last input), the baseline;
- ``nchw``: the same network fed contiguous (NCHW) input;
- ``frozen``: ``torch.jit.freeze`` (constants folded, BatchNorm folded into convolutions);
- ``frozen-ofi``: frozen plus ``torch.jit.optimize_for_inference``;
- ``bf16``: bfloat16 weights, frozen and optimised, only where the CPU has native bf16;
- ``int8``: the int8-quantised ERFNet (fbgemm) (:mod:`hybridtrav.segmentation.int8`), only when calibration
  frames are given and its masks agree with fp32 on >= 98 % of the held-out pixels;
- on CUDA: ``cuda-fp32`` (the baseline) and ``cuda-fp16`` (half precision).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import torch

from hybridtrav.segmentation.autotune import (
    Candidate,
    Runner,
    TuneReport,
    VariantRejected,
    autotune,
    thread_counts,
)

__all__ = ["cpu_candidates", "cuda_candidates", "pick_variant"]


def _nchw(module: torch.jit.ScriptModule) -> Runner:
    from hybridtrav.segmentation.export import SegmentationWrapper

    wrapper = SegmentationWrapper(
        module.net, module.model_name, module.input_width, module.input_height, channels_last=False
    )
    return torch.jit.script(wrapper.eval())


def cpu_candidates(
    load: Callable[[], torch.jit.ScriptModule],
    precision: str = "auto",
    int8_frames: Sequence[np.ndarray] | None = None,
) -> list[Candidate]:
    """The CPU variants of the module that ``load()`` returns afresh (each build gets its own copy).

    ``precision``: ``auto`` (fp32 variants, bf16 where supported, int8 when ``int8_frames``),
    ``fp32`` (fp32 variants only), ``bf16`` (bf16 only; ValueError if the CPU lacks it) or
    ``int8`` (int8 only; needs ``int8_frames``).
    """
    from hybridtrav.segmentation.cpu_inference import cpu_supports_bf16, optimize_for_cpu

    if precision not in ("auto", "fp32", "bf16", "int8"):
        raise ValueError(f"precision must be 'auto', 'fp32', 'bf16' or 'int8', got {precision!r}")
    if precision == "bf16" and not cpu_supports_bf16():
        raise ValueError("precision 'bf16' asked for, but this CPU has no native bfloat16 support")
    if precision == "int8" and not int8_frames:
        raise ValueError("precision 'int8' needs calibration frames (int8_frames)")
    fp32 = [
        Candidate("plain", lambda: load().eval()),
        Candidate("nchw", lambda: _nchw(load().eval())),
        Candidate("frozen", lambda: torch.jit.freeze(load().eval())),
        Candidate("frozen-ofi", lambda: optimize_for_cpu(load(), "fp32")[0]),
    ]
    bf16 = [Candidate("bf16", lambda: optimize_for_cpu(load(), "bf16")[0], "bf16")]
    int8_notes: dict[str, str] = {}
    int8 = [
        Candidate(
            "int8",
            lambda: _checked_int8(load(), list(int8_frames or []), int8_notes),
            "int8",
            int8_notes,
        )
    ]
    if precision == "fp32":
        return fp32
    if precision == "bf16":
        return bf16
    if precision == "int8":
        return int8
    return fp32 + (bf16 if cpu_supports_bf16() else []) + (int8 if int8_frames else [])


def _checked_int8(
    module: torch.jit.ScriptModule, frames: list[np.ndarray], notes: dict[str, str]
) -> Runner:
    """Calibrate on every other frame, check agreement with fp32 on the rest (all, if only one)."""
    from hybridtrav.segmentation.int8 import MIN_AGREEMENT, pixel_agreement, quantize_int8

    calibration, held_out = frames[::2], frames[1::2] or frames
    quantized = quantize_int8(module, calibration)
    agreement = pixel_agreement(module, quantized, held_out)
    notes["agreement"] = f"{agreement:.6f}"
    if agreement < MIN_AGREEMENT:
        raise VariantRejected(
            f"int8 masks agree with fp32 on {agreement:.1%} of pixels (< {MIN_AGREEMENT:.0%})"
        )
    return quantized


def cuda_candidates(
    load: Callable[[], torch.jit.ScriptModule], device: torch.device
) -> list[Candidate]:
    """The GPU variants: the module as exported (fp32, the baseline) and in half precision."""
    return [
        Candidate("cuda-fp32", lambda: load().to(device).eval()),
        Candidate("cuda-fp16", lambda: load().to(device).half().eval(), "fp16"),
    ]


# (model file, its mtime, device, precision, thread limit, input size) -> (variant, threads) chosen
# earlier in this process: a program that loads the same model again (tests, a pool of pipelines)
# builds the chosen variant at once instead of timing every candidate again.
_CHOSEN: dict[tuple, tuple[str, int]] = {}


def pick_variant(
    load: Callable[[], torch.jit.ScriptModule],
    loaded: torch.jit.ScriptModule,
    device: torch.device,
    precision: str = "auto",
    num_threads: int | None = None,
    int8_frames: Sequence[np.ndarray] | None = None,
    image_size: tuple[int, int] = (640, 400),
    rounds: int = 5,
    memo_key: tuple | None = None,
) -> tuple[Runner, TuneReport]:
    """The fastest variant of an exported segmenter on ``device`` (what TorchScriptSegmenter runs).

    ``loaded`` is the module as loaded (the ``plain`` baseline); ``load`` gives fresh copies for
    the variants that change a module in place. On CUDA, ``precision`` ``fp32`` keeps the fp32
    module; anything else also times half precision. An explicit CPU ``bf16`` or ``int8`` runs
    that variant (an error if it cannot be built), with only the thread count tuned.
    ``memo_key`` (the model file and its settings; None: always tune) reuses a choice made earlier
    in this process for the same key: that variant is built and checked once, not timed again.
    """
    memo = memo_key is not None and int8_frames is None
    candidates = _candidates(load, loaded, device, precision, int8_frames)
    if memo and memo_key in _CHOSEN:
        name, threads = _CHOSEN[memo_key]
        again = [c for c in candidates if c.name == name]
        if again:
            runner, report = autotune(again, image_size, [threads], rounds=1, device=device)
            report.notes["memo"] = "the choice made earlier in this process for this model file"
            return runner, report
    if device.type == "cuda":
        runner, report = autotune(candidates, image_size, rounds=rounds, device=device)
    else:
        runner, report = autotune(candidates, image_size, thread_counts(num_threads), rounds=rounds)
    if memo:
        _CHOSEN[memo_key] = (report.chosen, report.threads)
    return runner, report


def _candidates(load, loaded, device: torch.device, precision: str, int8_frames) -> list[Candidate]:
    """The variants to time on ``device`` (the first is the baseline)."""
    if device.type == "cuda":
        candidates = cuda_candidates(load, device)
        candidates[0] = Candidate("cuda-fp32", lambda: loaded.to(device).eval())
        return candidates[:1] if precision == "fp32" else candidates
    if device.type != "cpu":
        raise ValueError(f"device must be 'cpu' or 'cuda[:i]', got {device}")
    candidates = cpu_candidates(load, precision, int8_frames)
    if candidates[0].name == "plain":
        candidates[0] = Candidate("plain", lambda: loaded.eval())
    # else an explicit bf16/int8 request: that variant alone (only its thread count is tuned), and
    # a failure to build it is the caller's error, not a silent fallback.
    return candidates
