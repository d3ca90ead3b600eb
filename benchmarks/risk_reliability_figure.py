"""The figures and tables of docs/risk.md's calibration and shift sections, from the results of
benchmarks/risk_calibration.py (risk_calibration_detail.json) and risk_shift.py (risk_shift_rellis.json):
docs/images/risk_reliability.png (traversable_probability), risk_semantic_reliability.png
(semantic_confidence), risk_shift.png (eq. 5 against risk, default against shifted appearance) and
risk_lidar_only.png (risk_cost of LIDAR-only cells). Prints the markdown tables.
    PYTHONPATH=python python benchmarks/risk_reliability_figure.py
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
IMAGES = HERE.parent / "docs" / "images"
NAMES = {"oracle": "oracle", "torchscript": "shipped ERFNet", "torchscript_raw": "ERFNet, softmax as is"}


def reliability_figure(rows, key: str, path: Path, xlabel: str, ylabel: str) -> None:
    figure, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for axis, segmenter in zip(axes, ("oracle", "torchscript")):
        axis.plot([0, 1], [0, 1], "k:", lw=1)
        for row in rows:
            if row["segmenter"] != segmenter or row["appearance"] != "default":
                continue
            r = row[key]
            style = "o-" if row["split"] == "heldout" else "x--"
            axis.plot([b["mean_probability"] for b in r["bins"]], [b["observed"] for b in r["bins"]], style,
                      alpha=1.0 if row["split"] == "heldout" else 0.45,
                      label=f"{row['split']} {row['seed']}: ECE {r['ece']:.3f}")
        axis.set(xlabel=xlabel, ylabel=ylabel, xlim=(0, 1), ylim=(0, 1), title=NAMES[segmenter])
        axis.legend(loc="upper left", fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)


def calibration_table(rows) -> list[str]:
    lines = ["| segmenter | split | seed | LIDAR cells | ECE traversable_probability | ECE semantic_confidence (accuracy) |",
             "|---|---|---:|---:|---:|---:|"]
    for row in rows:
        if row["appearance"] != "default":
            continue
        t, s = row["traversable_probability"], row["semantic_confidence"]
        lines.append(f"| {NAMES[row['segmenter']]} | {row['split']} | {row['seed']} | {t['cells']:,} | {t['ece']:.3f} | "
                     f"{s['ece']:.3f} ({s['accuracy']:.1%}) |")
    for segmenter in ("oracle", "torchscript"):
        for split in ("train", "heldout"):
            e = [r["traversable_probability"]["ece"] for r in rows
                 if r["segmenter"] == segmenter and r["split"] == split and r["appearance"] == "default"]
            if e:
                lines.append(f"| {NAMES[segmenter]} | {split}: mean / worst | | | {np.mean(e):.3f} / {max(e):.3f} | |")
    return lines


def shift_rows(rows) -> list[tuple[str, dict]]:
    """(label, row) of the ERFNet runs on the seeds that have a shifted drive, default first."""
    shifted = {r["seed"] for r in rows if r["appearance"] == "shift"}
    return [(f"{r['appearance']} {r['seed']}{' raw' if r['segmenter'] == 'torchscript_raw' else ''}", r)
            for seg in ("torchscript", "torchscript_raw") for app in ("default", "shift") for r in rows
            if r["seed"] in shifted and r["appearance"] == app and r["segmenter"] == seg]


def shift_table(rows, rellis) -> list[str]:
    lines = ["| ERFNet run | cells | eq. 5 recall / false lethal | risk recall / false lethal | planned path on true lethal: eq. 5 / risk |",
             "|---|---|---|---|---|"]
    for label, r in shift_rows(rows):
        plan = r["plan"]
        crossing = " / ".join(str(plan[k]["points_on_true_lethal"]) if plan[k]["status"] == "ok" else plan[k]["status"]
                              for k in ("fused_cost", "risk_cost"))
        for cells in ("lidar_camera", "lidar"):
            e, k = r["fused_cost"][cells], r["risk_cost"][cells]
            lines.append(f"| {label} | {cells} ({e['obstacle_cells']} obstacle) | {e['recall']:.1%} / {e['false_lethal']:.1%} | "
                         f"{k['recall']:.1%} / {k['false_lethal']:.1%} | {crossing if cells == 'lidar_camera' else ''} |")
    for r in (rellis or {}).get("rows", []):
        for cells in ("lidar_camera", "lidar"):
            e, k = r["fused_cost"][cells], r["risk_cost"][cells]
            lines.append(f"| RELLIS-3D frame, {NAMES[r['segmenter']]} | {cells} ({e['obstacle_cells']} obstacle) | "
                         f"{e['recall']:.1%} / {e['false_lethal']:.1%} | {k['recall']:.1%} / {k['false_lethal']:.1%} | no goal |")
    return lines


def shift_figure(rows, path: Path) -> None:
    runs = shift_rows(rows)
    figure, axes = plt.subplots(1, 2, figsize=(11, 4))
    x = np.arange(len(runs))
    for axis, metric in zip(axes, ("recall", "false_lethal")):
        for offset, layer in ((-0.2, "fused_cost"), (0.2, "risk_cost")):
            axis.bar(x + offset, [r[layer]["lidar_camera"][metric] for _, r in runs], 0.4,
                     label="eq. 5" if layer == "fused_cost" else "risk (CVaR)")
        axis.set_xticks(x, [label for label, _ in runs], rotation=30, fontsize=8)
        axis.set(title=f"ERFNet, LIDAR+camera cells: {metric.replace('_', ' ')}", ylim=(0, 1))
        axis.axhline(0.95 if metric == "recall" else 0.05, color="k", ls=":", lw=1)
        axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)


def lidar_only_figure(rows, path: Path) -> None:
    figure, axis = plt.subplots(figsize=(6, 3.5))
    edges = np.linspace(0, 1, 21)
    for row in rows:
        if row["split"] == "heldout" and row["appearance"] == "default" and row["segmenter"] == "oracle":
            h = np.array(row["lidar_only"]["risk_cost_histogram"], float)
            axis.step(edges[:-1], h / max(h.sum(), 1), where="post",
                      label=f"seed {row['seed']}: min {row['lidar_only']['min_risk_cost']:.3f}, free {row['lidar_only']['free']}")
    axis.set(xlabel="risk_cost of cells only the LIDAR saw", ylabel="share of those cells", xlim=(0, 1))
    axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)


def main() -> None:
    rows = json.loads((HERE / "results" / "risk_calibration_detail.json").read_text())["rows"]
    rellis_path = HERE / "results" / "risk_shift_rellis.json"
    rellis = json.loads(rellis_path.read_text()) if rellis_path.is_file() else None
    reliability_figure(rows, "traversable_probability", IMAGES / "risk_reliability.png",
                       "traversable_probability (bin mean)", "observed share truly not lethal")
    reliability_figure(rows, "semantic_confidence", IMAGES / "risk_semantic_reliability.png",
                       "semantic_confidence (bin mean)", "observed share with the true class")
    shift_figure(rows, IMAGES / "risk_shift.png")
    lidar_only_figure(rows, IMAGES / "risk_lidar_only.png")
    print("\n".join(calibration_table(rows)) + "\n\n" + "\n".join(shift_table(rows, rellis)))


if __name__ == "__main__":
    main()
