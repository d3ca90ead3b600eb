"""The Gated-SCNN dual-task loss: segmentation CE, edge BCE and the dual-task regularisers.

Terms (weights as in the paper's code: 1, 20, 1, 1):

- ``seg``: class-weighted cross-entropy of the segmentation logits (ignore id excluded);
- ``edge``: binary cross-entropy of the shape stream's edge logits against the boundaries of the
  ground-truth label, positives weighted by the share of negatives (edges are rare);
- ``att`` (regulariser from edges to segmentation): the cross-entropy restricted to pixels where the
  predicted edge probability exceeds 0.8, so that the segmentation is right where the shape stream
  sees a boundary;
- ``consistency`` (regulariser from segmentation to edges): the L1 difference between the boundary
  magnitude of the predicted class probabilities and that of the one-hot ground truth, on pixels
  that are boundaries in either; a softmax stands in for the paper's Gumbel softmax.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID

__all__ = ["label_boundaries", "DualTaskLoss"]


def label_boundaries(label: torch.Tensor, ignore_index: int = IGNORE_TRAIN_ID) -> torch.Tensor:
    """(N, H, W) train ids -> (N, 1, H, W) float 1 where a 4-neighbour has another (non-ignored) id."""
    lab = label.unsqueeze(1).float()
    padded = F.pad(lab, (1, 1, 1, 1), mode="replicate")
    h, w = label.shape[-2:]
    edge = torch.zeros_like(lab, dtype=torch.bool)
    for dy, dx in ((0, 1), (2, 1), (1, 0), (1, 2)):
        neighbour = padded[:, :, dy : dy + h, dx : dx + w]
        edge |= (neighbour != lab) & (neighbour != ignore_index)
    return (edge & (lab != ignore_index)).float()


def _probability_boundaries(prob: torch.Tensor) -> torch.Tensor:
    """Per-class boundary magnitude of (N, C, H, W) maps: the largest absolute 4-neighbour difference."""
    padded = F.pad(prob, (1, 1, 1, 1), mode="replicate")
    h, w = prob.shape[-2:]
    diffs = [
        (padded[:, :, dy : dy + h, dx : dx + w] - prob).abs()
        for dy, dx in ((0, 1), (2, 1), (1, 0), (1, 2))
    ]
    return torch.stack(diffs).amax(dim=0)


class DualTaskLoss(nn.Module):
    """Gated-SCNN training loss; ``forward`` returns the total and a dict of the four terms."""

    def __init__(
        self,
        class_weights: torch.Tensor | None,
        ignore_index: int = IGNORE_TRAIN_ID,
        weights: tuple[float, float, float, float] = (1.0, 20.0, 1.0, 1.0),
        edge_threshold: float = 0.8,
    ) -> None:
        super().__init__()
        self.register_buffer(
            "class_weights", class_weights if class_weights is not None else torch.empty(0)
        )
        self.ignore_index = ignore_index
        self.weights = weights
        self.edge_threshold = edge_threshold

    def _ce(self, logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        weight = self.class_weights if self.class_weights.numel() else None
        return F.cross_entropy(logits, target, weight=weight, ignore_index=self.ignore_index)

    def forward(
        self, logits: torch.Tensor, edge_logits: torch.Tensor, target: torch.Tensor
    ) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        seg = self._ce(logits, target)
        gt_edges = label_boundaries(target, self.ignore_index)
        positives = gt_edges.sum()
        pos_weight = (gt_edges.numel() - positives) / positives.clamp(min=1.0)
        edge = F.binary_cross_entropy_with_logits(
            edge_logits.float(), gt_edges, pos_weight=pos_weight
        )
        # Edges -> segmentation: CE only where the shape stream is confident of a boundary.
        confident = torch.sigmoid(edge_logits.detach()).squeeze(1) > self.edge_threshold
        att_target = torch.where(confident, target, torch.full_like(target, self.ignore_index))
        att = (
            self._ce(logits, att_target)
            if bool((att_target != self.ignore_index).any())
            else logits.sum() * 0
        )
        # Segmentation -> edges: boundaries of the predicted probabilities must match the label's.
        valid = (target != self.ignore_index).unsqueeze(1)
        one_hot = F.one_hot(target.clamp(min=0), logits.shape[1]).permute(0, 3, 1, 2).float()
        pred_b = _probability_boundaries(torch.softmax(logits.float(), dim=1))
        gt_b = _probability_boundaries(one_hot)
        region = (
            (gt_b.amax(1, keepdim=True) > 0) | (pred_b.detach().amax(1, keepdim=True) > 0.5)
        ) & valid
        diff = (pred_b - gt_b).abs().sum(1, keepdim=True)
        consistency = (diff * region).sum() / region.sum().clamp(min=1)
        w = self.weights
        total = w[0] * seg + w[1] * edge + w[2] * att + w[3] * consistency
        return total, {
            "seg": seg.detach(),
            "edge": edge.detach(),
            "att": att.detach(),
            "consistency": consistency.detach(),
        }
