"""Risk layers (issue 15): geometric uncertainty + risk fusion on a 400 x 400 map, the projector's class
counts, and the segmenter's probability output against the mask-only path.

Single thread for the C++ figures (they run in one thread; the GIL is released). The map: 0.1 m
cells, rolling terrain with 2 cm noise, variance 1e-4..4e-3 m^2, bounds -/+ 2 sigma, the mapper's
centre heights (1 cm from the surface), class counts of 18 classes on a 13,000-cell camera wedge.
The headline figure is measured as the pipeline pays it: every frame's map is a fresh snapshot, so
the ten risk layers are created anew each time (here: they are removed before each repetition,
untimed). C++ figures are the minimum over the repetitions of the
process CPU time (single thread; the shared machine's load inflates wall clock, given in the notes);
the segmenter pair is wall clock, round-robin (mask, probabilities, mask, ...) in one process so both
see the same load, with the median of the paired ratios beside min/min. Run: python benchmarks/run.py --only risk
"""

from __future__ import annotations

import statistics
import time

import numpy as np


def _timed(function, repeats: int, clock=time.process_time) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        start = clock()
        function()
        times.append(clock() - start)
    return min(times) * 1e3, statistics.median(times) * 1e3


def _risk_map():
    from hybridtrav import GeometricTraversability, GridMap
    from hybridtrav.layers import semantic_count_layer
    from hybridtrav.semantics.risk import RiskFusion

    grid = GridMap(length=(40.0, 40.0), resolution=0.1, center=(0.0, 0.0))
    rng = np.random.default_rng(0)
    y, x = np.mgrid[0:400, 0:400] * 0.1
    elevation = (0.3 * np.sin(x / 3.0) * np.cos(y / 4.0) + rng.normal(0, 0.02, x.shape)).astype(np.float32)
    variance = rng.uniform(1e-4, 4e-3, x.shape).astype(np.float32)
    sigma = np.sqrt(variance)
    # the mapper's centre heights (its point nearest each cell's centre: the surface within a centimetre),
    # which eq. 5's step and the risk layers' read (docs/lethal.md fix 6); drawn apart so that the rest
    # of the map is the one of earlier runs
    centre = (elevation + np.random.default_rng(1).normal(0, 0.01, x.shape)).astype(np.float32)
    for name, value in (("elevation", elevation), ("variance", variance), ("lower_bound", elevation - 2 * sigma),
                        ("upper_bound", elevation + 2 * sigma), ("centre_height", centre)):
        grid.add_layer(name)
        grid[name] = value
    geometry = GeometricTraversability("warthog")
    geometry.compute(grid)
    fusion = RiskFusion()
    wedge = (np.abs(y - 20.0) < (x - 20.0) * 0.35) & (x > 20.0)  # about 13,000 cells in view
    total = np.full(x.shape, np.nan, np.float32)
    total[wedge] = 0.0
    for raw in fusion.class_ids:
        counts = np.full(x.shape, np.nan, np.float32)
        counts[wedge] = rng.uniform(0, 3, int(wedge.sum()))
        total[wedge] += counts[wedge]
        grid.add_layer(semantic_count_layer(raw))
        grid[semantic_count_layer(raw)] = counts
    grid.add_layer("semantic_evidence_total")  # the projector writes it: which cells were ever observed
    grid["semantic_evidence_total"] = total
    return grid, geometry, fusion, int(wedge.sum())


# The layers RiskFusion.compute writes (a fresh snapshot has none of them).
RISK_LAYERS = ("slope_exceed_probability", "roughness_exceed_probability", "step_exceed_probability",
               "geometric_lethal_probability", "geometric_safe_cost", "traversable_probability", "expected_cost",
               "risk_cost", "semantic_expected_cost", "semantic_cost_std")


def _timed_pairs(grid, function, repeats: int, clock=time.process_time) -> tuple[list[float], list[float]]:
    """Times (ms) of ``function`` on a map without the risk layers (removed untimed, as a new snapshot)
    and into the existing layers, alternately, so that a burst of load from other processes hits both."""
    fresh, existing = [], []
    for _ in range(repeats):
        for name in RISK_LAYERS:
            if name in grid:
                grid.remove_layer(name)
        for times in (fresh, existing):
            start = clock()
            function()
            times.append((clock() - start) * 1e3)
    return fresh, existing


