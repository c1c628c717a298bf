"""Camera images and their encoding beside the engine.

A camera and its driver run beside the neural architecture on a robot (cedar reads its
camera on a thread of its own): while the fields integrate one control period, the next
image is drawn and encoded. :class:`VisionStream` does that with a fixed schedule, so that
the run does not depend on which thread is faster: an image taken at one vision tick
reaches the fields at the next (``delayed``), one vision period late; without ``delayed``
the caller waits for the image of this tick (the order of a loop on one thread). Either
way the results are the same on any machine and for any load.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Generic, TypeVar

from intentio.threads import lower_priority

Encoded = TypeVar("Encoded")


class VisionStream(Generic[Encoded]):
    """One image per call of :meth:`next`, taken from ``world`` and passed through
    ``encode`` on the stream's thread. ``timing`` holds the seconds the stream's thread
    waited for each frame to be drawn (``render``) and spent encoding it (``encode``), and
    the caller's seconds in :meth:`next` (``vision_wait``: taking the scene, waiting for a
    frame). Images are counted when the caller takes them."""

    def __init__(self, encode: Callable[[object], Encoded], delayed: bool) -> None:
        self.encode, self.delayed = encode, delayed
        self._thread = ThreadPoolExecutor(
            1, thread_name_prefix="intentio-vision", initializer=lower_priority
        )
        self._pending: Future | None = None
        self._started: Future | None = None
        self.timing = {"render": 0.0, "encode": 0.0, "vision_wait": 0.0}

    def _develop(self, frame: Future) -> tuple[object, Encoded, float, float]:
        t0 = time.perf_counter()
        observation = frame.result()
        t1 = time.perf_counter()
        encoded = self.encode(observation)
        return observation, encoded, t1 - t0, time.perf_counter() - t1

    def start(self, world) -> None:
        """Take the image now and start drawing and encoding it; the next :meth:`next` takes
        this one instead (nothing may change the world in between). A caller with other work
        first (building the engine) does it while the image is on its way."""
        if self._started is None:
            self._started = self._thread.submit(self._develop, world.observe_later())

    def next(self, world) -> tuple[object, Encoded]:
        """(observation with its images, its encoding): of the image taken now (or at
        :meth:`start`), or with ``delayed`` of the one taken at the previous call (the first
        call: now)."""
        t0 = time.perf_counter()
        job, self._started = self._started, None
        job = job or self._thread.submit(self._develop, world.observe_later())
        ready = self._pending if (self.delayed and self._pending is not None) else job
        observation, encoded, drawing, encoding = ready.result()
        self._pending = job if self.delayed else None  # after the wait: an error keeps it
        self.timing["vision_wait"] += time.perf_counter() - t0
        self.timing["render"] += drawing
        self.timing["encode"] += encoding
        return observation, encoded

    def close(self) -> None:
        """Finish the frame under way and end the thread."""
        self._thread.shutdown(wait=True)
        self._pending = self._started = None
