"""Writing files atomically: to a temporary name in the same folder, renamed when complete,
so an interrupted write never leaves a half file that looks whole.

A temporary name carries the writer's process id (``.<stem>.<pid>.<random><suffix>.tmp``):
the next write of the same file removes temporaries whose writer is gone (killed during a
save). Ctrl-C during a write is held back until the write is over or cleaned up, then raised,
so it is never lost inside a library's C code.
"""

from __future__ import annotations

import glob
import os
import signal
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists but belongs to someone else
        return True
    return True


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporaries of ``path`` left by writers that no longer run; return them."""
    path = Path(path)
    removed = []
    pattern = f".{glob.escape(path.stem)}.*{glob.escape(path.suffix)}.tmp"
    for tmp in path.parent.glob(pattern):
        pid = tmp.name[len(path.stem) + 2 :].split(".", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


@contextmanager
def deferred_interrupt() -> Iterator[None]:
    """Hold back SIGINT (Ctrl-C) inside the block; raise KeyboardInterrupt after it. A second
    Ctrl-C interrupts at once (for a write that hangs)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []

    def hold(number, frame) -> None:
        if received:
            raise KeyboardInterrupt
        received.append(number)

    previous = signal.signal(signal.SIGINT, hold)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success it becomes ``path`` (with the usual
    permissions), on failure or Ctrl-C it is removed and ``path`` is left as it was."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.stem}.{os.getpid()}.", suffix=path.suffix + ".tmp", dir=path.parent
    )
    os.close(fd)
    with deferred_interrupt():  # a Ctrl-C during the write is raised once it is complete
        try:
            yield Path(tmp)
            os.chmod(tmp, _default_mode())  # mkstemp creates 0600 files
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
