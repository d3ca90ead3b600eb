"""Safe loading: no file is read through pickle (static checks of python/, and the loaders' behaviour).

Static: every ``torch.load`` passes ``weights_only=True``, every ``np.load`` passes
``allow_pickle=False``, ``yaml.load``/``yaml.unsafe_load`` and ``pickle``/``marshal``/``shelve``/
``dill`` loads do not appear, and TorchScript files are checked before ``torch.jit.load``.
Behaviour: a checkpoint holding an arbitrary object and an .npz holding an object array are refused.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import torch

from hybridtrav.io.npz import load_grid_npz
from hybridtrav.segmentation.checkpoint import load_checkpoint

SOURCES = sorted((Path(__file__).resolve().parents[3] / "python" / "hybridtrav").rglob("*.py"))


def calls(name: str) -> list[tuple[Path, str]]:
    """(file, text of the call) for each call of ``name(`` in the sources, parentheses balanced."""
    found = []
    for path in SOURCES:
        text = path.read_text()
        for match in re.finditer(re.escape(name) + r"\(", text):
            depth, end = 1, match.end()
            while depth and end < len(text):
                depth += {"(": 1, ")": -1}.get(text[end], 0)
                end += 1
            found.append((path, text[match.start():end]))
    return found


def test_sources_were_found():
    assert len(SOURCES) > 50


def test_torch_load_is_weights_only():
    found = calls("torch.load")
    assert found, "the checkpoint loader must use torch.load"
    assert [c for c in found if "weights_only=True" not in c[1]] == []


def test_np_load_refuses_pickles():
    found = calls("np.load")
    assert found
    assert [c for c in found if "allow_pickle=False" not in c[1]] == []


@pytest.mark.parametrize("call", ["yaml.load", "yaml.unsafe_load", "yaml.full_load", "pickle.load",
                                  "pickle.loads", "marshal.load", "shelve.open", "dill.load"])
def test_no_unsafe_loader(call):
    assert calls(call) == []


def test_torchscript_files_are_checked_before_loading():
    jit_loads = calls("torch.jit.load")
    assert {path.name for path, _ in jit_loads} <= {"segmenter.py", "export.py", "probabilities.py"}
    import inspect

    from hybridtrav.segmentation import probabilities

    # the probability head reloads only the file a TorchScriptSegmenter has already checked
    assert "torch.jit.load(str(segmenter.path)" in inspect.getsource(probabilities._build_module)

    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter, _read_metadata

    init = inspect.getsource(TorchScriptSegmenter.__init__)
    assert init.index("_read_metadata(") < init.index("torch.jit.load(")
    assert "zipfile.is_zipfile" in inspect.getsource(_read_metadata)


def test_checkpoint_with_an_arbitrary_object_is_refused(tmp_path):
    path = tmp_path / "evil.pt"
    torch.save({"model": {}, "payload": Path("/")}, path)  # a class the weights-only unpickler refuses
    with pytest.raises(ValueError, match="weights-only"):
        load_checkpoint(path)


def test_npz_with_an_object_array_is_refused(tmp_path):
    path = tmp_path / "grid.npz"
    np.savez(path, layers=np.array([{"a": 1}], dtype=object))
    with pytest.raises(ValueError, match="cannot read grid archive|not a hybridtrav grid archive"):
        data = load_grid_npz(path)
        del data
