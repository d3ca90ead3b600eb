"""The ``Segmenter`` interface: RGB image -> mask of raw RELLIS-3D class ids.

``segment(image, output_size=None)`` takes an (H, W, 3) uint8 RGB array and returns a C-contiguous
(H, W) uint8 array of raw ids, or one of ``output_size = (width, height)`` (e.g. the 640x400 mask a
projector with a correspondingly scaled camera matrix uses). ``labels`` is the frame's ground-truth
mask where the source has one; only the oracle reads it. Implementations:

- :class:`TorchScriptSegmenter`: any file written by ``hybridtrav export-model``, run on the CPU
  through the fast path (bfloat16 where supported, frozen graph) or on a CUDA device;
- :class:`OracleSegmenter`: returns the ground-truth label images (the frame's, or files), to
  evaluate the rest of the system apart from the network;
- :class:`NoSegmenter`: never a mask (a geometry-only map).
"""

from __future__ import annotations

import json
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from PIL import Image

__all__ = ["Segmenter", "TorchScriptSegmenter", "OracleSegmenter", "NoSegmenter", "check_image"]


@runtime_checkable
class Segmenter(Protocol):
    """Anything that turns an RGB image into a raw-id mask."""

    def segment(
        self, image: np.ndarray, output_size: tuple[int, int] | None = None, *, labels: np.ndarray | None = None
    ) -> np.ndarray | None:
        """(H, W, 3) uint8 RGB -> (H, W) uint8 raw ids, or (height, width) of ``output_size=(w, h)``."""
        ...


def check_image(image: np.ndarray, name: str = "image") -> np.ndarray:
    """Refuse anything but an (H, W, 3) uint8 RGB array (TypeError/ValueError naming the problem)."""
    if not isinstance(image, np.ndarray):
        raise TypeError(f"{name} must be a numpy array, got {type(image).__name__}")
    if image.dtype != np.uint8:
        raise TypeError(f"{name} must be uint8 RGB, got dtype {image.dtype}")
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"{name} must have shape (H, W, 3) (RGB), got {image.shape}")
    if image.shape[0] < 8 or image.shape[1] < 8:
        raise ValueError(f"{name} is too small: {image.shape[1]}x{image.shape[0]} pixels")
    return image


def _check_output_size(output_size: tuple[int, int] | None) -> None:
    if output_size is not None and (len(output_size) != 2 or min(int(v) for v in output_size) < 1):
        raise ValueError(f"output_size must be (width, height) of positive ints, got {output_size}")


def _read_metadata(path: Path) -> dict:
    """Check that ``path`` is a TorchScript archive written by export-model and return its metadata.

    Done before ``torch.jit.load`` so that a pickle, a ``torch.save`` checkpoint or random bytes is
    refused with a clear message; nothing here or later goes through Python's pickle.
    """
    if not path.is_file():
        raise FileNotFoundError(f"model file not found: {path}")
    if not zipfile.is_zipfile(path):
        raise ValueError(
            f"{path} is not a TorchScript model (not a zip archive: corrupt, or a pickle?)"
        )
    with zipfile.ZipFile(path) as archive:
        names = archive.namelist()
        if not any("/code/" in n for n in names):
            raise ValueError(
                f"{path} is not a TorchScript model (no code/ entries; a torch.save checkpoint? "
                "turn it into a model with `hybridtrav export-model`)"
            )
        meta_names = [n for n in names if n.endswith("extra/metadata.json")]
        if not meta_names:
            raise ValueError(
                f"{path} is TorchScript but was not written by hybridtrav export-model (no metadata)"
            )
        return json.loads(archive.read(meta_names[0]))


