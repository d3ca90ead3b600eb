"""The inference autotuner: choice by (simulated) timings, fallbacks, thread counts, agreement, class table.

Timings come from a fake clock that each fake runner advances by its own cost, so the choice is
exact arithmetic and no test depends on this machine's speed.
"""

from __future__ import annotations

import json
import logging

import numpy as np
import pytest
import torch

from hybridtrav.segmentation import autotune as tuning
from hybridtrav.segmentation.autotune import Candidate, autotune, thread_counts
from hybridtrav.segmentation.erfnet import ERFNet
from hybridtrav.segmentation.export import export_module
from hybridtrav.segmentation.int8 import pixel_agreement
from hybridtrav.segmentation.model_check import check_class_table
from hybridtrav.segmentation.segmenter import TorchScriptSegmenter, _read_metadata


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now

    def runner(self, cost):
        """A runner costing ``cost`` seconds, or ``cost(threads)`` at the current thread count."""

        def run(image, out_h, out_w):
            self.now += cost(torch.get_num_threads()) if callable(cost) else cost
            return torch.zeros(4, 4, dtype=torch.uint8)

        return run


def _tune(clock, costs, threads=(1,), **kw):
    candidates = [Candidate(name, lambda c=c: clock.runner(c)) for name, c in costs.items()]
    return autotune(candidates, (16, 8), threads, timer=clock, **kw)


@pytest.fixture(autouse=True)
def _keep_threads():
    before = torch.get_num_threads()
    yield
    torch.set_num_threads(before)


def test_the_clearly_fastest_variant_is_chosen():
    clock = FakeClock()
    _, report = _tune(clock, {"plain": 0.010, "frozen": 0.008, "nchw": 0.012})
    assert (report.chosen, report.threads) == ("frozen", 1)
    assert report.medians == pytest.approx({"plain@1": 0.010, "frozen@1": 0.008, "nchw@1": 0.012})
    assert report.chosen in {"plain", "frozen", "nchw"}


def test_plain_is_kept_when_the_other_is_within_noise():
    clock = FakeClock()
    # 0.0097 is 3 % faster than 0.0100: inside the 5 % noise band, so the baseline stays.
    _, report = _tune(clock, {"plain": 0.0100, "frozen": 0.0097})
    assert report.chosen == "plain"
    _, report = _tune(clock, {"plain": 0.0100, "frozen": 0.0094})  # 6 % faster: taken
    assert report.chosen == "frozen"


def test_a_load_burst_that_starts_mid_round_does_not_decide():
    """Frozen is 7 % faster than plain in every round, but the machine gets 3x slower from the
    10th call on (2 + 2 warm-up calls, then plain, frozen per round: the burst starts with frozen's
    3rd round). Medians apart: plain 10 ms, frozen 27.9 ms (plain would stay); paired per-round
    ratios: 0.93 in every round, so frozen is taken."""
    clock = FakeClock()
    calls = []

    def cost(base):
        def at(_threads):
            calls.append(base)
            return base * (3.0 if len(calls) >= 10 else 1.0)

        return at

    _, report = _tune(clock, {"plain": cost(0.010), "frozen": cost(0.0093)})
    assert report.medians == pytest.approx({"plain@1": 0.010, "frozen@1": 0.0279})
    assert report.chosen == "frozen"
    assert tuning.paired_ratio([2.0, 9.0, 3.0], [1.0, 3.0, 2.0]) == 2.0  # ratios 2, 3, 1.5
    with pytest.raises(ValueError, match="equal, non-empty"):
        tuning.paired_ratio([1.0], [1.0, 2.0])


def test_thread_count_is_tuned_and_hopeless_counts_are_not_timed():
    clock = FakeClock()
    # Two threads help the baseline (6 vs 10 ms); with 4 threads it is 40 ms (> 3x of 6): dropped.
    cost = {1: 0.010, 2: 0.006, 4: 0.040}
    _, report = _tune(clock, {"plain": lambda n: cost[n], "frozen": lambda n: cost[n] * 1.2},
                      threads=(1, 2, 4))  # fmt: skip
    assert (report.chosen, report.threads) == ("plain", 2)
    assert "plain@4" in report.pruned and "frozen@4" not in report.medians
    assert torch.get_num_threads() == 2  # left at the chosen count


