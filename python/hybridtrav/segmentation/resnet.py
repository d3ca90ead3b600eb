"""A dilated ResNet-18-style backbone (output stride 8), the regular stream of our Gated-SCNN.

Gated-SCNN's paper uses a WideResNet-38 regular stream; torchvision is not installable beside the
torch build used here, and an ImageNet-pretrained WideResNet-38 could not be had anyway, so the
stream is a modest ResNet written here: a 3-conv stem, four stages of two basic residual blocks
(64, 128, 256, 512 channels) and, as in Gated-SCNN and DeepLab, stages 3 and 4 keep the 1/8
resolution with dilations 2 and 4 instead of striding: 11,195,744 parameters (the whole
Gated-SCNN built on it has 16,741,698 for 19 classes).
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

__all__ = ["BasicBlock", "DilatedResNet"]


class BasicBlock(nn.Module):
    """Two 3x3 convs with BatchNorm and an identity (or 1x1 projected) shortcut."""

    def __init__(self, in_ch: int, out_ch: int, stride: int = 1, dilation: int = 1) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(
            in_ch, out_ch, 3, stride, padding=dilation, dilation=dilation, bias=False
        )
        self.bn1 = nn.BatchNorm2d(out_ch)
        self.conv2 = nn.Conv2d(
            out_ch, out_ch, 3, 1, padding=dilation, dilation=dilation, bias=False
        )
        self.bn2 = nn.BatchNorm2d(out_ch)
        self.shortcut: nn.Module = nn.Identity()
        if stride != 1 or in_ch != out_ch:
            self.shortcut = nn.Sequential(
                nn.Conv2d(in_ch, out_ch, 1, stride, bias=False), nn.BatchNorm2d(out_ch)
            )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = F.relu(self.bn1(self.conv1(x)))
        y = self.bn2(self.conv2(y))
        return F.relu(y + self.shortcut(x))


def _stage(in_ch: int, out_ch: int, stride: int, dilation: int) -> nn.Sequential:
    return nn.Sequential(
        BasicBlock(in_ch, out_ch, stride, max(1, dilation // 2)),
        BasicBlock(out_ch, out_ch, 1, dilation),
    )


class DilatedResNet(nn.Module):
    """Returns the features of the four stages: 1/4 (64 ch), 1/8 (128), 1/8 (256), 1/8 (512)."""

    def __init__(self) -> None:
        super().__init__()
        self.stem = nn.Sequential(
            nn.Conv2d(3, 32, 3, 2, 1, bias=False),
            nn.BatchNorm2d(32),
            nn.ReLU(inplace=True),
            nn.Conv2d(32, 32, 3, 1, 1, bias=False),
            nn.BatchNorm2d(32),
            nn.ReLU(inplace=True),
            nn.Conv2d(32, 64, 3, 1, 1, bias=False),
            nn.BatchNorm2d(64),
            nn.ReLU(inplace=True),
            nn.MaxPool2d(3, 2, 1),
        )
        self.layer1 = _stage(64, 64, 1, 1)
        self.layer2 = _stage(64, 128, 2, 1)
        self.layer3 = _stage(128, 256, 1, 2)
        self.layer4 = _stage(256, 512, 1, 4)

    def forward(
        self, x: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        f1 = self.layer1(self.stem(x))
        f2 = self.layer2(f1)
        f3 = self.layer3(f2)
        f4 = self.layer4(f3)
        return f1, f2, f3, f4
