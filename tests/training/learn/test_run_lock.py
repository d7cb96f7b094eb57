"""One process trains in a run folder at a time (training/learn/run_lock.py)."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.learn.run_lock import LOCK_NAME, RunLock, pid_alive


def test_a_live_holder_is_refused_by_pid_and_the_lock_goes_with_the_block(tmp_path):
    """issue 23 item 10: two `train --resume` of one run both trained, interleaving rows."""
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (tmp_path / LOCK_NAME).write_text(json.dumps({"pid": holder.pid, "host": socket.gethostname()}))
        with pytest.raises(ConfigError, match=f"process {holder.pid} trains in it"):
            RunLock(tmp_path).acquire()
    finally:
        holder.kill()
        holder.wait()
    assert not pid_alive(holder.pid)
    with RunLock(tmp_path) as lock:  # its holder is gone: stale, taken over with a note
        assert json.loads((tmp_path / LOCK_NAME).read_text())["pid"] == os.getpid()
        assert lock.notes and "stale" in lock.notes[0]
    assert not (tmp_path / LOCK_NAME).exists()


def test_a_second_lock_in_one_run_is_refused_while_the_first_is_held(tmp_path):
    first = RunLock(tmp_path)
    first.acquire()
    other = {"pid": 1, "host": "another-host"}  # a lock of another machine cannot be checked: refused
    try:
        (tmp_path / LOCK_NAME).write_text(json.dumps(other))
        with pytest.raises(ConfigError, match="on host 'another-host'"):
            RunLock(tmp_path).acquire()
        (tmp_path / LOCK_NAME).write_text("{half wri")
        with pytest.raises(ConfigError, match="unreadable"):
            RunLock(tmp_path).acquire()
    finally:
        first.release()
    assert (tmp_path / LOCK_NAME).exists()  # not this process's any more: left alone
