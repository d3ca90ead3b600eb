"""Tables, aggregates and the plot of the multi-world evaluation (``evaluation/worlds.py``)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

# The issue's targets for the oracle segmenter (checked in ``summary``'s "targets" entry).
TARGETS = {"recall_mean": 0.97, "recall_worst": 0.90, "false_lethal_worst": 0.05, "plan_success": 0.95,
           "points_on_true_lethal": 0, "cost_ratio_mean": 1.10}


def _nanmean(values) -> Optional[float]:
    v = [x for x in values if x is not None and not math.isnan(x)]
    return float(np.mean(v)) if v else None


def _extreme(values, worst) -> Optional[float]:
    v = [x for x in values if x is not None and not math.isnan(x)]
    return float(worst(v)) if v else None


@dataclass
class WorldsResults:
    """All rows of an evaluation with the settings it ran with; ``summary()`` aggregates them."""

    rows: list
    frames: int
    robot: str
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_json(cls, path: Path) -> "WorldsResults":
        """Read back a ``worlds.json`` (to redraw tables and plots, or to merge runs)."""
        from hybridtrav.evaluation.worlds import CellScore, WorldRow

        data = json.loads(Path(path).read_text())
        rows = [WorldRow(**{**r, "lidar": CellScore(**r["lidar"]), "lidar_camera": CellScore(**r["lidar_camera"])})
                for r in data["rows"]]
        s = data["summary"]
        return cls(rows=rows, frames=s["frames"], robot=s["robot"], seconds=s["seconds"])

    def merged(self, other: "WorldsResults") -> "WorldsResults":
        """Rows of both runs (``other``'s win for the same seed and segmenter), in seed order."""
        if (other.frames, other.robot) != (self.frames, self.robot):
            raise ValueError("only runs with the same frames and robot can be merged")
        keyed = {(r.seed, r.segmenter): r for r in self.rows}
        keyed.update({(r.seed, r.segmenter): r for r in other.rows})
        order = list(dict.fromkeys([r.seed for r in self.rows] + [r.seed for r in other.rows]))
        segs = list(dict.fromkeys([r.segmenter for r in self.rows] + [r.segmenter for r in other.rows]))
        rows = [keyed[(s, g)] for s in order for g in segs if (s, g) in keyed]
        return WorldsResults(rows=rows, frames=self.frames, robot=self.robot, seconds=self.seconds + other.seconds,
                             extra={**self.extra, **other.extra})

    @property
    def segmenters(self) -> list[str]:
        return list(dict.fromkeys(r.segmenter for r in self.rows))

    @property
    def seeds(self) -> list[int]:
        return list(dict.fromkeys(r.seed for r in self.rows))

    @property
    def groups(self) -> list[str]:
        return [g for g in dict.fromkeys(r.group for r in self.rows) if g]

    def aggregate(self, segmenter: str, heldout: Optional[bool] = None, group: Optional[str] = None) -> dict:
        """Mean and worst of the scores over the worlds of ``segmenter`` (held-out only, others only, all;
        or one seed group)."""
        rows = [r for r in self.rows if r.segmenter == segmenter and (heldout is None or r.heldout == heldout)
                and (group is None or r.group == group)]
        out: dict = {"worlds": len(rows)}
        for cells in ("lidar", "lidar_camera"):
            rec = [getattr(r, cells).recall for r in rows]
            fal = [getattr(r, cells).false_lethal for r in rows]
            out[cells] = {"recall_mean": _nanmean(rec), "recall_worst": _extreme(rec, min),
                          "false_lethal_mean": _nanmean(fal), "false_lethal_worst": _extreme(fal, max)}
        with_path = [r for r in rows if r.plan.get("true_path")]
        ok = [r for r in with_path if r.plan.get("status") == "ok"]
        out["plan"] = {"worlds_with_true_path": len(with_path), "success": len(ok),
                       "success_rate": len(ok) / len(with_path) if with_path else None,
                       "points_on_true_lethal": int(sum(r.plan.get("points_on_true_lethal") or 0 for r in rows)),
                       "cost_ratio_mean": _nanmean([r.plan.get("cost_ratio") for r in ok]),
                       "cost_ratio_worst": _extreme([r.plan.get("cost_ratio") for r in ok], max),
                       "cost_ratio_known_mean": _nanmean([r.plan.get("cost_ratio_known") for r in ok])}
        return out

    def targets(self, segmenter: str = "oracle") -> dict:
        """Which of the issue's targets ``segmenter`` meets on all worlds (None when not measurable)."""
        a = self.aggregate(segmenter)
        cam, plan = a["lidar_camera"], a["plan"]

        def check(value, limit, below):
            return None if value is None else bool(value <= limit if below else value >= limit)

        return {"recall_mean >= 0.97": check(cam["recall_mean"], TARGETS["recall_mean"], False),
                "recall_worst >= 0.90": check(cam["recall_worst"], TARGETS["recall_worst"], False),
                "false_lethal_worst <= 0.05": check(cam["false_lethal_worst"], TARGETS["false_lethal_worst"], True),
                "plan_success >= 0.95": check(plan["success_rate"], TARGETS["plan_success"], False),
                "points_on_true_lethal == 0": plan["points_on_true_lethal"] == 0,
                "cost_ratio_mean <= 1.10": check(plan["cost_ratio_mean"], TARGETS["cost_ratio_mean"], True)}

    def summary(self) -> dict:
        out = {"frames": self.frames, "robot": self.robot, "seconds": self.seconds, "seeds": self.seeds,
               "heldout": sorted({r.seed for r in self.rows if r.heldout}), **self.extra}
        for name in self.segmenters:
            out[name] = {"all": self.aggregate(name), "heldout": self.aggregate(name, True),
                         "investigation": self.aggregate(name, False),
                         "groups": {g: self.aggregate(name, group=g) for g in self.groups}}
        if "oracle" in self.segmenters:
            out["oracle_targets"] = self.targets("oracle")
        return out

    def to_json(self) -> dict:
        from dataclasses import asdict

        return {"summary": self.summary(), "rows": [asdict(r) for r in self.rows]}

    def markdown(self) -> str:
        """Per-world tables (one per segmenter) and the aggregate table, as Markdown."""
        def pct(v):
            return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{100 * v:.1f}"

        lines = [f"Worlds {self.seeds}, {self.frames} frames, robot {self.robot}; held-out seeds marked *.", ""]
        for name in self.segmenters:
            lines += [f"**{name}**", "",
                      "| seed | recall L+C % | false L+C % | recall LIDAR % | false LIDAR % | obstacle cells L+C / LIDAR"
                      " | plan | points on true lethal | cost / optimum | cost / optimum on known cells |",
                      "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|"]
            for r in (r for r in self.rows if r.segmenter == name):
                ratio = r.plan.get("cost_ratio")
                ratio_text = "-" if ratio is None else f"{ratio:.3f}"
                known = r.plan.get("cost_ratio_known")
                known_text = "-" if known is None else f"{known:.3f}"
                plan = r.plan.get("status") if r.plan.get("true_path") else f"{r.plan.get('status')} (truth: {r.plan.get('true_reason')})"
                lines.append(f"| {r.seed}{'*' if r.heldout else ''} | {pct(r.lidar_camera.recall)} | "
                             f"{pct(r.lidar_camera.false_lethal)} | {pct(r.lidar.recall)} | {pct(r.lidar.false_lethal)} | "
                             f"{r.lidar_camera.obstacle_cells} / {r.lidar.obstacle_cells} | {plan} | "
                             f"{r.plan.get('points_on_true_lethal', '-')} | {ratio_text} | {known_text} |")
            lines.append("")
        lines += ["| segmenter | worlds | recall L+C mean / worst % | false L+C mean / worst % | recall LIDAR mean / worst %"
                  " | false LIDAR mean / worst % | plan success | points on true lethal | cost / optimum mean"
                  " | cost / optimum on known cells mean |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for name in self.segmenters:
            splits = [("all", None, None)] + ([(g, None, g) for g in self.groups] if self.groups else
                                              [("held-out", True, None), ("investigation", False, None)])
            for label, held, group in splits:
                a = self.aggregate(name, held, group)
                c, li, p = a["lidar_camera"], a["lidar"], a["plan"]
                ratio = "-" if p["cost_ratio_mean"] is None else f"{p['cost_ratio_mean']:.3f}"
                seen = "-" if p["cost_ratio_known_mean"] is None else f"{p['cost_ratio_known_mean']:.3f}"
                lines.append(
                    f"| {name} ({label}) | {a['worlds']} | {pct(c['recall_mean'])} / {pct(c['recall_worst'])} | "
                    f"{pct(c['false_lethal_mean'])} / {pct(c['false_lethal_worst'])} | {pct(li['recall_mean'])} / "
                    f"{pct(li['recall_worst'])} | {pct(li['false_lethal_mean'])} / {pct(li['false_lethal_worst'])} | "
                    f"{p['success']} / {p['worlds_with_true_path']} | {p['points_on_true_lethal']} | "
                    f"{ratio} | {seen} |")
        return "\n".join(lines) + "\n"

    def breakdown_markdown(self, top: int = 6) -> str:
        """The largest miss and false-lethal causes per segmenter, summed over the worlds (LIDAR cells)."""
        lines = ["| segmenter | misses: true class / truth cause (cells) | false lethal: true class / map cause (cells) |",
                 "|---|---|---|"]
        for name in self.segmenters:
            miss: dict = {}
            false: dict = {}
            for r in (r for r in self.rows if r.segmenter == name):
                for k, v in r.misses.items():
                    miss[k] = miss.get(k, 0) + v
                for k, v in r.false_lethal_causes.items():
                    false[k] = false.get(k, 0) + v
            fmt = lambda d: ", ".join(f"{k} {v}" for k, v in sorted(d.items(), key=lambda kv: -kv[1])[:top])  # noqa: E731
            lines.append(f"| {name} | {fmt(miss)} | {fmt(false)} |")
        return "\n".join(lines) + "\n"

    def miss_kinds_markdown(self, segmenter: str = "oracle") -> str:
        """Per world: the missed LIDAR + camera obstacle cells of ``segmenter`` by kind
        (``evaluation/worlds_misses.py``), with the median excess of the truth over its limit."""
        from hybridtrav.evaluation.worlds_misses import KINDS

        rows = [r for r in self.rows if r.segmenter == segmenter and r.miss_kinds]
        if not rows:
            return ""
        unit = {"step, unseen": "m", "step, seen": "m", "slope": "deg"}

        def cell(kind_row, kind):
            n, excess = kind_row["cells"], kind_row["median_excess"]
            return f"{n}" if not n or excess is None else f"{n} (+{excess:.3f} {unit[kind]})"

        lines = [f"Missed obstacle cells on LIDAR + camera cells, {segmenter}, by kind (median excess over the "
                 "limit):", "", "| seed | missed / obstacle cells | " + " | ".join(KINDS) + " |",
                 "|---|---:|" + "---:|" * len(KINDS)]
        for r in rows:
            missed = sum(r.miss_kinds[k]["cells"] for k in KINDS)
            lines.append(f"| {r.seed}{'*' if r.heldout else ''} | {missed} / {r.lidar_camera.obstacle_cells} | "
                         + " | ".join(cell(r.miss_kinds[k], k) for k in KINDS) + " |")
        return "\n".join(lines) + "\n"

    def report_markdown(self) -> str:
        """worlds.md: the per-world tables, the cause breakdown and the oracle's miss kinds."""
        return self.markdown() + "\n" + self.breakdown_markdown() + "\n" + self.miss_kinds_markdown()

    def plot(self, path: Path) -> Path:
        """Recall and false lethal per world and segmenter (both cell sets) as a PNG."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        seeds = self.seeds
        fig, axes = plt.subplots(2, 1, figsize=(max(6.0, 0.7 * len(seeds) + 2), 6.5), sharex=True)
        width = 0.8 / max(len(self.segmenters), 1)
        x = np.arange(len(seeds))
        for k, name in enumerate(self.segmenters):
            by_seed = {r.seed: r for r in self.rows if r.segmenter == name}
            for ax, field_name in ((axes[0], "recall"), (axes[1], "false_lethal")):
                cam = [getattr(by_seed[s].lidar_camera, field_name) if s in by_seed else np.nan for s in seeds]
                lid = [getattr(by_seed[s].lidar, field_name) if s in by_seed else np.nan for s in seeds]
                bars = ax.bar(x + (k - (len(self.segmenters) - 1) / 2) * width, 100 * np.array(cam, float), width,
                              label=f"{name} (LIDAR+camera cells)")
                ax.plot(x + (k - (len(self.segmenters) - 1) / 2) * width, 100 * np.array(lid, float), "v",
                        color=bars.patches[0].get_facecolor(), markeredgecolor="k", label=f"{name} (LIDAR cells)")
        axes[0].axhline(97, color="k", ls="--", lw=0.8)
        axes[0].axhline(90, color="k", ls=":", lw=0.8)
        axes[1].axhline(5, color="k", ls="--", lw=0.8)
        axes[0].set_ylabel("true-obstacle recall %")
        axes[1].set_ylabel("false lethal %")
        held = {r.seed for r in self.rows if r.heldout}
        axes[1].set_xticks(x, [f"{s}{'*' if s in held else ''}" for s in seeds])
        axes[1].set_xlabel(f"world seed (* held out), {self.frames} frames each")
        axes[0].legend(fontsize=7, ncol=2, loc="lower left")
        axes[0].set_title(f"Multi-world evaluation, robot {self.robot}\nbars: cells seen by LIDAR and camera; "
                          "triangles: cells seen by the LIDAR", fontsize=9)
        fig.tight_layout()
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path

    def write(self, out_dir: Path) -> dict[str, Path]:
        """worlds.json, worlds.md and worlds.png in ``out_dir``."""
        out_dir.mkdir(parents=True, exist_ok=True)
        written = {"json": out_dir / "worlds.json", "markdown": out_dir / "worlds.md", "plot": out_dir / "worlds.png"}
        written["json"].write_text(json.dumps(self.to_json(), indent=1, default=float) + "\n")
        written["markdown"].write_text(self.report_markdown())
        self.plot(written["plot"])
        return written
