"""Background threads at a lower priority than the loop's."""

from __future__ import annotations

import os
import sys
import threading
from concurrent.futures import ThreadPoolExecutor

import pytest

from intentio.threads import BACKGROUND_NICENESS, lower_priority


def _niceness() -> int:
    return os.getpriority(os.PRIO_PROCESS, threading.get_native_id())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="per-thread nice values")
def test_a_background_thread_is_nicer_than_the_caller_and_the_caller_stays_as_it_was():
    before = _niceness()
    with ThreadPoolExecutor(1, initializer=lower_priority) as pool:
        background = pool.submit(_niceness).result()
    assert background == min(19, before + BACKGROUND_NICENESS)
    assert _niceness() == before
