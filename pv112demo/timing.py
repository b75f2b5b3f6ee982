"""Timing on a shared, noisy machine: interleaved rounds, medians, ratios from the same rounds.

A load spike from another process slows whatever runs during it. Timing one configuration for
forty frames and then its reference for forty more lets a spike land on one of them only, and
a ratio below 1 ("0.68x floor") comes out. Here every round runs each measured function once,
the order reversed every other round (A B C, C B A, ...) so that drift and which-goes-first
cancel, and each function's median is taken over the same rounds: a spike hits all of them.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class Timing:
    """The samples of one measured function, in seconds.

    Attributes:
        samples: Wall-clock time, one per round.
        cpu: The process's CPU time over the same calls (every thread: the software
            rasterizer's too). A frame preempted by another process waits without spending
            CPU time: on a loaded machine it is the steadier measure of what a frame costs.
    """

    samples: tuple[float, ...]
    cpu: tuple[float, ...] = ()

    @property
    def ms(self) -> float:
        """The median wall-clock time, in milliseconds."""
        return statistics.median(self.samples) * 1000.0

    @property
    def cpu_ms(self) -> float:
        """The median CPU time, in milliseconds."""
        return statistics.median(self.cpu) * 1000.0 if self.cpu else float("nan")

    @property
    def spread(self) -> float:
        """Half the interquartile range over the median (the noise of this run)."""
        if len(self.samples) < 4:
            return float("nan")
        q1, _, q3 = statistics.quantiles(self.samples, n=4)
        return (q3 - q1) / 2.0 / statistics.median(self.samples)

    def cpu_timing(self) -> Timing:
        """The CPU times as the samples (for :func:`paired_ratio`)."""
        return Timing(self.cpu, self.cpu)


def interleaved(functions: Mapping[str, Callable[[], object]], rounds: int,
                warmup: int = 2) -> dict[str, Timing]:
    """Time each function once per round, alternating the order; ``warmup`` rounds untimed.

    Each function must finish its own work (``ctx.finish()`` for the GPU) before returning. A
    function that returns a pair of floats has timed itself (wall, CPU seconds): one that
    must prepare untimed work around what it measures (a mouse press before a drag frame).
    """
    names = list(functions)
    walls: dict[str, list[float]] = {name: [] for name in names}
    cpus: dict[str, list[float]] = {name: [] for name in names}
    for r in range(warmup + rounds):
        for name in (names if r % 2 == 0 else names[::-1]):
            start, start_cpu = time.perf_counter(), time.process_time()
            own = functions[name]()
            if isinstance(own, tuple):
                wall, cpu = own
            else:
                wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
            if r >= warmup:
                walls[name].append(wall)
                cpus[name].append(cpu)
    return {name: Timing(tuple(walls[name]), tuple(cpus[name])) for name in names}


def ratio(a: Timing, b: Timing) -> float:
    """Median of ``a`` over median of ``b`` (both from the same rounds)."""
    return a.ms / b.ms if b.ms > 0 else float("nan")


def paired_ratio(a: Timing, b: Timing) -> float:
    """The median over rounds of ``a``'s time over ``b``'s in the same round.

    Each round's two frames ran a few milliseconds apart, under the same load: their ratio
    cancels what a slow stretch of the run does to both.
    """
    ratios = [x / y for x, y in zip(a.samples, b.samples) if y > 0]
    return statistics.median(ratios) if ratios else float("nan")
