"""The machine's measured limits, in the process that runs the benchmark: clock, FMA throughput
and read bandwidth (single core), so that every figure can carry its fraction of the roof.

Run alone: ``python benchmarks/roof.py``. Times are CPU time of the calling thread
(``time.thread_time``), best of several runs, so that other processes on a shared machine
slow the figures less than wall-clock time would (they still share caches, memory bandwidth
and, on a VM, the host).

* **clock**, vendor-neutral: a chain of dependent 64-bit integer operations ``s = (s ^ k) + x``
  (an exclusive-or and an add per step, ``k`` and ``x`` known only at run time, so the
  compiler can neither fold nor vectorise the chain; it unrolls it, which keeps every step
  dependent). A scalar integer add or exclusive-or has a latency of one cycle on every x86-64
  core of either vendor (Intel since the P6, AMD since the K7) and on AArch64 cores, so the
  chain runs at ``INT_CHAIN_CYCLES`` = 2 cycles per step whatever the machine: the clock is
  ``2 x steps / time``. The old probe, a chain of double additions, assumed the
  floating-point add latency, which is not vendor-neutral (4 cycles on Intel Skylake to
  Sapphire Rapids, 3 on AMD Zen 2-4, 2 on Zen 5); it is kept as a measured diagnostic:
  ``fadd_latency_cycles`` is the double-add latency in cycles of the measured clock.
  ``/proc/cpuinfo`` MHz is printed beside it (on a VM it is the nominal clock).
* **FMA roof**: twelve independent accumulators ``s_k += a[i] * x_k`` over an L1-resident
  array (one load per twelve FMAs), compiled like the kernels (``fastmath``, the same vector
  width LLVM picks for them): lane-FMAs per second.
* **read bandwidth**: a sum over arrays of 16 KiB (L1), 512 KiB (L2) and 256 MiB (memory),
  eight independent accumulators.
"""

from __future__ import annotations

import os
import time

import numpy as np
from machine import cpu_model
from numba import njit

#: Cycles per step of :func:`_int_chain`: a dependent exclusive-or and add, one cycle each on
#: every x86-64 and AArch64 core.
INT_CHAIN_CYCLES = 2


@njit(cache=True)
def _int_chain(n, k, x):
    s = x
    for _ in range(n):
        s = (s ^ k) + x
    return s


@njit(cache=True)
def _add_chain(n, x):
    s = x
    for _ in range(n):
        s = s + x
    return s


@njit(cache=True, fastmath=True)
def _fma_probe(a, x, reps):
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = s8 = s9 = s10 = s11 = 0.0
    x0, x1, x2, x3, x4, x5 = x[0], x[1], x[2], x[3], x[4], x[5]
    x6, x7, x8, x9, x10, x11 = x[6], x[7], x[8], x[9], x[10], x[11]
    m = a.shape[0]
    for _ in range(reps):
        for i in range(m):
            ai = a[i]
            s0 += ai * x0
            s1 += ai * x1
            s2 += ai * x2
            s3 += ai * x3
            s4 += ai * x4
            s5 += ai * x5
            s6 += ai * x6
            s7 += ai * x7
            s8 += ai * x8
            s9 += ai * x9
            s10 += ai * x10
            s11 += ai * x11
    return s0 + s1 + s2 + s3 + s4 + s5 + s6 + s7 + s8 + s9 + s10 + s11


@njit(cache=True, fastmath=True)
def _read_probe(a, reps):
    m = a.shape[0] // 8
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
    b0 = a[0 * m:1 * m]
    b1 = a[1 * m:2 * m]
    b2 = a[2 * m:3 * m]
    b3 = a[3 * m:4 * m]
    b4 = a[4 * m:5 * m]
    b5 = a[5 * m:6 * m]
    b6 = a[6 * m:7 * m]
    b7 = a[7 * m:8 * m]
    for _ in range(reps):
        for i in range(m):
            s0 += b0[i]
            s1 += b1[i]
            s2 += b2[i]
            s3 += b3[i]
            s4 += b4[i]
            s5 += b5[i]
            s6 += b6[i]
            s7 += b7[i]
    return s0 + s1 + s2 + s3 + s4 + s5 + s6 + s7


