"""On an empty numba cache, the demo's background compile is what the flight then loads.

``aeroshell demo`` starts the flight kernel's compile in a child process when the cache lacks
it (:mod:`aeroshell.precompile`) and waits for it before its first flight. The check, in a
child with an empty cache: the kernel is missing, the background compile starts and ends
cleanly, the kernel is then cached, and Mars Pathfinder's flight loads it (a cache hit, no
compile) and peaks within 1 % of the flight-measured 155.38 m/s^2 at 77.52 s
(trajectory/data/README.md). A second ``background()`` on the warm cache compiles nothing
(its child finds the kernel cached and ends; the cache keeps one file per kernel).

The background compiles the guided flight too, and every kernel it compiled is in the cache
once: numba types a constant integer argument as its literal value and compiles the callee
once per value (a literal stride of 1 in the guided loop's first call once made a second 12 s
specialisation of the whole flight kernel, the lookups' constant indices eight of ``_hunt``;
``trajectory.eom_tables.runtime_int``), and each specialisation is one cache file.
"""

from __future__ import annotations

import collections
import json
import os
import re
import subprocess
import sys

import pytest

#: Compiling the flight kernel from an empty cache takes ~15 s.
pytestmark = pytest.mark.slow

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

_SNIPPET = r"""
import json
from aeroshell import precompile as pc
before = pc.flight_kernel_cached()
with pc.background(("flight", "guided")) as bg:
    started = bg.proc is not None
    bg.wait()
    rc = bg.proc.returncode if started else None
after = pc.flight_kernel_cached()
with pc.background(("flight",)) as bg2:  # a warm cache: the child looks and ends
    bg2.wait()
    again = bg2.proc.returncode
from aeroshell.trajectory import eom, flight_case, fly
r = fly.fly(flight_case.load("pathfinder"), history="columns")
s = eom.integrate.stats
print(json.dumps({"before": before, "started": started, "rc": rc, "after": after,
                  "again": again, "hits": sum(s.cache_hits.values()),
                  "misses": sum(s.cache_misses.values()),
                  "peak": r.summary["peak_deceleration"],
                  "peak_t": r.summary["peak_deceleration_time"]}))
"""


def test_the_background_compile_is_what_the_flight_loads(tmp_path):
    cache = tmp_path / "numba_cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache),
           "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    r = subprocess.run([sys.executable, "-c", _SNIPPET], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=900)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got["before"] is False and got["started"] and got["rc"] == 0
    assert got["after"] is True and got["again"] == 0
    assert got["hits"] == 1 and got["misses"] == 0  # loaded, not compiled again
    assert abs(got["peak"] / 155.38 - 1.0) < 0.01
    assert abs(got["peak_t"] - 77.52) < 0.5
    # one cache file (specialisation) per compiled kernel
    files = collections.Counter(re.sub(r"\.\d+\.nbc$", "", f.name)
                                for f in cache.rglob("*.nbc"))
    names = {k.split("-")[0] for k in files}
    for kernel in ("eom.integrate", "eom_tables._hunt", "eom._track", "eom._refine",
                   "guidance_kernel.fly_guided"):
        assert kernel in names, f"{kernel} was not compiled"
    many = {k: n for k, n in files.items() if n > 1}
    assert not many, f"compiled more than once: {many}"
