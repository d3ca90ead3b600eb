"""Atomic outputs: a file or folder appears complete under its final name, or not at all.

Every writer of hybridtrav writes into a private temporary folder created beside the target (same
file system, so the final rename is atomic), flushes the bytes to disk with fsync, and only then
replaces the target with `os.replace`. When anything fails before that, the temporary folder is
removed and whatever was at the target before (an earlier run's output) is left untouched.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO


def check_output_folder(folder: Path) -> None:
    """Raise a clear error unless `folder` exists, is a folder, and new files can be made in it."""
    if not folder.exists():
        raise FileNotFoundError(f"output folder {folder} does not exist; create it first")
    if not folder.is_dir():
        raise NotADirectoryError(f"output folder {folder} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(f"output folder {folder} is not writable")


def _fsync_tree(path: Path) -> None:
    """fsync a file, or everything below a folder, so that the rename publishes durable bytes."""
    paths = [path] if path.is_file() else [p for p in path.rglob("*")] + [path]
    for item in paths:
        flags = os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if item.is_dir() else 0)
        fd = os.open(item, flags)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _fsync_folder(folder: Path) -> None:
    with contextlib.suppress(
        OSError
    ):  # some file systems refuse fsync on folders; the rename stays atomic
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _publish(temp: Path, target: Path) -> None:
    """Move the finished `temp` onto `target`; an old folder there is swapped out, then removed."""
    if temp.is_dir() and target.exists():
        # os.replace cannot replace a non-empty folder: move the old one aside first.
        aside = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.old-"))
        os.replace(target, aside / target.name)
        os.replace(temp, target)
        shutil.rmtree(aside, ignore_errors=True)
    else:
        if target.is_dir():
            raise IsADirectoryError(f"cannot replace folder {target} with a file")
        os.replace(temp, target)


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a not-yet-existing temporary path to write a file or folder to; publish it on success.

    The yielded path has the same name as `path`, inside a hidden temporary folder beside it, so
    libraries that derive names from the path (bag writers) see the final name. On a normal exit
    the result is fsynced and atomically moved to `path` (replacing an earlier output); on an
    exception, or if nothing was written, the target is left as it was and the exception propagates.
    """
    target = Path(path)
    check_output_folder(target.parent if str(target.parent) else Path("."))
    try:
        scratch = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.tmp-"))
    except OSError as error:
        raise PermissionError(
            f"cannot write into output folder {target.parent}: {error}"
        ) from error
    temp = scratch / target.name
    try:
        yield temp
        if not temp.exists():
            raise FileNotFoundError(f"nothing was written for {target}")
        _fsync_tree(temp)
        _publish(temp, target)
        _fsync_folder(target.parent)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike[str], mode: str = "wb") -> Iterator[IO]:
    """Open a temporary file for writing and atomically replace `path` with it on a normal exit.

    `mode` is "wb" (bytes) or "w" (UTF-8 text). Use it for every small output (YAML, images, npz).
    """
    if mode not in ("wb", "w"):
        raise ValueError(f"atomic_write mode must be 'wb' or 'w', got {mode!r}")
    with atomic_output(path) as temp:
        encoding = None if mode == "wb" else "utf-8"
        with open(temp, mode, encoding=encoding) as handle:
            yield handle
