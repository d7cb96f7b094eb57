"""One process trains in a run folder at a time: a lock file holding its PID.

Two ``thermalsoar train --resume RUN`` of one run would both load the same checkpoint and
both append to its learning curve, interleaving duplicated rows, and each overwrite the
other's checkpoints. :class:`RunLock` makes the second one a one-line error instead:

- taking the lock creates ``RUN/train.lock`` exclusively (``O_CREAT | O_EXCL``, atomic on
  every local file system) with the process's PID and host in it;
- a lock left by a process that is gone (killed with SIGKILL, the machine rebooted) is
  stale: it is taken over, with a note; one held by a live process on this host is a
  :class:`ConfigError` naming the PID; a lock from another host cannot be checked and is
  refused too, naming the host (remove the file once that run is known to be over);
- leaving the block removes the file, if it is still this process's.
"""

from __future__ import annotations

import json
import os
import socket
from pathlib import Path
from types import TracebackType

from thermalsoar.envs.errors import ConfigError

LOCK_NAME = "train.lock"


def pid_alive(pid: int) -> bool:
    """Whether a process with this PID exists on this host (one of another user counts)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, owned by someone else
        return True
    return True


def read_lock(path: Path) -> dict[str, object] | None:
    """The holder recorded in a lock file, or None when it cannot be read (half written)."""
    try:
        holder = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    return holder if isinstance(holder, dict) else None


class RunLock:
    """``with RunLock(run): ...`` holds ``run/train.lock`` for the block (see the module docstring)."""

    def __init__(self, run: str | Path) -> None:
        self.run = Path(run)
        self.path = self.run / LOCK_NAME
        self.notes: list[str] = []
        self._held = False

    def acquire(self) -> None:
        me = {"pid": os.getpid(), "host": socket.gethostname()}
        for _ in range(3):  # a stale lock removed, then taken: a racing process may win in between
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                self._refuse_or_clear()
                continue
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump(me, fh)
            self._held = True
            return
        raise ConfigError(f"run folder {self.run} is being locked by another process at the same moment; retry")

    def _refuse_or_clear(self) -> None:
        holder = read_lock(self.path)
        if holder is None:  # being written this instant, or damaged: a live writer finishes within a moment
            raise ConfigError(
                f"run folder {self.run} has an unreadable {LOCK_NAME}; if no process trains in it, remove {self.path}"
            )
        pid, host = holder.get("pid"), holder.get("host")
        if host != socket.gethostname():
            raise ConfigError(
                f"run folder {self.run} is locked by process {pid} on host {host!r}; if that run is "
                f"over, remove {self.path}"
            )
        if isinstance(pid, int) and not isinstance(pid, bool) and pid_alive(pid) and pid != os.getpid():
            raise ConfigError(
                f"run folder {self.run} is in use: process {pid} trains in it ({self.path}); wait for "
                "it to end or stop it first"
            )
        self.path.unlink(missing_ok=True)  # stale: its process is gone
        self.notes.append(f"removed a stale {LOCK_NAME} of process {pid}, which is no longer running")

    def release(self) -> None:
        if self._held:
            holder = read_lock(self.path)
            if holder is not None and holder.get("pid") == os.getpid():
                self.path.unlink(missing_ok=True)
            self._held = False

    def __enter__(self) -> RunLock:
        self.acquire()
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.release()
