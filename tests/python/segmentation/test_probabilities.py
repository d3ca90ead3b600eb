"""Class probabilities from the segmenters (segmentation/probabilities.py) and the risk mode's demands."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.pipeline.build import demo_model_path
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.segmentation.probabilities import ClassProbabilities, has_probabilities
from hybridtrav.segmentation.segmenter import NoSegmenter, OracleSegmenter, TorchScriptSegmenter

RISK = {"fusion": {"mode": "risk"}}


def test_torchscript_probabilities_at_network_resolution():
    segmenter = TorchScriptSegmenter(demo_model_path(), warmup=0)
    image = (np.random.default_rng(3).random((400, 640, 3)) * 255).astype(np.uint8)
    result = segmenter.segment_probabilities(image, (640, 400))
    width, height = segmenter.input_size
    assert result.probabilities.shape == (height, width, 19) and result.probabilities.dtype == np.float32
    np.testing.assert_allclose(result.probabilities.sum(axis=2), 1.0, atol=1e-5)
    assert result.channel_ids == tuple(int(i) for i in segmenter.train_to_raw)
    # the mask is the argmax of the same logits, upsampled as the exported wrapper does
    assert (result.mask == segmenter.segment(image, (640, 400))).mean() > 0.999
    top = np.asarray(result.channel_ids)[result.probabilities.argmax(axis=2)]
    assert (top == result.mask[1::2, 1::2]).mean() > 0.99


def test_oracle_is_one_hot_and_none_has_nothing():
    labels = np.full((40, 60), 3, np.uint8)
    labels[:10] = 7
    result = OracleSegmenter().segment_probabilities(np.zeros((40, 60, 3), np.uint8), labels=labels)
    probabilities, ids = result.one_hot()
    assert ids == (3, 7) and probabilities.shape == (40, 60, 2)
    assert (probabilities[:10, :, 1] == 1).all() and (probabilities[10:, :, 0] == 1).all()
    assert NoSegmenter().segment_probabilities(np.zeros((40, 60, 3), np.uint8)) is None
    assert has_probabilities(NoSegmenter()) and isinstance(result, ClassProbabilities)


class MaskOnly:
    def segment(self, image, output_size=None, *, labels=None):
        return None


def test_risk_mode_refuses_a_segmenter_without_probabilities():
    config = load_pipeline_config(overrides=RISK, use_environment=False)
    with pytest.raises(ValueError, match="no probability output"):
        Pipeline(config, segmenter=MaskOnly())
    Pipeline(load_pipeline_config(use_environment=False), segmenter=MaskOnly())  # eq. 5 needs none


def test_risk_settings_are_validated():
    from hybridtrav.config.loading import SettingsError

    for alpha in (0.0, 1.0, 1.2):
        with pytest.raises(SettingsError, match="cvar_alpha"):
            load_pipeline_config(overrides={"fusion": {"mode": "risk", "cvar_alpha": alpha}}, use_environment=False)
    with pytest.raises(SettingsError, match="mode"):
        load_pipeline_config(overrides={"fusion": {"mode": "cvar"}}, use_environment=False)
