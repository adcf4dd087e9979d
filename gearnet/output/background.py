"""One thread per run for what follows the integrator (the post-pass, the streamed analyses, the
sinks' writes), so that they run beside the integration instead of after each block of it.

    worker = OutputThread(handle, depth=2)   # handle(item) is called on the thread, in order
    worker.put(item)     # waits while `depth` items are queued: memory stays bounded
    worker.finish()      # waits until every item is handled; raises handle's first error here
    worker.stop()        # the abort path: drops what waits, waits for the item being handled

An exception of `handle` stops the handling (the items after it are dropped) and is raised in the
caller's thread by the next put() or by finish(), as if handle had been called there. The thread is
a daemon: a process that exits without finish() (a kill) does not wait for it. The kernels release
the GIL (gearnet.kernel: nogil), so the thread runs while the integrator steps.
"""
from __future__ import annotations

import queue
import threading

DEPTH = 2  # blocks queued behind the one being handled: a few tens of MB for the bundled gearbox
_END = object()


class OutputThread:
    def __init__(self, handle, depth: int = DEPTH, name: str = "gearnet-output"):
        self.handle = handle
        self.items: queue.Queue = queue.Queue(maxsize=max(1, int(depth)))
        self.error: BaseException | None = None
        self._dropping = False
        self.thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while True:
            item = self.items.get()
            if item is _END:
                return
            if self.error is not None or self._dropping:
                continue  # keep taking items, so that a put() never waits on a stopped thread
            try:
                self.handle(item)
            except BaseException as exc:  # noqa: BLE001 - raised in the caller's thread
                self.error = exc

    def put(self, item) -> None:
        self._raise()
        self.items.put(item)

    def finish(self) -> None:
        self.items.put(_END)
        self.thread.join()
        self._raise()

    def stop(self) -> None:
        self._dropping = True
        try:
            while True:
                self.items.get_nowait()
        except queue.Empty:
            pass
        if self.thread.is_alive():
            self.items.put(_END)
            self.thread.join()

    def _raise(self) -> None:
        if self.error is not None:
            raise self.error
