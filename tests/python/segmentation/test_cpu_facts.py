"""The CPU facts every benchmark row and the bf16 fallback read (segmentation/cpu_inference.py)."""

from __future__ import annotations

from hybridtrav.segmentation.cpu_inference import _cpuinfo


def test_model_and_flags_come_from_the_first_cpu(tmp_path):
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse4_2 avx avx2 fma\n\n"
                    "processor\t: 1\nmodel name\t: Other CPU\nflags\t\t: fpu avx512f\n")
    assert _cpuinfo(info) == ("AMD EPYC", {"fpu", "sse4_2", "avx", "avx2", "fma"})


def test_a_missing_cpuinfo_is_an_unknown_cpu_without_flags(tmp_path):
    assert _cpuinfo(tmp_path / "absent") == ("unknown CPU", set())