class TorchScriptSegmenter:
    """A segmenter backed by an exported TorchScript file.

    ``optimize=True`` times the variants that build on this machine and keeps the fastest, never
    slower than the module as loaded (:mod:`hybridtrav.segmentation.autotune`; ``tuning`` holds
    the report); ``optimize=False`` runs the module exactly as loaded. ``precision``: ``auto``
    (fp32 variants, bfloat16 where the CPU has it, int8 when ``int8_frames`` calibration frames
    are given and agree), ``fp32``, ``bf16`` or ``int8``; ``device``: ``cpu`` or ``cuda[:i]``
    (float32 and half precision timed); ``num_threads``: the most CPU threads to try (default:
    all cores this process may use); ``warmup`` untimed runs at the network size let the
    TorchScript profiling executor specialise the graph before real frames arrive. Metadata (``model_name``, ``input_size`` (w, h),
    ``class_names``, ``train_to_raw``) comes from the file.
    """

    def __init__(
        self,
        path: str | Path,
        device: str = "cpu",
        precision: str = "auto",
        num_threads: int | None = None,
        optimize: bool = True,
        warmup: int = 2,
        int8_frames: Sequence[np.ndarray] | None = None,
    ) -> None:
        import torch

        from hybridtrav.segmentation.variants import pick_variant
        from hybridtrav.segmentation.cpu_inference import choose_threads
        from hybridtrav.segmentation.export import FORMAT
        from hybridtrav.segmentation.model_check import check_class_table

        self.path = Path(path)
        meta = _read_metadata(self.path)
        if meta.get("format") != FORMAT:
            raise ValueError(
                f"{self.path}: unsupported model format {meta.get('format')!r}, expected {FORMAT!r}"
            )
        check_class_table(meta, self.path)
        try:
            module = torch.jit.load(str(self.path), map_location="cpu")
        except (
            Exception
        ) as error:  # torch raises RuntimeError with a C++ trace for damaged archives
            raise ValueError(
                f"{self.path} could not be loaded as TorchScript: {str(error).splitlines()[0]}"
            ) from None
        self.model_name: str = meta["model_name"]
        self.input_size: tuple[int, int] = (int(meta["input_width"]), int(meta["input_height"]))
        self.class_names: list[str] = list(meta["class_names"])
        self.train_to_raw = np.asarray(meta["train_to_raw"], dtype=np.uint8)
        self.device = torch.device(device)
        self.num_threads = choose_threads(num_threads)
        self.precision, self.tuning = "fp32", None
        if optimize:
            module, self.tuning = pick_variant(
                lambda: torch.jit.load(str(self.path), map_location="cpu"),
                module, self.device, precision, num_threads, int8_frames, self.input_size,
                memo_key=(str(self.path.resolve()), self.path.stat().st_mtime_ns, str(self.device), precision,
                          num_threads, self.input_size),
            )  # fmt: skip
            self.precision, self.num_threads = self.tuning.precision, self.tuning.threads
        else:
            module = module.to(self.device).eval()
        self._module = module
        self._torch = torch
        blank = np.zeros((self.input_size[1], self.input_size[0], 3), dtype=np.uint8)
        for _ in range(max(0, warmup)):
            self.segment(blank)

    def segment(
        self, image: np.ndarray, output_size: tuple[int, int] | None = None, *, labels: np.ndarray | None = None
    ) -> np.ndarray:
        """Run the network (a network sees only the image: ``labels`` is not read); see :class:`Segmenter`."""
        check_image(image)
        _check_output_size(output_size)
        torch = self._torch
        out_w, out_h = (
            (int(output_size[0]), int(output_size[1])) if output_size is not None else (0, 0)
        )
        with torch.inference_mode():
            tensor = torch.from_numpy(np.ascontiguousarray(image)).to(self.device)
            mask = self._module(tensor, out_h, out_w)
        return np.ascontiguousarray(mask.cpu().numpy(), dtype=np.uint8)

    def segment_probabilities(self, image: np.ndarray, output_size: tuple[int, int] | None = None, *,
                              labels: np.ndarray | None = None):
        """The mask and the softmax at the network's resolution (segmentation/probabilities.py)."""
        from hybridtrav.segmentation.probabilities import torchscript_probabilities

        return torchscript_probabilities(self, image, output_size)