def test_a_variant_that_fails_to_build_or_run_is_logged_and_left_out(caplog):
    clock = FakeClock()

    def cannot_build():
        raise RuntimeError("oneDNN has no kernel for this CPU")

    def crashes(image, out_h, out_w):
        raise RuntimeError("illegal instruction in a kernel")

    candidates = [
        Candidate("plain", lambda: clock.runner(0.010)),
        Candidate("bf16", cannot_build),
        Candidate("int8", lambda: crashes),
        Candidate("frozen", lambda: clock.runner(0.020)),
    ]
    with caplog.at_level(logging.WARNING, logger="hybridtrav.segmentation.autotune"):
        runner, report = autotune(candidates, (16, 8), (1,), timer=clock)
    assert report.chosen == "plain" and set(report.medians) == {"plain@1", "frozen@1"}
    assert "no kernel" in report.skipped["bf16"] and "illegal" in report.skipped["int8"]
    assert sum("left out" in r.message for r in caplog.records) == 2
    assert runner(None, 0, 0).shape == (4, 4)


def test_a_failing_baseline_is_an_error_not_a_silent_choice():
    def cannot_build():
        raise RuntimeError("damaged")

    with pytest.raises(RuntimeError, match="damaged"):
        autotune([Candidate("plain", cannot_build)], (16, 8))
    with pytest.raises(ValueError, match="at least one"):
        autotune([], (16, 8))
    with pytest.raises(ValueError, match="bad tuning settings"):
        autotune([Candidate("plain", lambda: None)], (16, 8), rounds=0)


def test_thread_counts_are_powers_of_two_and_the_core_count(monkeypatch):
    monkeypatch.setattr(tuning.os, "sched_getaffinity", lambda pid: set(range(6)))
    assert thread_counts() == [1, 2, 4, 6]
    assert thread_counts(3) == [1, 2, 3]
    assert thread_counts(1) == [1]
    monkeypatch.setattr(tuning.os, "sched_getaffinity", lambda pid: set(range(16)))
    assert thread_counts() == [1, 2, 4, 8, 16]


def test_pixel_agreement_counts_equal_pixels_over_all_frames():
    frames = [np.zeros((10, 10, 3), np.uint8), np.ones((10, 10, 3), np.uint8)]

    def reference(image, h, w):
        return torch.zeros(10, 10, dtype=torch.uint8)

    def candidate(image, h, w):
        mask = torch.zeros(10, 10, dtype=torch.uint8)
        if int(image[0, 0, 0]) == 1:  # 7 wrong pixels on the second frame only
            mask.view(-1)[:7] = 3
        return mask

    assert pixel_agreement(reference, candidate, frames) == pytest.approx(193 / 200)
    assert pixel_agreement(reference, reference, frames) == 1.0
    with pytest.raises(ValueError, match="at least one frame"):
        pixel_agreement(reference, candidate, [])


@pytest.fixture(scope="module")
def small_model(tmp_path_factory):
    torch.manual_seed(0)
    return export_module(ERFNet(19).eval(), tmp_path_factory.mktemp("m") / "e.pt", "erfnet", 64, 40)


def test_segmenter_chooses_among_the_candidates_and_survives_a_broken_freeze(
    small_model, monkeypatch
):
    image = np.random.default_rng(1).integers(0, 256, (80, 128, 3), dtype=np.uint8)
    plain = TorchScriptSegmenter(small_model, optimize=False, warmup=0).segment(image)
    tuned = TorchScriptSegmenter(small_model, warmup=0)
    assert tuned.tuning.chosen in {"plain", "nchw", "frozen", "frozen-ofi", "bf16"}
    assert tuned.segment(image).shape == plain.shape == (80, 128)

    def broken_freeze(*args, **kwargs):
        raise RuntimeError("freezing is broken on this CPU")

    monkeypatch.setattr(torch.jit, "freeze", broken_freeze)
    survivor = TorchScriptSegmenter(small_model, precision="fp32", warmup=0)
    assert {"frozen", "frozen-ofi"} <= set(survivor.tuning.skipped)
    assert survivor.tuning.chosen in {"plain", "nchw"}
    assert np.array_equal(survivor.segment(image), plain)  # both survivors give the plain masks


def test_a_second_load_of_the_same_file_reuses_the_choice(small_model, tmp_path):
    import shutil

    copy = tmp_path / "copy.pt"
    shutil.copy(small_model, copy)
    first = TorchScriptSegmenter(copy, warmup=0)
    assert "memo" not in first.tuning.notes and len(first.tuning.medians) > 1
    again = TorchScriptSegmenter(copy, warmup=0)
    assert again.tuning.notes["memo"].startswith("the choice made earlier")
    assert (again.tuning.chosen, again.tuning.threads) == (first.tuning.chosen, first.tuning.threads)
    assert list(again.tuning.medians) == [first.tuning.key()]  # one variant built and run, not timed
    fp32 = TorchScriptSegmenter(copy, precision="fp32", warmup=0)  # other settings: tuned again
    assert "memo" not in fp32.tuning.notes


