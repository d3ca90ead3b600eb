"""ERFNet (Romera et al., T-ITS 2018): an efficient residual factorised encoder-decoder network.

The topology follows the published network block for block: three downsampler blocks, five
non-bottleneck-1D blocks at 1/4 resolution, eight at 1/8 with dilations 2, 4, 8, 16 (twice), then a
decoder of two transposed-convolution upsamplers with two non-bottleneck-1D blocks each and a final
2x2 transposed convolution to the class logits. There are no skip connections. For 19 classes the
network has 2,064,191 parameters plus 2,451 in the encoder-only head (a 1x1 convolution at 1/8
resolution used in the first training stage). Input height and width must be divisible by 8.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

__all__ = ["ERFNet", "DownsamplerBlock", "NonBottleneck1D", "UpsamplerBlock"]

_BN_EPS = 1e-3  # the published network uses BatchNorm with eps 1e-3


class DownsamplerBlock(nn.Module):
    """Halve the resolution: a stride-2 3x3 conv (out-in channels) beside a 2x2 max-pool (in channels)."""

    def __init__(self, in_channels: int, out_channels: int) -> None:
        super().__init__()
        self.conv = nn.Conv2d(
            in_channels, out_channels - in_channels, 3, stride=2, padding=1, bias=True
        )
        self.pool = nn.MaxPool2d(2, stride=2)
        self.bn = nn.BatchNorm2d(out_channels, eps=_BN_EPS)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(self.bn(torch.cat([self.conv(x), self.pool(x)], dim=1)))


class NonBottleneck1D(nn.Module):
    """Residual block of two factorised (3x1 then 1x3) conv pairs; the second pair is dilated."""

    def __init__(self, channels: int, dropout: float, dilation: int) -> None:
        super().__init__()
        d = dilation
        self.conv3x1_1 = nn.Conv2d(channels, channels, (3, 1), padding=(1, 0), bias=True)
        self.conv1x3_1 = nn.Conv2d(channels, channels, (1, 3), padding=(0, 1), bias=True)
        self.bn1 = nn.BatchNorm2d(channels, eps=_BN_EPS)
        self.conv3x1_2 = nn.Conv2d(
            channels, channels, (3, 1), padding=(d, 0), dilation=(d, 1), bias=True
        )
        self.conv1x3_2 = nn.Conv2d(
            channels, channels, (1, 3), padding=(0, d), dilation=(1, d), bias=True
        )
        self.bn2 = nn.BatchNorm2d(channels, eps=_BN_EPS)
        # Dropout2d(0) would still be a module in the graph; use Identity so that rate 0 costs nothing.
        self.dropout: nn.Module = nn.Dropout2d(dropout) if dropout > 0 else nn.Identity()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = F.relu(self.conv3x1_1(x))
        y = F.relu(self.bn1(self.conv1x3_1(y)))
        y = F.relu(self.conv3x1_2(y))
        y = self.dropout(self.bn2(self.conv1x3_2(y)))
        return F.relu(y + x)


class UpsamplerBlock(nn.Module):
    """Double the resolution: a 3x3 stride-2 transposed conv, BatchNorm and ReLU."""

    def __init__(self, in_channels: int, out_channels: int) -> None:
        super().__init__()
        self.conv = nn.ConvTranspose2d(
            in_channels, out_channels, 3, stride=2, padding=1, output_padding=1, bias=True
        )
        self.bn = nn.BatchNorm2d(out_channels, eps=_BN_EPS)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(self.bn(self.conv(x)))


class ERFNetEncoder(nn.Module):
    """The encoder (blocks 1-16) and its 1x1 head giving 1/8-resolution logits for stage one."""

    def __init__(self, num_classes: int) -> None:
        super().__init__()
        self.initial_block = DownsamplerBlock(3, 16)
        layers: list[nn.Module] = [DownsamplerBlock(16, 64)]
        layers += [NonBottleneck1D(64, 0.03, 1) for _ in range(5)]
        layers.append(DownsamplerBlock(64, 128))
        for _ in range(2):
            layers += [NonBottleneck1D(128, 0.3, d) for d in (2, 4, 8, 16)]
        self.layers = nn.Sequential(*layers)
        self.output_conv = nn.Conv2d(128, num_classes, 1, bias=True)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Return the 128-channel 1/8-resolution features (the head is applied by ERFNet)."""
        return self.layers(self.initial_block(x))


class ERFNetDecoder(nn.Module):
    """The decoder (blocks 17-23): two upsamplers with two non-bottleneck-1D blocks each, then logits."""

    def __init__(self, num_classes: int) -> None:
        super().__init__()
        self.layers = nn.Sequential(
            UpsamplerBlock(128, 64),
            NonBottleneck1D(64, 0.0, 1),
            NonBottleneck1D(64, 0.0, 1),
            UpsamplerBlock(64, 16),
            NonBottleneck1D(16, 0.0, 1),
            NonBottleneck1D(16, 0.0, 1),
        )
        self.output_conv = nn.ConvTranspose2d(
            16, num_classes, 2, stride=2, padding=0, output_padding=0
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.output_conv(self.layers(x))


class ERFNet(nn.Module):
    """ERFNet for ``num_classes`` classes; ``encoder_only`` returns 1/8-resolution logits (stage one).

    ``forward(x)`` takes a float (N, 3, H, W) batch scaled to [0, 1] (no mean/std normalisation, as in
    the published recipe) with H and W divisible by 8 and returns (N, C, H, W) logits, or
    (N, C, H/8, W/8) in encoder-only mode. The flag can be changed after construction (stage two
    builds the full network and loads the stage-one encoder into it).
    """

    def __init__(self, num_classes: int, encoder_only: bool = False) -> None:
        super().__init__()
        if not isinstance(num_classes, int) or num_classes < 2:
            raise ValueError(f"num_classes must be an int >= 2, got {num_classes!r}")
        self.num_classes = num_classes
        self.encoder_only = encoder_only
        self.encoder = ERFNetEncoder(num_classes)
        self.decoder = ERFNetDecoder(num_classes)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() != 4 or x.shape[1] != 3 or x.shape[2] % 8 != 0 or x.shape[3] % 8 != 0:
            raise ValueError(
                f"ERFNet expects an (N, 3, H, W) batch with H, W divisible by 8, got {x.shape}"
            )
        features = self.encoder(x)
        if self.encoder_only:
            return self.encoder.output_conv(features)
        return self.decoder(features)

    def encoder_state_dict(self) -> dict[str, torch.Tensor]:
        """The encoder's parameters and buffers (head included), for initialising stage two."""
        return {k: v for k, v in self.state_dict().items() if k.startswith("encoder.")}
