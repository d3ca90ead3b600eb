"""Process-group set-up for torchrun: one process per GPU (or CPU process), rank 0 writes.

Under ``torchrun`` the environment holds WORLD_SIZE, RANK and LOCAL_RANK; with WORLD_SIZE > 1 the
trainer joins a process group (NCCL on CUDA, Gloo on the CPU) and wraps the model in
DistributedDataParallel. Without them it is a single process on the chosen device.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import torch
import torch.distributed as dist

__all__ = ["DistContext", "setup_distributed", "teardown_distributed", "all_reduce_sum"]


@dataclass(frozen=True)
class DistContext:
    """Where this process runs: its rank, the number of processes, and its device."""

    rank: int
    world_size: int
    device: torch.device

    @property
    def is_main(self) -> bool:
        return self.rank == 0

    @property
    def distributed(self) -> bool:
        return self.world_size > 1


def _pick_device(device: str, local_rank: int) -> torch.device:
    if device == "auto":
        return (
            torch.device(f"cuda:{local_rank}") if torch.cuda.is_available() else torch.device("cpu")
        )
    if device == "cuda":
        return torch.device(f"cuda:{local_rank}")
    return torch.device(device)


def setup_distributed(device: str = "auto") -> DistContext:
    """Read the torchrun environment, join the process group if WORLD_SIZE > 1, pick the device."""
    world_size = int(os.environ.get("WORLD_SIZE", "1"))
    rank = int(os.environ.get("RANK", "0"))
    local_rank = int(os.environ.get("LOCAL_RANK", "0"))
    dev = _pick_device(device, local_rank)
    if dev.type == "cuda":
        torch.cuda.set_device(dev)
    if world_size > 1 and not dist.is_initialized():
        dist.init_process_group(backend="nccl" if dev.type == "cuda" else "gloo")
    return DistContext(rank=rank, world_size=world_size, device=dev)


def teardown_distributed(ctx: DistContext) -> None:
    """Leave the process group (if one was joined)."""
    if ctx.distributed and dist.is_initialized():
        dist.destroy_process_group()


def all_reduce_sum(tensor: torch.Tensor, ctx: DistContext) -> torch.Tensor:
    """Sum ``tensor`` over all processes (in place); a no-op in a single process."""
    if ctx.distributed:
        dist.all_reduce(tensor, op=dist.ReduceOp.SUM)
    return tensor