def test_nchw_variant_gives_the_plain_masks(small_model):
    from hybridtrav.segmentation.variants import _nchw

    loaded = torch.jit.load(str(small_model))
    image = torch.from_numpy(np.random.default_rng(2).integers(0, 256, (40, 64, 3), np.uint8))
    with torch.inference_mode():
        a, b = loaded(image, 0, 0), _nchw(loaded)(image, 0, 0)
    assert torch.equal(a, b)


def _with_metadata(src, dst, **changes):
    meta = _read_metadata(src) | changes
    torch.jit.save(torch.jit.load(str(src)), str(dst), _extra_files={"metadata.json": json.dumps(meta)})
    return dst


def test_a_model_whose_class_table_differs_from_the_ontology_is_refused(small_model, tmp_path):
    meta = _read_metadata(small_model)
    names = list(meta["class_names"])
    names[4], names[5] = names[5], names[4]  # water <-> sky
    with pytest.raises(ValueError, match="train id 4 is 'sky' in the model, 'water'"):
        check_class_table(meta | {"class_names": names}, "m.pt")
    table = list(meta["train_to_raw"])
    table[1] = 1
    with pytest.raises(ValueError, match="raw-id table.*train id 1 is 1 in the model, 3"):
        check_class_table(meta | {"train_to_raw": table}, "m.pt")
    with pytest.raises(ValueError, match="predicts 20 classes"):
        check_class_table(meta | {"num_classes": 20}, "m.pt")
    with pytest.raises(ValueError, match="lacks class_names"):
        check_class_table({k: v for k, v in meta.items() if k != "class_names"}, "m.pt")
    bad = _with_metadata(small_model, tmp_path / "bad.pt", class_names=names)
    with pytest.raises(ValueError, match="class names do not match the ontology"):
        TorchScriptSegmenter(bad, optimize=False)


def test_explicit_precisions_are_checked(small_model, monkeypatch):
    from hybridtrav.segmentation import cpu_inference

    with pytest.raises(ValueError, match="needs calibration frames"):
        TorchScriptSegmenter(small_model, precision="int8")
    with pytest.raises(ValueError, match="precision must be"):
        TorchScriptSegmenter(small_model, precision="fp8")
    monkeypatch.setattr(cpu_inference, "cpu_supports_bf16", lambda: False)
    with pytest.raises(ValueError, match="no native bfloat16"):
        TorchScriptSegmenter(small_model, precision="bf16")


@pytest.mark.slow
def test_int8_shipped_model_agrees_with_fp32_on_an_unseen_synthetic_frame(tmp_path):
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.pipeline.build import demo_model_path
    from hybridtrav.segmentation.int8 import MIN_AGREEMENT, quantize_int8
    from hybridtrav.sim import SimConfig, simulate_sequence

    # World 7 was never used in training; calibrate on frame 0, check on frame 1 (measured 99.6 %
    # over six frames of this world).
    simulate_sequence(tmp_path / "seq", SimConfig(seed=7, frames=2, workers=1))
    frames = [f.image for f in Rellis3DSequence(tmp_path / "seq")]
    fp32 = torch.jit.load(str(demo_model_path())).eval()
    engine = torch.backends.quantized.engine
    int8 = quantize_int8(fp32, frames[:1])
    assert torch.backends.quantized.engine == engine  # set only while quantising
    agreement = pixel_agreement(fp32, int8, frames[1:])
    assert MIN_AGREEMENT <= agreement < 1.0  # int8 changes some pixels, but few
    tuned = TorchScriptSegmenter(demo_model_path(), precision="int8", int8_frames=frames, warmup=0)
    assert tuned.precision == "int8" and float(tuned.tuning.notes["int8 agreement"]) >= 0.98


def test_int8_uses_fbgemm_and_the_full_activation_range_only_with_avx512_vnni():
    from hybridtrav.segmentation.int8 import int8_engine, int8_reduce_range

    # x86 routes to oneDNN on AMX CPUs, where the int8 ERFNet agreed with fp32 on 0.4 % of pixels
    assert int8_engine(["qnnpack", "x86", "fbgemm", "onednn"]) == "fbgemm"
    assert int8_engine(["x86", "qnnpack"]) == "x86"
    assert int8_engine(["qnnpack", "onednn"]) is None
    assert int8_reduce_range({"sse4_2", "avx2", "fma"}) is True  # vpmaddubsw's int16 sums saturate
    assert int8_reduce_range({"avx2", "avx512f", "avx512_vnni"}) is False
    assert int8_reduce_range({"avx2", "avx_vnni"}) is True  # fbgemm's VNNI kernels are AVX-512's
    assert int8_reduce_range(set()) is True