def _pipeline_fusion():
    """The RiskFusion `Pipeline` runs in fusion mode risk with the shipped settings: its ``compute`` writes the
    geometric uncertainty in the lethal definition's mode, then the fusion with the slope-conditioned prior
    and the shipped model's confusion, each one call into the C++ core (semantics/risk.py)."""
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.pipeline.build import make_risk_fusion

    return make_risk_fusion(load_pipeline_config(None, {"fusion": {"mode": "risk"}}, use_environment=False))


def _parts(fusion):
    """The pipeline's two core calls apart: (uncertainty, fusion), as ``fusion.compute`` makes them."""
    import copy

    fusion_only = copy.copy(fusion)
    fusion_only._traversability = None  # the uncertainty layers are already there
    uncertainty = lambda grid: fusion._traversability.compute_uncertainty(  # noqa: E731
        grid, fusion.sigma_factor, lethal_event="definition", step_ground_share=fusion.step_ground_share)
    return uncertainty, fusion_only.compute


def _without_calibration_model(fusion):
    """The core as it was before the calibration model moved in (main 0637c6b's 4.6 ms): the filter-window
    lethal event, one prior, the counts as they are."""
    import copy

    plain = copy.copy(fusion)
    plain._traversability, plain.slope_prior, plain.confusion = None, None, None
    return plain.compute


def _vector_path() -> str:
    """Which clone of the core's row loops this CPU runs (GCC target_clones, chosen at load time by the
    CPU: AVX2 where it has it, else the baseline x86-64 SSE2; cpp/hybridtrav/src/vector_clones.hpp)."""
    from hybridtrav.segmentation.cpu_inference import cpu_flags

    return "AVX2 clones of the row loops (run-time choice)" if "avx2" in cpu_flags() else "baseline SSE2 row loops (no AVX2)"


def run(ctx) -> list[dict]:
    repeats = 5 if ctx.quick else 30
    grid, geometry, _, wedge = _risk_map()
    fusion = _pipeline_fusion()
    assert fusion.confusion is not None and fusion.slope_prior is not None, "the shipped calibration model is missing"
    uncertainty_call, fusion_call = _parts(fusion)
    plain_fusion = _without_calibration_model(fusion)
    pipeline_call = lambda: fusion.compute(grid)  # noqa: E731
    fresh_times, existing_times = _timed_pairs(grid, pipeline_call, repeats)
    fresh = min(fresh_times), statistics.median(fresh_times)
    both = min(existing_times), statistics.median(existing_times)
    fresh_wall = min(_timed_pairs(grid, pipeline_call, repeats, time.perf_counter)[0])
    uncertainty = _timed(lambda: uncertainty_call(grid), repeats)
    risk = _timed(lambda: fusion_call(grid), repeats)
    plain = _timed(lambda: (geometry.compute_uncertainty(grid, 2.0), plain_fusion(grid)), repeats)
    plain_fusion_only = _timed(lambda: plain_fusion(grid), repeats)
    fusion.compute(grid)  # leave the pipeline's layers in the map
    rows = [
        {"figure": "risk layers, 400 x 400 at 0.1 m: geometric uncertainty + risk fusion as the pipeline runs them",
         "value": fresh[0], "unit": "ms", "target": "<= 5 ms",
         "note": f"median {fresh[1]:.2f} ms, single thread, shipped settings (RiskFusion.compute: the lethal "
                 f"definition's uncertainty with the centre heights' step, the slope prior, the demo model's "
                 f"confusion, all in the C++ core; "
                 f"{_vector_path()}), on a "
                 f"map without the risk layers (as every frame's snapshot); {wedge} cells with counts; wall clock min "
                 f"{fresh_wall:.2f} ms; into existing layers, alternating with it, {both[0]:.2f} ms (median {both[1]:.2f})"},
        {"figure": "  of which geometric uncertainty (C++, LethalEvent.definition: wheel-window step, gentler slope)",
         "value": uncertainty[0], "unit": "ms", "note": f"median {uncertainty[1]:.2f} ms"},
        {"figure": "  of which risk fusion (C++, 18 classes, prior by slope bin, confusion, CVaR 0.9)", "value": risk[0],
         "unit": "ms", "note": f"median {risk[1]:.2f} ms"},
        {"figure": "  the core without the calibration model (filter-window event, one prior, no confusion)",
         "value": plain[0], "unit": "ms",
         "note": f"fusion alone {plain_fusion_only[0]:.2f} ms (median {plain_fusion_only[1]:.2f}); the figure before "
                 "R1-R3 (docs/risk.md), for comparison in the same run"},
    ]
    rows += _projection_rows(repeats)
    if not ctx.quick:
        rows += _segmenter_rows(repeats=15)
    return rows


