"""ERFNet and Gated-SCNN: parameter counts, output shapes, refusals, and that a few steps learn."""

from __future__ import annotations

import pytest
import torch
from torch.nn import functional as F

from hybridtrav.segmentation.erfnet import ERFNet
from hybridtrav.segmentation.gscnn import GSCNN, sobel_magnitude
from hybridtrav.segmentation.gscnn_loss import DualTaskLoss, label_boundaries


def _count(module: torch.nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


def test_erfnet_parameter_count_matches_the_published_network():
    net = ERFNet(19)
    head = _count(net.encoder.output_conv)
    assert head == 128 * 19 + 19 == 2_451
    assert _count(net) - head == 2_064_191
    assert len(net.state_dict()) and sum(v.numel() for k, v in net.named_parameters()) == 2_066_642
    # 20 classes (Cityscapes 19 + void): 2,064,256 without the head, as the ERFNet repository's model.
    net20 = ERFNet(20)
    assert _count(net20) - _count(net20.encoder.output_conv) == 2_064_256
    # BatchNorm: 3,296 channels, eps 1e-3 as published.
    bns = [m for m in net.modules() if isinstance(m, torch.nn.BatchNorm2d)]
    assert sum(m.num_features for m in bns) == 3_296 and all(m.eps == 1e-3 for m in bns)


def test_erfnet_output_shapes_full_and_encoder_only():
    net = ERFNet(19).eval()
    x = torch.rand(2, 3, 40, 64)
    with torch.no_grad():
        assert net(x).shape == (2, 19, 40, 64)
        net.encoder_only = True
        assert net(x).shape == (2, 19, 5, 8)
    dilations = [m.conv3x1_2.dilation[0] for m in net.encoder.layers if hasattr(m, "conv3x1_2")]
    assert dilations == [1] * 5 + [2, 4, 8, 16, 2, 4, 8, 16]


def test_erfnet_refuses_sizes_not_divisible_by_8_and_bad_class_counts():
    with pytest.raises(ValueError, match="divisible by 8"):
        ERFNet(19)(torch.rand(1, 3, 42, 64))
    with pytest.raises(ValueError, match="num_classes"):
        ERFNet(1)


def test_erfnet_few_training_steps_reduce_the_loss():
    torch.manual_seed(0)
    net = ERFNet(5)
    x = torch.rand(2, 3, 40, 64)
    target = (x[:, 0] * 4.99).long()  # a learnable per-pixel function of the input
    opt = torch.optim.Adam(net.parameters(), lr=5e-3)
    losses = []
    for _ in range(8):
        loss = F.cross_entropy(net(x), target)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    assert losses[-1] < 0.9 * losses[0]


def test_gscnn_output_shapes_and_size():
    net = GSCNN(19).eval()
    with torch.no_grad():
        logits, edges = net(torch.rand(1, 3, 48, 64))
    assert logits.shape == (1, 19, 48, 64) and edges.shape == (1, 1, 48, 64)
    assert _count(net) == 16_741_698 and _count(net.backbone) == 11_195_744
    with pytest.raises(ValueError, match="divisible by 8"):
        net(torch.rand(1, 3, 50, 64))


def test_gscnn_dual_task_loss_decreases_in_a_few_steps():
    torch.manual_seed(0)
    net = GSCNN(4)
    x = torch.rand(2, 3, 16, 16)
    target = torch.zeros(2, 16, 16, dtype=torch.long)
    target[:, :, :8] = 1
    target[:, :, 8:] = 2
    target[:, 12:, :] = 3
    loss_fn = DualTaskLoss(torch.ones(4))
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    totals = []
    for _ in range(4):
        logits, edges = net(x)
        loss, parts = loss_fn(logits, edges, target)
        opt.zero_grad()
        loss.backward()
        opt.step()
        totals.append(float(loss.detach()))
    assert set(parts) == {"seg", "edge", "att", "consistency"}
    assert totals[-1] < totals[0]


def test_label_boundaries_and_sobel_by_hand():
    label = torch.tensor([[[1, 1, 2, 2], [1, 1, 2, 2], [0, 0, 0, 0]]])
    edges = label_boundaries(label, ignore_index=0)[0, 0]
    # Columns 1 and 2 border each other; void (0) is never an edge nor makes one.
    assert edges.tolist() == [[0, 1, 1, 0], [0, 1, 1, 0], [0, 0, 0, 0]]
    image = torch.zeros(1, 3, 5, 5)
    image[..., 3:] = 1.0  # a vertical step between columns 2 and 3
    mag = sobel_magnitude(image)[0, 0]
    assert (
        mag[2, 0] == pytest.approx(0.0, abs=1e-5)
        and mag[2, 2] == pytest.approx(4.0)
        and mag[2, 3] == pytest.approx(4.0)
    )
