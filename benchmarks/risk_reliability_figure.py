"""docs/images/risk_reliability.png and the markdown table of docs/risk.md from risk_calibration.json."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent


def main() -> None:
    data = json.loads((HERE / "results" / "risk_calibration.json").read_text())
    figure, axes = plt.subplots(1, len(data), figsize=(5 * len(data), 4.5), squeeze=False)
    lines = ["| segmenter | seed | LIDAR-seen cells | ECE | eq. 5 recall / false lethal | risk recall / false lethal |",
             "|---|---:|---:|---:|---|---|"]
    for axis, (segmenter, worlds) in zip(axes[0], data.items()):
        axis.plot([0, 1], [0, 1], "k:", lw=1)
        for world in worlds:
            bins = world["reliability"]["bins"]
            axis.plot([b["mean_probability"] for b in bins], [b["observed_traversable"] for b in bins], "o-",
                      label=f"seed {world['seed']}: ECE {world['reliability']['ece']:.3f}")
            eq5, risk = world["fused_cost"], world["risk_cost"]
            lines.append(f"| {segmenter} | {world['seed']} | {world['reliability']['cells']:,} | "
                         f"{world['reliability']['ece']:.3f} | {eq5['lethal_recall']:.1%} / {eq5['false_lethal']:.1%} | "
                         f"{risk['lethal_recall']:.1%} / {risk['false_lethal']:.1%} |")
        axis.set(xlabel="traversable_probability (bin mean)", ylabel="observed share truly not lethal",
                 title=f"{segmenter}, every LIDAR-seen cell", xlim=(0, 1), ylim=(0, 1))
        axis.legend(loc="upper left")
    figure.tight_layout()
    figure.savefig(HERE.parent / "docs" / "images" / "risk_reliability.png", dpi=80)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
