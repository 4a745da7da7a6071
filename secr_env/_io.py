"""Atomic file writes: a reader never sees a half-written file, a crash never loses the old one."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success rename it over ``path``.

    The temporary file lives in the same directory so the final ``os.replace`` is atomic. On an
    exception the temporary file is removed and ``path`` is left untouched. A symbolic link is
    followed (the file it points to is replaced, the link stays); an existing file keeps its
    permission bits.

    Raises:
        ValueError: ``path`` exists and is not a regular file (a directory, FIFO or device),
            which a rename would replace; checked before anything is written.
    """
    target = Path(os.path.realpath(path))
    kind = _not_a_file(target)
    if kind:
        raise ValueError(f"output path {os.fspath(path)!r} is {kind}: allowed a file path")
    mode = stat.S_IMODE(target.stat().st_mode) if target.exists() else None
    target.parent.mkdir(parents=True, exist_ok=True)
    # The temporary name keeps the real extension last, so tools that infer the format from it
    # (ffmpeg, savefig) write the right thing.
    fd, tmp = tempfile.mkstemp(
        prefix=f".{target.stem}.", suffix=f".partial{target.suffix}", dir=target.parent
    )
    os.close(fd)
    tmp_path = Path(tmp)
    # mkstemp creates the file 0600; give it the permissions a plain open() would.
    if mode is None:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    os.chmod(tmp_path, mode)
    try:
        yield tmp_path
        with open(tmp_path, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def _not_a_file(target: Path) -> str | None:
    """What ``target`` is if it exists and is not a regular file (a rename would replace it),
    else None."""
    if not target.exists() or target.is_file():
        return None
    return "a directory" if target.is_dir() else "not a regular file"


def _check_writable(location: Path, name: str, shown: str) -> None:
    """ValueError naming ``name`` unless the nearest existing directory at or above
    ``location`` is a writable directory."""
    parent = location
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"invalid {name}={shown!r}: {parent} is not a writable directory")


def check_output_path(path: str | os.PathLike[str], name: str) -> Path:
    """``path`` as a :class:`Path` if a file can be written there; else ``ValueError`` naming
    the argument ``name``. For commands to call before their long work starts.

    Refused: an existing directory, FIFO or device (symbolic links are followed), and a
    location whose nearest existing parent is not a writable directory.
    """
    target = Path(os.path.realpath(path))
    kind = _not_a_file(target)
    if kind:
        raise ValueError(f"invalid {name}={os.fspath(path)!r}: it is {kind} (allowed a file path)")
    _check_writable(target.parent, name, os.fspath(path))
    return Path(path)


def check_output_dir(
    path: str | os.PathLike[str], name: str, shown: str | os.PathLike[str] | None = None
) -> Path:
    """``path`` as a :class:`Path` if it is, or can be made, a writable directory; else
    ``ValueError`` naming the argument ``name`` (with the value ``shown``, default ``path``)."""
    _check_writable(Path(path), name, os.fspath(path if shown is None else shown))
    return Path(path)
