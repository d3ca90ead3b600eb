"""IoU and both mIoU conventions from a confusion matrix worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES, confusion_matrix, iou_from_confusion


def test_miou_from_hand_made_confusion_matrix():
    conf = np.zeros((19, 19), dtype=np.int64)
    conf[0, 0] = 1000  # void rows never count
    conf[1, 1], conf[1, 2] = 8, 2  # grass: TP 8, FN 2
    conf[2, 2], conf[2, 1] = 6, 4  # tree: TP 6, FN 4 (predicted grass)
    conf[3, 3] = 5  # pole: perfect
    conf[5, 0] = 10  # sky: all predicted void, IoU 0
    result = iou_from_confusion(conf)
    # grass: 8 / (8 + 2 + 4) ; tree: 6 / (6 + 4 + 2) ; pole 1 ; sky 0 ; others undefined.
    assert result.iou[1] == pytest.approx(8 / 14)
    assert result.iou[2] == pytest.approx(6 / 12)
    assert result.iou[3] == pytest.approx(1.0)
    assert result.iou[5] == pytest.approx(0.0)
    assert math.isnan(result.iou[4]) and result.defined_classes == 4
    expected_sum = 8 / 14 + 6 / 12 + 1.0 + 0.0
    assert result.miou_18 == pytest.approx(expected_sum / 4)
    assert result.miou_19 == pytest.approx(expected_sum / 19)
    assert result.pixel_accuracy == pytest.approx((8 + 6 + 5) / (10 + 10 + 5 + 10))


def test_readme_convention_on_the_published_gscnn_row():
    # The README's GSCNN IoUs: their sum / 19 is the README mean 50.13, / 18 the paper's 52.92.
    ious = [
        97.02,
        84.95,
        78.52,
        70.33,
        83.82,
        45.52,
        90.31,
        71.49,
        66.03,
        55.12,
        2.92,
        41.86,
        46.51,
        54.64,
        6.90,
        0.94,
        44.18,
        11.47,
    ]
    conf = np.zeros((19, 19))
    for t, value in enumerate(ious, start=1):  # IoU = TP / (TP + FN) with FN predicted as void
        conf[t, t] = value
        conf[t, 0] = 100 - value
    result = iou_from_confusion(conf)
    assert 100 * result.miou_19 == pytest.approx(50.13, abs=0.01)
    assert 100 * result.miou_18 == pytest.approx(52.92, abs=0.01)


def test_confusion_matrix_ignores_void_targets_and_refuses_bad_input():
    target = np.array([[0, 1, 1], [2, 2, 0]])
    pred = np.array([[5, 1, 2], [2, 2, 1]])
    conf = confusion_matrix(target, pred).numpy()
    assert conf.sum() == 4 and conf[1, 1] == 1 and conf[1, 2] == 1 and conf[2, 2] == 2
    with pytest.raises(ValueError, match="shape"):
        confusion_matrix(target, pred[:, :2])
    with pytest.raises(ValueError, match="predictions must lie"):
        confusion_matrix(target, pred + 30)
    assert (
        TRAIN_CLASS_NAMES[0] == "void"
        and TRAIN_CLASS_NAMES[1] == "grass"
        and len(TRAIN_CLASS_NAMES) == 19
    )
