"""Gated-SCNN (Takikawa et al., ICCV 2019): a regular stream, a gated shape stream and ASPP fusion.

- Regular stream: :class:`~hybridtrav.segmentation.resnet.DilatedResNet` (output stride 8; the paper
  uses a WideResNet-38, see that module for why this one is smaller).
- Shape stream: works at full input resolution. It starts from the first-stage features, and three
  gated convolution layers (GCL) each let a 1-channel map from a deeper regular-stream stage gate it,
  with residual blocks between them; a 1x1 conv then gives edge logits.
- Fusion: the edge probability is concatenated with the image-gradient magnitude (Sobel of the grey
  image; the paper uses Canny, Sobel keeps the exported file free of OpenCV), squeezed to one
  channel and fed with the deepest features into ASPP (1x1, three dilated 3x3 at rates 12/24/36 at
  1/8 resolution, as Gated-SCNN sets them for output stride 8, image pooling, plus the edge branch); a small decoder with 1/4-resolution skip
  features gives the class logits, bilinearly upsampled to the input size.

``forward`` returns ``(segmentation logits (N, C, H, W), edge logits (N, 1, H, W))``; the trainer
feeds both to :class:`~hybridtrav.segmentation.gscnn_loss.DualTaskLoss`.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from hybridtrav.segmentation.resnet import BasicBlock, DilatedResNet

__all__ = ["GSCNN", "GatedConv", "sobel_magnitude"]


def _conv_bn_relu(in_ch: int, out_ch: int, kernel: int = 1, dilation: int = 1) -> nn.Sequential:
    pad = dilation * (kernel // 2)
    return nn.Sequential(
        nn.Conv2d(in_ch, out_ch, kernel, padding=pad, dilation=dilation, bias=False),
        nn.BatchNorm2d(out_ch),
        nn.ReLU(inplace=True),
    )


def _up(t: torch.Tensor, size: list[int]) -> torch.Tensor:
    return F.interpolate(t, size=size, mode="bilinear", align_corners=False)


def sobel_magnitude(image: torch.Tensor) -> torch.Tensor:
    """Gradient magnitude of the grey image of an (N, 3, H, W) batch in [0, 1], as (N, 1, H, W)."""
    grey = (0.299 * image[:, 0:1] + 0.587 * image[:, 1:2] + 0.114 * image[:, 2:3]).float()
    kx = torch.tensor([[-1.0, 0.0, 1.0], [-2.0, 0.0, 2.0], [-1.0, 0.0, 1.0]], device=image.device)
    kernels = torch.stack([kx, kx.t()]).unsqueeze(1)
    grad = F.conv2d(F.pad(grey, (1, 1, 1, 1), mode="replicate"), kernels)
    return torch.sqrt(grad.pow(2).sum(dim=1, keepdim=True) + 1e-12).to(image.dtype)


class GatedConv(nn.Module):
    """Gated convolution layer: an attention map from [shape features, gate] scales the features.

    alpha = sigmoid(BN(1x1(ReLU(1x1(BN([f, g])))))) and the output is conv1x1(f * (1 + alpha)),
    so the gate can emphasise boundary-related pixels but never zero the shape stream.
    """

    def __init__(self, channels: int) -> None:
        super().__init__()
        self.attention = nn.Sequential(
            nn.BatchNorm2d(channels + 1),
            nn.Conv2d(channels + 1, channels + 1, 1),
            nn.ReLU(inplace=True),
            nn.Conv2d(channels + 1, 1, 1),
            nn.BatchNorm2d(1),
            nn.Sigmoid(),
        )
        self.conv = nn.Conv2d(channels, channels, 1, bias=False)

    def forward(self, features: torch.Tensor, gate: torch.Tensor) -> torch.Tensor:
        alpha = self.attention(torch.cat([features, gate], dim=1))
        return self.conv(features * (alpha + 1.0))


class ASPP(nn.Module):
    """Atrous spatial pyramid pooling with an extra branch for the fused edge map."""

    def __init__(
        self, in_ch: int, out_ch: int = 256, rates: tuple[int, int, int] = (12, 24, 36)
    ) -> None:
        super().__init__()
        self.branches = nn.ModuleList(
            [_conv_bn_relu(in_ch, out_ch, 1)] + [_conv_bn_relu(in_ch, out_ch, 3, r) for r in rates]
        )
        self.image_pool = _conv_bn_relu(in_ch, out_ch, 1)
        self.edge_branch = _conv_bn_relu(1, out_ch, 1)
        self.project = _conv_bn_relu(out_ch * 6, out_ch, 1)

    def forward(self, x: torch.Tensor, edge: torch.Tensor) -> torch.Tensor:
        size = [x.shape[2], x.shape[3]]
        outs = [branch(x) for branch in self.branches]
        pooled = self.image_pool(F.adaptive_avg_pool2d(x, 1))
        outs.append(F.interpolate(pooled, size=size, mode="bilinear", align_corners=False))
        edge_small = F.interpolate(edge, size=size, mode="bilinear", align_corners=False)
        outs.append(self.edge_branch(edge_small))
        return self.project(torch.cat(outs, dim=1))


class GSCNN(nn.Module):
    """Gated-SCNN for ``num_classes`` classes (input H, W divisible by 8, scaled to [0, 1])."""

    def __init__(self, num_classes: int) -> None:
        super().__init__()
        if not isinstance(num_classes, int) or num_classes < 2:
            raise ValueError(f"num_classes must be an int >= 2, got {num_classes!r}")
        self.num_classes = num_classes
        self.backbone = DilatedResNet()
        # Shape stream: 1-channel side outputs of deeper stages gate three GCLs.
        self.side2 = nn.Conv2d(128, 1, 1)
        self.side3 = nn.Conv2d(256, 1, 1)
        self.side4 = nn.Conv2d(512, 1, 1)
        self.shape_in = nn.Conv2d(64, 32, 1)
        self.res1, self.gate1 = BasicBlock(32, 32), GatedConv(32)
        self.res2, self.reduce2, self.gate2 = (
            BasicBlock(32, 32),
            nn.Conv2d(32, 16, 1),
            GatedConv(16),
        )
        self.res3, self.reduce3, self.gate3 = BasicBlock(16, 16), nn.Conv2d(16, 8, 1), GatedConv(8)
        self.edge_out = nn.Conv2d(8, 1, 1)
        self.fuse_gradient = nn.Conv2d(2, 1, 1)
        self.aspp = ASPP(512, 256)
        self.skip = _conv_bn_relu(64, 48, 1)
        self.head = nn.Sequential(
            _conv_bn_relu(256 + 48, 256, 3),
            _conv_bn_relu(256, 256, 3),
            nn.Conv2d(256, num_classes, 1),
        )

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        if x.dim() != 4 or x.shape[1] != 3 or x.shape[2] % 8 != 0 or x.shape[3] % 8 != 0:
            raise ValueError(
                f"GSCNN expects an (N, 3, H, W) batch with H, W divisible by 8, got {x.shape}"
            )
        size = [x.shape[2], x.shape[3]]
        f1, f2, f3, f4 = self.backbone(x)
        s = _up(self.shape_in(f1), size)
        s = self.gate1(self.res1(s), _up(self.side2(f2), size))
        s = self.gate2(self.reduce2(self.res2(s)), _up(self.side3(f3), size))
        s = self.gate3(self.reduce3(self.res3(s)), _up(self.side4(f4), size))
        edge_logits = self.edge_out(s)
        fused = torch.sigmoid(
            self.fuse_gradient(torch.cat([torch.sigmoid(edge_logits), sobel_magnitude(x)], 1))
        )
        context = self.aspp(f4, fused)
        low = self.skip(f1)
        context = F.interpolate(
            context, size=[low.shape[2], low.shape[3]], mode="bilinear", align_corners=False
        )
        logits = _up(self.head(torch.cat([context, low], dim=1)), size)
        return logits, edge_logits
