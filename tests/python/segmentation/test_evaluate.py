"""Evaluation tables and the segmentation commands of the CLI."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rich.console import Console
from typer.testing import CliRunner

from hybridtrav.cli.app import app
from hybridtrav.segmentation.dataset import load_split
from hybridtrav.segmentation.evaluate import evaluate_segmenter, iou_table, time_table
from hybridtrav.segmentation.segmenter import OracleSegmenter

sys.path.insert(0, str(Path(__file__).parent))
from test_dataset import make_rellis_layout  # noqa: E402


def _render(table) -> str:
    console = Console(width=200, record=True)
    console.print(table)
    return console.export_text()


def test_oracle_scores_100_percent_over_the_present_classes(rellis_sample_dir, tmp_path):
    root = make_rellis_layout(rellis_sample_dir, tmp_path, copies=2, size=(160, 96))
    pairs = load_split(root, "test")
    report = evaluate_segmenter(
        OracleSegmenter([p.label for p in pairs]), pairs, "oracle", progress=False, key_by_stem=True
    )
    # 9 real classes survive the shrink to 160x96 (vehicle's 207 full-res pixels may vanish).
    assert report.iou.miou_18 == 1.0 and report.iou.pixel_accuracy == 1.0
    assert report.iou.miou_19 == report.iou.defined_classes / 19
    assert len(report.times) == 2
    text = _render(iou_table([report]))
    assert "mIoU over 18 classes (void ignored)" in text and "mIoU / 19 (RELLIS-3D README)" in text
    assert "puddle" in text and "rubble" in text and "n/a" in text
    assert "loaded image -> mask" in _render(time_table([report]))


def test_cli_evaluate_oracle_writes_json_and_export_refuses_garbage(rellis_sample_dir, tmp_path):
    root = make_rellis_layout(rellis_sample_dir, tmp_path / "data", copies=1, size=(160, 96))
    runner = CliRunner()
    out = tmp_path / "eval.json"
    result = runner.invoke(
        app, ["evaluate", "oracle", "--data-root", str(root), "--json", str(out)]
    )
    assert result.exit_code == 0, result.output
    record = json.loads(out.read_text())
    assert record[0]["miou_18"] == 1.0 and record[0]["iou"]["grass"] == 1.0
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint")
    result = runner.invoke(app, ["export-model", str(garbage), str(tmp_path / "model.pt")])
    assert result.exit_code == 2 and "not a readable weights-only checkpoint" in result.output
    assert not (tmp_path / "model.pt").exists()
    result = runner.invoke(app, ["evaluate", str(garbage), "--data-root", str(root)])
    assert result.exit_code == 2 and "not a TorchScript model" in result.output