def best_cpu(fn, repeat: int = 5):
    """Best thread CPU time (s) of ``fn()`` over ``repeat`` runs, and its last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.thread_time()
        out = fn()
        best = min(best, time.thread_time() - t)
    return best, out


def best_process(fn, repeat: int = 5):
    """Best CPU time (s) of the whole process (all threads: numpy's BLAS may use several)
    over ``repeat`` runs of ``fn()``, and its last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t)
    return best, out


def best_wall(fn, repeat: int = 5):
    """Best wall-clock time (s) of ``fn()`` over ``repeat`` runs, and its last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def cpuinfo_mhz() -> float | None:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("cpu MHz"):
                    return float(line.split(":", 1)[1])
    except OSError:
        pass
    return None


def measure(quick: bool = False) -> dict:
    """Clock (Hz), single-core FMA rate (lane-FMA/s) and read bandwidths (B/s)."""
    _int_chain(10, 3, 5)
    _add_chain(10, 1.0)
    n = 20_000_000 if quick else 100_000_000
    t, _ = best_cpu(lambda: _int_chain(n, 0x5BD1E995, 7))
    clock = INT_CHAIN_CYCLES * n / t
    t_add, _ = best_cpu(lambda: _add_chain(n, 1.0))

    a = np.random.default_rng(0).random(256)
    x = np.random.default_rng(1).random(12)
    _fma_probe(a, x, 1)
    reps = 50_000 if quick else 200_000
    t, _ = best_cpu(lambda: _fma_probe(a, x, reps))
    fma = 12 * a.size * reps / t

    bw = {}
    sizes = {"L1 16 KiB": 16 << 10, "L2 512 KiB": 512 << 10, "memory 256 MiB": 256 << 20}
    for name, size in sizes.items():
        if quick and size > (64 << 20):
            size = 64 << 20
        arr = np.random.default_rng(2).random(size // 8)
        _read_probe(arr, 1)
        reps = max(1, int((4e8 if quick else 2e9) // size))
        t, _ = best_cpu(lambda arr=arr, reps=reps: _read_probe(arr, reps), repeat=3)
        bw[name] = size * reps / t
    return {"cpu": cpu_model(), "cores": os.cpu_count(), "cpuinfo_MHz": cpuinfo_mhz(),
            "clock_Hz": clock, "clock_probe": "integer xor-add chain, 2 cycles/step",
            "fadd_latency_cycles": t_add * clock / n,
            "fma_lane_per_s": fma, "fma_per_cycle": fma / clock, "read_B_per_s": bw,
            "loadavg": os.getloadavg()}


def describe(r: dict) -> str:
    bw = ", ".join(f"{k} {v / 1e9:.1f} GB/s" for k, v in r["read_B_per_s"].items())
    mhz = f"{r['cpuinfo_MHz']:.0f} MHz in /proc/cpuinfo" if r["cpuinfo_MHz"] else "no cpuinfo"
    la = ", ".join(f"{x:.1f}" for x in r["loadavg"])
    return (f"machine: {r['cpu']}, {r['cores']} cores, load average {la}\n"
            f"clock: {r['clock_Hz'] / 1e9:.2f} GHz measured (dependent integer xor-add chain, "
            f"1 cycle per operation on any x86-64; {mhz}); double-add latency measured "
            f"{r['fadd_latency_cycles']:.2f} cycles\n"
            f"roof, one core: {r['fma_lane_per_s'] / 1e9:.1f} G lane-FMA/s "
            f"({r['fma_per_cycle']:.1f} per cycle); read {bw}")


if __name__ == "__main__":
    print(describe(measure()))
