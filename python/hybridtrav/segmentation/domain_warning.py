"""Say once when the shipped synthetic model is used on data that is not from the simulator.

The shipped ``erfnet_demo.pt`` was trained on frames of the synthetic world only. On the real
RELLIS-3D frame it labels about half of the pixels right (trees and bushes become sky and grass),
and a user who runs ``hybridtrav run`` on real data would otherwise get those masks silently.

"From the simulator" is decided by the source itself: ``hybridtrav sim`` (sim/writer.py) writes
``sim_meta.yaml`` into every sequence folder, and nothing else does. A ROS bag, a live ROS topic
(``source=None``) or a RELLIS-3D folder without that file counts as real data.
"""

from __future__ import annotations

import logging
from pathlib import Path

__all__ = ["SIM_MARKER", "source_is_simulated", "uses_shipped_model", "warn_if_out_of_domain"]

log = logging.getLogger("hybridtrav.segmentation")

SIM_MARKER = "sim_meta.yaml"  # written by sim/writer.py write_static into every simulated sequence

_MESSAGE = (
    "the shipped segmentation model (%s) was trained on synthetic worlds only; on real data "
    "(here %s) its masks are unreliable (47 %% of the labelled pixels right on the real "
    "RELLIS-3D sample frame). Train ERFNet on real data and pass it with --model: see README "
    "'Training ERFNet on RELLIS-3D' (hybridtrav train /data/Rellis-3D --out runs/erfnet_rellis; "
    "hybridtrav export-model runs/erfnet_rellis/decoder/best.pt models/erfnet_rellis.pt)"
)
_warned = False


def source_is_simulated(source: str | Path | None) -> bool:
    """True for a sequence folder written by the simulator (it holds ``sim_meta.yaml``)."""
    if source is None:
        return False
    path = Path(source)
    folder = path if path.is_dir() else path.parent
    return (folder / SIM_MARKER).is_file()


def uses_shipped_model(segmenter: object) -> bool:
    """True when ``segmenter`` runs the model file shipped in the package."""
    from hybridtrav.pipeline.build import demo_model_path

    path = getattr(segmenter, "path", None)
    if path is None:
        return False
    try:
        return Path(path).resolve() == demo_model_path().resolve()
    except OSError:
        return False


def warn_if_out_of_domain(segmenter: object, source: str | Path | None) -> bool:
    """Log the warning (once per process) if the shipped model meets non-simulator data.

    ``source``: the input path (sequence folder or bag), or None for live data. Returns True
    when this call logged it.
    """
    global _warned
    if _warned or not uses_shipped_model(segmenter) or source_is_simulated(source):
        return False
    _warned = True
    log.warning(_MESSAGE, Path(getattr(segmenter, "path")).name, source or "live data")
    return True
