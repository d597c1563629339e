# SPDX-License-Identifier: GPL-2.0-only
"""One run directory, one writer: RUN/run.lock, held (flock) by the driver for as long as it runs
there, taken before the run-record check so that two drivers cannot both pass it (doc/study.md,
"Resuming"). The kernel releases the lock of a process that ended, however it ended: a lock file
left by a killed driver is stale, and the next driver takes it over, saying so. The file names its
holder (pid, host, time, command) for the message of a driver that finds it taken; a driver that
ends removes it."""
import fcntl
import json
import os
import socket
import time

from .. import AnalysisError

LOCK = "run.lock"
_held = {}    # run directory (real path) -> open lock file, in this process


def lock_path(run_dir):
    return os.path.join(run_dir, LOCK)


def _holder(handle):
    handle.seek(0)
    try:
        return json.loads(handle.read() or "{}")
    except ValueError:
        return {}


def _describe(holder):
    if not holder:
        return "another process"
    return (f"pid {holder.get('pid')} on {holder.get('host')}, since {holder.get('time')}: "
            f"{holder.get('command') or 'a driver'}")


def _open_locked(run_dir):
    """The lock file, open and flock-ed, or (None, its holder) if a live process holds it. The lock is
    on the file that is at the path once taken: a releasing driver unlinks it before it unlocks."""
    path = lock_path(run_dir)
    for _ in range(10):
        handle = open(path, "a+")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = _holder(handle)
            handle.close()
            return None, holder
        try:
            if os.stat(path).st_ino == os.fstat(handle.fileno()).st_ino:
                return handle, None
        except FileNotFoundError:
            pass
        handle.close()    # unlinked by its releasing holder meanwhile: take the new one
    raise AnalysisError(f"{path}: cannot be taken (it keeps being replaced)")


def acquire(run_dir, command=""):
    """Takes run_dir's lock (creating the directory); returns a note if a stale lock was cleared, else
    None. Raises AnalysisError naming the holder if another live process holds it."""
    key = os.path.realpath(run_dir)
    if key in _held:
        return None
    os.makedirs(run_dir, exist_ok=True)
    handle, holder = _open_locked(run_dir)
    if handle is None:
        raise AnalysisError(f"{run_dir} is in use by another run ({_describe(holder)}; {lock_path(run_dir)}): "
                            "one run directory takes one writer; wait for it to end, or give another --out")
    before = _holder(handle)
    me = {"pid": os.getpid(), "host": socket.gethostname(), "time": time.strftime("%Y-%m-%d %H:%M:%S"),
          "command": command}
    handle.seek(0)
    handle.truncate()
    handle.write(json.dumps(me) + "\n")
    handle.flush()
    _held[key] = handle
    if before.get("pid"):
        return f"cleared the stale lock of {_describe(before)} (that process is gone)"
    return None


def release(run_dir):
    """Unlinks the lock file, then unlocks it (in that order: see _open_locked)."""
    handle = _held.pop(os.path.realpath(run_dir), None)
    if handle is not None:
        try:
            os.remove(lock_path(run_dir))
        except FileNotFoundError:
            pass
        fcntl.flock(handle, fcntl.LOCK_UN)
        handle.close()


class held:
    """`with runlock.held(run_dir, command):` the directory's lock for the block (re-entrant in one process)."""

    def __init__(self, run_dir, command=""):
        self.run_dir, self.command, self.taken = run_dir, command, False

    def __enter__(self):
        self.taken = os.path.realpath(self.run_dir) not in _held
        self.created = not os.path.exists(self.run_dir)
        self.note = acquire(self.run_dir, self.command)
        return self

    def __exit__(self, *exc):
        if self.taken:
            release(self.run_dir)
            if self.created and not os.listdir(self.run_dir):
                os.rmdir(self.run_dir)    # made only for the lock: a refused command leaves nothing
        return False
