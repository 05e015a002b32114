"""``aeroshell report DIR``: a study folder's results as CSV, one PNG per result against the
first numeric factor, and a self-contained ``report.html`` with the paper's numbers beside
aeroshell's where it has them (see :mod:`aeroshell.studies.report`)."""

from __future__ import annotations


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "report", help="plots, CSV and an HTML page of a study folder",
        description=__doc__,
    )
    p.add_argument("folder", metavar="DIR", help="a study folder written by aeroshell study")
    p.add_argument("--json", action="store_true", help="print what was written as JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    from aeroshell.commands import _args

    # DIR is checked before anything is read or written
    folder = Path(_args.path_text(args.folder, "DIR"))
    try:
        is_dir = folder.is_dir()
    except OSError as exc:
        raise ValueError(f"DIR {str(folder)!r}: {exc.strerror}") from None
    if not is_dir:
        raise ValueError(f"DIR {str(folder)!r} is not a folder (give a study folder written "
                         "by aeroshell study)")
    from aeroshell.commands._outputs import _check_folder_writable, plan_outputs

    # the folder is written into: writable, space left (one line before anything is read)
    _check_folder_writable("DIR", folder, folder)
    from aeroshell.studies import report
    from aeroshell.studies.store import FILENAME

    # everything is read and rendered first (a damaged store is one StoreError line naming
    # the file), then every file is written to a temporary and all are renamed together:
    # a full disk or a permission leaves every file of an earlier report as it was
    rep = report.build_report(folder)
    outputs = plan_outputs(None, inputs=[folder / FILENAME],
                           files={name: folder / name for name in rep.files})
    with outputs.commit():
        for name, data in rep.files.items():
            outputs.write_bytes(name, data)
    out = rep.summary()
    if args.json:
        _args.print_json({k: (str(v) if not isinstance(v, (list, int)) else
                              [str(x) for x in v] if isinstance(v, list) else v)
                          for k, v in out.items()})
    else:
        print(f"report: {out['html']} ({out['n_ok']} ok, {out['n_failed']} failed; "
              f"{len(out['plots'])} plots)")
    return 0
