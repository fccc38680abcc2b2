"""Progress on standard error, in ``pamdp run``'s words: runs done / total, episodes per second,
the time elapsed and the ETA, at most every ten seconds and at the end."""

from __future__ import annotations

import math
import sys
import time

#: Seconds between two progress lines.
LOG_EVERY = 10.0


class Progress:
    """Counts finished runs of ``pending`` and prints ``pamdp run``'s progress lines."""

    def __init__(self, name: str, pending: int, total: int, episodes: int, *, enabled: bool) -> None:
        self.name, self.pending, self.enabled = name, pending, enabled
        self.done = 0
        self.episodes = 0
        self.start = time.monotonic()
        self.last_line = self.start
        if enabled:
            print(f"{name}: {pending} of {total} runs to compute, {episodes} training episodes each", file=sys.stderr)

    def run_finished(self, episodes: int) -> None:
        """One more run is done, of ``episodes`` training episodes."""
        self.done += 1
        self.episodes += episodes
        if time.monotonic() - self.last_line >= LOG_EVERY:
            self.last_line = time.monotonic()
            self.line()

    def line(self) -> None:
        """Prints the progress line now."""
        if not self.enabled or self.pending == 0:
            return
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.pending - self.done) if self.done else math.nan
        rate = self.episodes / max(elapsed, 1e-9)
        print(
            f"{self.name}: {self.done}/{self.pending} runs, {rate:.0f} episodes/s, {elapsed:.0f} s elapsed, "
            f"ETA {eta:.0f} s",
            file=sys.stderr,
        )