def _projection_rows(repeats: int) -> list[dict]:
    """The projector's mask path with and without the per-class counts (flat 400 x 400 map, 640 x 400 mask)."""
    from hybridtrav import GridMap, PinholeCamera, SemanticProjector
    from hybridtrav.semantics.projector import SemanticProjectorConfig

    grid = GridMap(length=(40.0, 40.0), resolution=0.1, center=(0.0, 0.0))
    grid.add_layer("elevation", 0.0)
    camera = PinholeCamera(np.array([[440.0, 0, 320], [0, 440, 200], [0, 0, 1]]), 640, 400)
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
    T[:3, 3] = -T[:3, :3] @ [0.0, 0.0, 1.8]
    mask = np.full((400, 640), 3, np.uint8)
    mask[300:, 200:400] = 19
    times = {}
    for counts in (False, True):
        projector = SemanticProjector(camera, config=SemanticProjectorConfig(class_counts=counts))
        projector.update(grid, mask, T)
        times[counts] = _timed(lambda: projector.update(grid, mask, T), repeats)
    stats = projector.update(grid, mask, T)
    return [
        {"figure": "projector mask path without / with class counts (18 classes)", "value": times[True][0],
         "unit": "ms", "note": f"without {times[False][0]:.2f} ms (medians {times[False][1]:.2f} / {times[True][1]:.2f}); "
                               f"{stats.updated} cells updated, single thread"},
    ]


def _segmenter_rows(repeats: int) -> list[dict]:
    """Mask-only against mask + softmax, interleaved so that both see the same machine load."""
    from hybridtrav.pipeline.build import demo_model_path
    from hybridtrav.segmentation.autotune import paired_ratio
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    segmenter = TorchScriptSegmenter(demo_model_path())
    chosen = segmenter.tuning.key() if segmenter.tuning is not None else "plain"
    image = (np.random.default_rng(1).random((400, 640, 3)) * 255).astype(np.uint8)
    for _ in range(2):
        segmenter.segment_probabilities(image, (640, 400))
    mask_times, probability_times = [], []
    for _ in range(repeats):
        mask_times.append(_timed(lambda: segmenter.segment(image, (640, 400)), 1, time.perf_counter)[0])
        probability_times.append(_timed(lambda: segmenter.segment_probabilities(image, (640, 400)), 1,
                                        time.perf_counter)[0])
    mask, probability = min(mask_times), min(probability_times)
    return [
        {"figure": f"demo ERFNet mask only, 640 x 400 in, {segmenter.input_size[0]} x {segmenter.input_size[1]} "
                   f"net, {segmenter.num_threads} threads, {segmenter.precision}", "value": mask, "unit": "ms",
         "note": f"median {statistics.median(mask_times):.1f} ms; autotuned variant {chosen}"},
        {"figure": "  the same with softmax probabilities at network resolution (same variant)", "value": probability,
         "unit": "ms", "target": "<= 1.15 x mask only",
         "note": f"min/min {probability / mask:.3f}x, median of {len(mask_times)} paired ratios "
                 f"{paired_ratio(probability_times, mask_times):.3f}x (round-robin in one process)"},
    ]


if __name__ == "__main__":
    import json
    from pathlib import Path
    import sys

    class _Ctx:
        quick = "--quick" in sys.argv
        build_dir = Path("build/dev")

    for row in run(_Ctx()):
        print(json.dumps(row))
