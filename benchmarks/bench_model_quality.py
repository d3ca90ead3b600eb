"""How good the shipped segmentation model is where nobody trained it: held-out worlds and the real frame.

Every figure is measured on data the model never saw while it was trained or selected (the
training worlds, looks and the validation worlds are listed in docs/segmentation.md):

- four held-out simulated drives, each with its own look: world 3 in the default look (frames
  20-39, the test split of the first demo model, so the figures stay comparable), world 402 in a
  randomised look, world 403 in the fixed "shift" look (docs/sim.md) and world 405 in the default
  look with frames 4 m apart (further along the path: water, rubble, ledges);
- three held-out hazard-rich drives (``sim --extra-hazards 20``: logs, people, ponds and rubble
  beside the drive, docs/sim.md), worlds 601 / 602 / 603 in the randomised, default and shift
  looks: the default worlds hold too few log and water pixels to score those classes;
- the real RELLIS-3D frame (one frame: reported, never tuned to).

Per set: the 18-class mIoU (void ignored, classes absent from the set not averaged), the README's
division by 19, pixel accuracy, the IoU of the three hazards the hybrid map needs from the camera
(person, log, water; "absent" when the set has none), and the mean of the per-pixel maximum class
probability at the network's resolution: how sure the network is, to compare synthetic with real.

``python benchmarks/bench_model_quality.py --model other.pt`` scores another exported model the
same way (used to decide whether a newly trained model replaces the shipped one).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

REAL = REPO.parent / "shared" / "data" / "rellis3d_sample"
CACHE = Path(os.environ.get("HYBRIDTRAV_QUALITY_CACHE", "/tmp/hybridtrav_model_quality"))
HAZARDS = ("person", "log", "water")
# (name, simulator settings, frames scored); seeds never used for training or validation
HELD_OUT = (
    ("world 3, default look", {"seed": 3, "frames": 40}, slice(20, 40)),
    ("world 402, randomised look", {"seed": 402, "frames": 20, "speed": 8.0,
                                    "appearance": "randomized"}, slice(None)),
    ("world 403, shifted look", {"seed": 403, "frames": 20, "speed": 8.0,
                                 "appearance": "shift"}, slice(None)),
    ("world 405, default look, 4 m apart", {"seed": 405, "frames": 25, "speed": 40.0},
     slice(None)),
    ("world 601, randomised look, extra hazards", {"seed": 601, "frames": 20, "speed": 10.0,
     "appearance": "randomized", "extra_hazards": 20}, slice(None)),
    ("world 602, default look, extra hazards", {"seed": 602, "frames": 20, "speed": 10.0,
     "extra_hazards": 20}, slice(None)),
    ("world 603, shifted look, extra hazards", {"seed": 603, "frames": 20, "speed": 10.0,
     "appearance": "shift", "extra_hazards": 20}, slice(None)),
)  # fmt: skip


def held_out_pairs(settings: dict, frames: slice) -> list:
    """Image/label pairs of one held-out drive, simulated once into CACHE (same settings, same files)."""
    from hybridtrav.segmentation.dataset import ImageLabelPair
    from hybridtrav.sim import SimConfig, simulate_sequence
    from hybridtrav.sim import writer as W

    folder = CACHE / "_".join(f"{k}{v}" for k, v in sorted(settings.items()))
    if not (folder / "sim_meta.yaml").is_file():
        simulate_sequence(folder, SimConfig(**settings))
    images = sorted((folder / W.CAMERA_DIR).glob("*.jpg"))[frames]
    return [ImageLabelPair(p, folder / W.LABEL_DIR / f"{p.stem}.png") for p in images]


def mean_max_probability(segmenter, pairs) -> float:
    """Mean over all pixels (network resolution) of the largest class probability."""
    from PIL import Image

    means = []
    for pair in pairs:
        image = np.array(Image.open(pair.image).convert("RGB"))
        probabilities = segmenter.segment_probabilities(image).probabilities
        means.append(float(probabilities.max(axis=-1).mean()))
    return float(np.mean(means))


def score_set(segmenter, name: str, pairs, cpu: str) -> list[dict]:
    """Rows for one set: mIoU (18 and 19), pixel accuracy, hazard IoUs, mean max-probability."""
    from hybridtrav.segmentation.evaluate import evaluate_segmenter
    from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES

    report = evaluate_segmenter(segmenter, pairs, name, progress=False)
    iou = report.iou
    note = f"{len(pairs)} images, {iou.defined_classes} of 18 classes present; {cpu}"
    rows = [
        {"figure": f"{name}: mIoU, 18 classes", "value": 100 * iou.miou_18, "unit": "%",
         "target": ">= 70 % (held-out synthetic)" if "world" in name else "", "note": note},
        {"figure": f"{name}: mIoU / 19 (RELLIS-3D README)", "value": 100 * iou.miou_19,
         "unit": "%", "note": ""},
        {"figure": f"{name}: pixel accuracy", "value": 100 * iou.pixel_accuracy, "unit": "%",
         "target": ">= 70 % (real frame)" if "real" in name else "", "note": ""},
    ]  # fmt: skip
    absent = []
    for class_name in HAZARDS:
        k = list(TRAIN_CLASS_NAMES).index(class_name)
        if np.isfinite(iou.iou[k]):
            rows.append({"figure": f"{name}: {class_name} IoU", "value": 100 * float(iou.iou[k]),
                         "unit": "%", "target": ">= 60 %", "note": ""})  # fmt: skip
        else:
            absent.append(class_name)
    if absent:
        rows[0]["note"] += f"; absent from this set: {', '.join(absent)}"
    others = [
        f"{n} {100 * v:.1f}"
        for n, v in zip(TRAIN_CLASS_NAMES, iou.iou)
        if np.isfinite(v) and n not in HAZARDS and n != TRAIN_CLASS_NAMES[0]
    ]
    rows[1]["note"] = "other classes' IoU (%): " + ", ".join(others)
    rows.append({"figure": f"{name}: mean max class probability", "value":
                 mean_max_probability(segmenter, pairs), "unit": "", "note": "all pixels, network resolution"})  # fmt: skip
    return rows


def measure(model: Path) -> list[dict]:
    from hybridtrav.segmentation.cpu_inference import cpu_description
    from hybridtrav.segmentation.dataset import ImageLabelPair
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    cpu = cpu_description()
    segmenter = TorchScriptSegmenter(model, precision="fp32")
    rows: list[dict] = []
    for name, settings, frames in HELD_OUT:
        rows += score_set(segmenter, f"held-out {name}", held_out_pairs(settings, frames), cpu)
    image = next(REAL.glob("frame*.jpg"), None)
    if image is not None:
        real = [ImageLabelPair(image, image.with_suffix(".png"))]
        rows += score_set(segmenter, "real RELLIS-3D frame 000104", real, cpu)
    for row in rows:
        row["note"] = (row.get("note") or "") + f"{'; ' if row.get('note') else ''}model {model.name}"
    return rows


def run(ctx) -> list[dict]:
    from hybridtrav.pipeline.build import demo_model_path

    return measure(Path(demo_model_path()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", type=Path, help="exported model (default: the shipped one)")
    args = parser.parse_args()
    if args.model is None:
        from hybridtrav.pipeline.build import demo_model_path

        args.model = Path(demo_model_path())
    for row in measure(args.model):
        print(f"{row['figure']:<62} {row['value']:8.2f} {row['unit']:<2} {row.get('note', '')}")


if __name__ == "__main__":
    main()