class OracleSegmenter:
    """Returns ground-truth label images instead of a network's output.

    Without ``labels`` it returns the frame's own label mask (``segment(image, labels=mask)``, as the
    pipeline calls it). With ``labels``, raw-id PNGs in the order in which frames will be segmented,
    ``segment(image)`` returns the next one (``key=<file stem>`` picks a label by name instead). The
    label must have the image's size; ``output_size`` resizes it with nearest neighbour.
    """

    def __init__(self, labels: Sequence[str | Path] | None = None) -> None:
        self.from_frames = labels is None
        self.labels = [Path(p) for p in labels or ()]
        self._by_stem = {p.stem: p for p in self.labels}
        self._next = 0
        if self.from_frames:
            return
        if not self.labels:
            raise ValueError("OracleSegmenter needs at least one label path")
        for p in self.labels:
            if not p.is_file():
                raise FileNotFoundError(f"label image not found: {p}")

    @classmethod
    def from_rellis_folder(cls, root: str | Path, split: str = "all") -> "OracleSegmenter":
        """The labels of a RELLIS-layout folder (``split``: a ``.lst`` name or ``all`` for a scan)."""
        from hybridtrav.segmentation.dataset import load_split

        return cls([pair.label for pair in load_split(Path(root), split)])

    def reset(self) -> None:
        """Start again from the first label."""
        self._next = 0

    def segment(
        self,
        image: np.ndarray,
        output_size: tuple[int, int] | None = None,
        key: str | None = None,
        *,
        labels: np.ndarray | None = None,
    ) -> np.ndarray:
        """The label for this frame (the frame's ``labels``, next in order, or by ``key``); see :class:`Segmenter`."""
        if self.from_frames:
            return _frame_labels(labels, output_size)
        check_image(image)
        _check_output_size(output_size)
        if key is not None:
            if key not in self._by_stem:
                raise KeyError(f"no label with stem {key!r} (known: {len(self._by_stem)} labels)")
            path = self._by_stem[key]
        else:
            if self._next >= len(self.labels):
                raise IndexError(
                    f"OracleSegmenter has no more labels (all {len(self.labels)} used; call reset())"
                )
            path = self.labels[self._next]
            self._next += 1
        label = Image.open(path)
        if label.size != (image.shape[1], image.shape[0]):
            raise ValueError(
                f"label {path} is {label.size[0]}x{label.size[1]}, image is {image.shape[1]}x{image.shape[0]}"
            )
        if output_size is not None and tuple(output_size) != label.size:
            label = label.resize((int(output_size[0]), int(output_size[1])), Image.NEAREST)
        return np.ascontiguousarray(np.asarray(label, dtype=np.uint8))

    def segment_probabilities(self, image: np.ndarray, output_size: tuple[int, int] | None = None, *,
                              labels: np.ndarray | None = None):
        """The label mask with one-hot probabilities (``probabilities=None``, see probabilities.py)."""
        from hybridtrav.segmentation.probabilities import ClassProbabilities

        return ClassProbabilities(self.segment(image, output_size, labels=labels))


def _frame_labels(labels: np.ndarray | None, output_size: tuple[int, int] | None) -> np.ndarray:
    if labels is None:
        raise ValueError("the oracle segmenter needs label images, and this frame has none")
    if output_size is None:
        return np.ascontiguousarray(labels, dtype=np.uint8)
    import cv2

    resized = cv2.resize(labels, tuple(int(v) for v in output_size), interpolation=cv2.INTER_NEAREST)
    return np.ascontiguousarray(resized, dtype=np.uint8)


class NoSegmenter:
    """The ``none`` segmenter: never a mask, so the map carries geometry only."""

    def segment(
        self, image: np.ndarray, output_size: tuple[int, int] | None = None, *, labels: np.ndarray | None = None
    ) -> None:
        """No mask (None), whatever the image."""
        return None

    def segment_probabilities(self, image: np.ndarray, output_size: tuple[int, int] | None = None, *,
                              labels: np.ndarray | None = None) -> None:
        """No probabilities either (a geometry-only map: the risk fusion uses the class prior)."""
        return None
