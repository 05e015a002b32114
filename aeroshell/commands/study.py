"""``aeroshell study``: run a design-space study, resumably, on local processes or Dask.

``aeroshell study NAME|FILE.toml [-o DIR] [--workers N] [--executor serial|joblib|dask]
[--scheduler tcp://HOST:8786] [--quick] [--reading NAME] [--retry-failed] [--restart]
[--allow-custom-evaluator] [--json] [--check]``

Cases are appended to ``DIR/results.sqlite`` as each finishes; rerunning on the same folder
computes only the missing cases (``--retry-failed`` re-runs the failed ones). The store
records the study's definition: a rerun with a changed definition is refused (``--restart``
discards the folder's results and starts again). A failed case is recorded with its error and
the study goes on. A study file naming its own evaluator (``evaluate = "module:function"``)
runs only with ``--allow-custom-evaluator`` (it imports and runs that Python code).
``--scheduler`` sends the cases to a running dask.distributed scheduler; ``--executor dask``
starts a local cluster of ``--workers`` single-threaded processes. ``aeroshell report DIR``
writes the plots and the HTML page.
"""

from __future__ import annotations

import argparse
import sys


def _epilog() -> str:
    from aeroshell.studies import study

    return "built-in studies: " + ", ".join(study.names())


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "study", help="run a design-space study (resumable; joblib or dask.distributed)",
        description=__doc__, epilog=_epilog(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("study", metavar="STUDY", help="built-in study name or a study .toml file")
    p.add_argument("-o", "--output", dest="output_dir", default=None, metavar="DIR",
                   help="study folder (default runs/NAME); resumed when it exists")
    p.add_argument("--out", dest="output_dir", default=argparse.SUPPRESS,
                   help=argparse.SUPPRESS)  # the old spelling, kept for scripts
    p.add_argument("--workers", default="2", help="worker processes (default 2)")
    p.add_argument("--executor", default=None,
                   help="serial | joblib | dask (default joblib; dask with --scheduler)")
    p.add_argument("--scheduler", default=None,
                   help="address of a running dask.distributed scheduler, tcp://HOST:8786")
    p.add_argument("--quick", action="store_true",
                   help="the study's [quick] settings (tiny GA, fewer levels), as NAME-quick")
    p.add_argument("--reading", default=None, metavar="NAME",
                   help="one of the study's [readings] (e.g. paper-implied: the IAD mass "
                        "calibrated to the paper's text), as NAME-READING; default none: "
                        "aeroshell's own choices")
    p.add_argument("--retry-failed", action="store_true", help="re-run the failed cases")
    p.add_argument("--restart", action="store_true",
                   help="discard the folder's results and start again (a changed definition)")
    p.add_argument("--allow-custom-evaluator", action="store_true",
                   help="allow evaluate = 'module:function' (imports and runs that code)")
    p.add_argument("--json", action="store_true", help="print the run summary as JSON")
    p.add_argument("--check", action="store_true",
                   help="check the study file, its limits and the case files it reads, then "
                        "exit: nothing run, nothing written")
    p.set_defaults(run=run)


#: ``--scheduler``: ``PROTOCOL://ADDRESS`` (dask.distributed's form, e.g. tcp://HOST:8786).
_ADDRESS = r"[a-z][a-z0-9+.-]*://[^\s\x00]+"


def _scheduler(text: str | None) -> str | None:
    import re

    if text is None:
        return None
    if not re.fullmatch(_ADDRESS, str(text)):
        raise ValueError(f"--scheduler must be an address like tcp://HOST:8786, got {text!r}")
    return str(text)


def run(args) -> int:
    from pathlib import Path

    from aeroshell.checks import validate
    from aeroshell.commands import _args
    from aeroshell.commands._outputs import plan_outputs

    # every option is checked, and the study folder planned, before anything starts
    name = _args.path_text(args.study, "STUDY")
    workers = validate.integer("--workers", args.workers, 1, 256)
    scheduler = _scheduler(args.scheduler)
    # a built-in name is not a path, even where a folder of that name exists (the default
    # output folder of an earlier run, say): only a .toml file is an input
    inputs = [name] if name.lower().endswith(".toml") else []
    plan_outputs(args, inputs=inputs)  # --output: a folder (or one that can be made)

    from aeroshell.sizing import executors
    from aeroshell.studies import evaluators, study
    from aeroshell.studies import run as srun

    kind = (args.executor if args.executor is not None
            else "dask" if scheduler is not None else "joblib")
    validate.choice("--executor", kind, executors.names())
    if scheduler is not None and kind != "dask":
        raise ValueError(f"--scheduler needs --executor dask, not {kind!r}")
    s = study.load(name, quick=args.quick, reading=args.reading)
    if s.evaluate not in evaluators.EVALUATORS and not args.allow_custom_evaluator:
        raise ValueError(f"study {name!r}: evaluate {s.evaluate!r} is a custom evaluator (it "
                         f"imports and runs that Python code): give --allow-custom-evaluator "
                         f"to run it")
    if args.restart and args.retry_failed:
        raise ValueError("--restart and --retry-failed exclude each other (a restart runs "
                         "every case)")
    # before anything is expanded, imported or stored
    study.check_limits(s, where=f"study {name!r}")
    study.check_case_ids(s, where=f"study {name!r}:")
    # the case files its cases read are checked whole, and with the files they name are inputs
    from aeroshell import case_schema

    inputs += case_schema.check_study_cases(s, f"study {name!r}:")
    folder = Path(args.output_dir) if args.output_dir is not None else Path("runs") / s.name
    plan_outputs(folders={"--output": folder}, inputs=inputs)
    if args.check:
        print(f"study {name!r}: valid ({s.name}, evaluate {s.evaluate!r})")
        return 0
    folder.parent.mkdir(parents=True, exist_ok=True)  # the store makes the folder itself
    opts = {"scheduler": scheduler} if kind == "dask" else {}
    scratch = None
    if kind == "dask" and scheduler is None:  # the local cluster's scratch: ours, removed
        import tempfile

        from aeroshell.commands import _interrupt

        scratch = tempfile.mkdtemp(prefix="aeroshell-dask-")
        _interrupt.remember([scratch])
        opts["local_directory"] = scratch
    from aeroshell.commands import _interrupt

    ex = executors.get(kind, workers, **opts)
    ending = False
    try:
        if scheduler is not None:
            ex.connect()  # an unreachable scheduler is one line before any case or file
        summary = srun.run(s, folder, ex, retry_failed=args.retry_failed,
                           progress=not args.json and sys.stderr.isatty(),
                           restart=args.restart)
    except KeyboardInterrupt:
        # the console ends now (aeroshell.cli): its workers are killed first, and the cluster
        # is not closed around them (a Dask worker that outlives its scheduler by a moment
        # logs a lost heartbeat with a traceback)
        ending = _interrupt.ends_process()
        if ending:
            _interrupt.kill_workers()
        raise
    finally:
        if not ending:
            ex.close()
        if scratch is not None:
            import shutil

            shutil.rmtree(scratch, ignore_errors=True)
            _interrupt.forget([scratch])
    if args.json:
        _args.print_json(summary.as_dict())
    else:
        print(f"study {s.name}: {summary.n_cases} cases, {summary.skipped} already done, "
              f"{summary.computed} computed ({summary.failed} failed) -> {summary.store}"
              + (f" (workers started and warmed in {summary.startup_seconds:.1f} s)"
                 if summary.startup_seconds > 0 else ""))
        for line in _headlines(folder):
            print(line)
    return 0


def _headlines(folder) -> list[str]:
    """The study's headline results from its store (aeroshell.studies.headlines.run_summary), then
    how to get the rest."""
    from aeroshell.studies import headlines
    from aeroshell.studies.store import Store

    store = Store(folder, None, read_only=True)
    try:
        frame = store.frame()
    finally:
        store.close()
    return [*headlines.run_summary(frame),
            f"plots and the full tables: aeroshell report {folder}"]
