"""The Dask executor's user-facing edges: a scheduler address nothing listens on is refused at
once, before Dask's client retries it for its connect timeout (10 s by default:
``studies.executors._refused``); a local-cluster task's unretrieved exception (a nanny that
could not start during a Ctrl-C) is one line, not asyncio's traceback."""

from __future__ import annotations

import socket
import time

from aeroshell.studies import executors as sx


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_closed_port_is_refused_in_well_under_a_second():
    port = _free_port()  # bound, then closed: nothing listens there
    t0 = time.perf_counter()
    why = sx._refused(f"tcp://127.0.0.1:{port}")
    assert why is not None and "refused" in why.lower()
    assert time.perf_counter() - t0 < 1.0


def test_a_listening_port_and_other_addresses_are_left_to_the_client():
    with socket.socket() as srv:
        srv.bind(("127.0.0.1", 0))
        srv.listen(1)
        assert sx._refused(f"tcp://127.0.0.1:{srv.getsockname()[1]}") is None
    for address in ("inproc://x", "tls://127.0.0.1:1", "tcp://127.0.0.1", "tcp://[::1:9"):
        assert sx._refused(address) is None


def test_the_executor_names_the_address_when_refused():
    port = _free_port()
    ex = sx.DaskExecutor(scheduler=f"tcp://127.0.0.1:{port}", timeout=30.0)
    t0 = time.perf_counter()
    try:
        ex.connect()
    except ValueError as exc:
        assert f"127.0.0.1:{port}" in str(exc)
    else:
        raise AssertionError("a refused scheduler connected")
    assert time.perf_counter() - t0 < 5.0  # not the 30 s timeout


def test_an_unretrieved_task_exception_is_one_line(capsys):
    import logging

    log = logging.getLogger("test-asyncio-stand-in")
    log.propagate = False
    handler = logging.StreamHandler()
    log.addHandler(handler)
    log.addFilter(sx._ONE_LINE)
    try:
        try:
            raise RuntimeError("Nanny failed to start.")
        except RuntimeError:
            log.error("Task exception was never retrieved\nfuture: <Task>", exc_info=True)
        log.error("another message")
    finally:
        log.removeHandler(handler)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.splitlines() == ["aeroshell: warning: dask: RuntimeError: Nanny failed to start.",
                                "another message"]

