"""The campaign's writer: a thread that appends finished trials to the run store, in the
order they finished, while the next trial runs.

Writing a trial (its series compressed into an npz, then its row, fsynced) costs a few
tens of milliseconds; on the writer thread it overlaps the next trial's simulation
(zlib and the file system release the GIL). The store's rule holds unchanged: a trial's
series are on disk before its row, and a row means the trial is done. At most
``MAX_PENDING`` finished trials wait to be written; :meth:`TrialWriter.close` writes
them all before the campaign returns or raises (an interrupted campaign loses none of
its finished trials), and an error of the writer is raised in the campaign's thread, at
the next append or at close.
"""

from __future__ import annotations

import queue
import threading

from regrasp.campaign.store import RunStore
from regrasp.core.trial import TrialResult

__all__ = ["MAX_PENDING", "TrialWriter"]

MAX_PENDING = 2
_Item = tuple[int, int, TrialResult] | None


class TrialWriter:
    """Appends to ``store`` on one thread (module docs)."""

    def __init__(self, store: RunStore) -> None:
        self.store = store
        self._queue: queue.Queue[_Item] = queue.Queue(maxsize=MAX_PENDING)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="regrasp-trial-writer", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while (item := self._queue.get()) is not None:
            if self._error is None:  # after a failure, the rest is not written
                try:
                    self.store.append(*item)
                except BaseException as e:
                    self._error = e

    def _raise(self) -> None:
        if self._error is not None:
            raise self._error

    def append(self, index: int, seed: int, result: TrialResult) -> None:
        """Queues trial ``index`` for the store (waits while MAX_PENDING are queued)."""
        self._raise()
        self._queue.put((index, seed, result))

    def close(self) -> None:
        """Writes every queued trial, ends the thread; raises the writer's error, if any."""
        if self._thread.is_alive():
            self._queue.put(None)
            self._thread.join()
        self._raise()
