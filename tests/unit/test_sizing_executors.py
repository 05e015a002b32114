"""The executor interface: serial and joblib give the same results; failures are recorded."""

from __future__ import annotations

import pytest
from aeroshell.sizing import executors as ex


def square(x):
    if x == 3:
        raise RuntimeError("three")
    return x * x


def test_serial_and_joblib_agree_and_record_failures():
    items = list(range(8))
    s = ex.ordered(ex.get("serial"), square, items, catch=True)
    assert s[3] == ex.Failed("RuntimeError: three") and not s[3]
    assert [v for i, v in enumerate(s) if i != 3] == [x * x for x in items if x != 3]
    j = ex.ordered(ex.get(workers=2), square, items, catch=True)
    assert j == s
    with pytest.raises(RuntimeError):
        list(ex.get("serial").map(square, items))


def test_registry():
    assert {"serial", "joblib"} <= set(ex.names())
    assert isinstance(ex.get(workers=1), ex.SerialExecutor)
    assert isinstance(ex.get(workers=2), ex.JoblibExecutor)
    with pytest.raises(ValueError, match="executor"):
        ex.get("spark")
    with pytest.raises(ValueError, match="workers"):
        ex.get(workers=0)
    ex.register("mine", lambda workers=1, **kw: ex.SerialExecutor())
    assert isinstance(ex.get("mine"), ex.SerialExecutor)
