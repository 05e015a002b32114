"""Rebuild docs/studies_results/ and every study number quoted in README.md and docs/ from
the shipped code.

    python docs/regenerate_studies.py [--workers 2] [--runs DIR] [--only STUDY ...]
                                      [--case CASE_ID ...] [--fresh] [--docs-only] [--check]
                                      [--quick --results DIR [--docs-root DIR]]

For each study of :data:`STUDIES` (skipped with a warning while its file
``studies/builtin/NAME.toml`` does not exist yet) it runs, or resumes, the study into
``RUNS/NAME`` (the study's resumable store: a rerun computes only the missing cases), writes
its report (``aeroshell report``), copies ``results.csv`` to ``docs/studies_results/NAME.csv``
and its figures beside it, and records the commit, the machine and the run times in
``docs/studies_results/manifest.json``. Then it rewrites every generated block of
:data:`MARKDOWN`, the text between ``<!-- BEGIN generated:NAME -->`` and
``<!-- END generated:NAME -->``, from the CSVs (:data:`BLOCKS`; the tables are
:mod:`aeroshell.studies.tables` and :mod:`aeroshell.studies.headlines`).

- ``--fresh``: delete each study's store first, so every case comes from this code (the
  published results must; a resumed run warns and the manifest counts the resumed cases).
- ``--docs-only``: no running; the blocks from the CSVs already in docs/studies_results/.
- ``--check``: like ``--docs-only`` but writes nothing; exit 1 and name the blocks that
  differ from what the CSVs give (tests/unit/test_generated_docs.py runs it).
- ``--case``: run only these case ids of the one ``--only`` study (the CI subset).
- ``--quick``: the studies' ``[quick]`` variants (a pipeline test), into ``--results``,
  which must then not be docs/studies_results/; markdown only under ``--docs-root``.

What each run cost is in the manifest and in docs/studies.md ("Cost").
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

RESULTS = ROOT / "docs" / "studies_results"
MANIFEST = "manifest.json"

#: The studies, in run order: name, and the prefix of its figures in docs/studies_results/
#: (so two studies' Figure 8 do not overwrite each other).
STUDIES = [
    {"name": "paper-trades", "figure_prefix": ""},
    {"name": "ellipsled-scaling", "figure_prefix": "ellipsled-scaling_"},
    {"name": "sensitivity", "figure_prefix": "sensitivity_"},
    {"name": "fpa-dispersion", "figure_prefix": "fpa-dispersion_"},
    # IV.E with Apollo entry guidance instead of re-optimised bank angles (beyond the paper)
    {"name": "fpa-guided", "figure_prefix": "fpa-guided_"},
    {"name": "monte-carlo", "figure_prefix": ""},
    # packaging: numbers only (the statements' Table 2 and IV.C rows), no figures
    {"name": "table2-packaging", "figure_prefix": None},
    {"name": "ellipsled-scaling-packaging", "figure_prefix": None},
    # the same studies under the paper-implied reading (aeroshell study NAME --reading
    # paper-implied: the IAD mass calibrated to the paper's own text; docs/sizing.md)
    # and landing at 0 km MOLA rather than at the Pathfinder site of the paper's atmosphere
    *({"name": f"{n}-{r}", "study": n, "reading": r, "figure_prefix": f"{n}-{r}_"}
      for r in ("paper-implied", "site-0km-mola")
      for n in ("paper-trades", "ellipsled-scaling", "sensitivity", "fpa-dispersion",
                "fpa-guided")),
]

#: The files whose generated blocks are rewritten (relative to the docs root).
MARKDOWN = ("README.md", "docs/studies.md", "docs/sizing.md")

#: The studies the paper's headline table reads (each headline from the one holding its cases).
HEADLINE_STUDIES = ("paper-trades", "ellipsled-scaling", "sensitivity", "fpa-dispersion")

_BLOCK = re.compile(r"<!-- BEGIN generated:(?P<name>[a-z0-9_-]+) -->(?P<body>.*?)"
                    r"<!-- END generated:(?P=name) -->", re.S)
_OPEN = re.compile(r"<!-- (BEGIN|END) generated:([a-z0-9_-]+) -->")


class Context:
    """What the blocks are made from: the CSVs of docs/studies_results/ and the manifest."""

    def __init__(self, results: Path) -> None:
        self.results = Path(results)
        self._frames: dict = {}
        p = self.results / MANIFEST
        self.manifest = json.loads(p.read_text()) if p.is_file() else {"studies": {}}

    def frame(self, name: str):
        """The results frame of a study (None when its CSV does not exist)."""
        if name not in self._frames:
            import pandas as pd

            p = self.results / f"{name}.csv"
            self._frames[name] = pd.read_csv(p) if p.is_file() else None
        return self._frames[name]

    def frames(self, names):
        import pandas as pd

        got = [f for f in (self.frame(n) for n in names) if f is not None]
        return pd.concat(got, ignore_index=True) if got else None


# ---------------------------------------------------------------------------- the blocks

def _headline_rows(ctx: Context, trades: str = "paper-trades", others=HEADLINE_STUDIES[1:]):
    from aeroshell.studies import headlines

    f = ctx.frames((trades, *others))
    if f is None or ctx.frame(trades) is None:
        return None
    rows = headlines.table(f)
    if trades != "paper-trades":  # only the headlines its own cases give
        rows = [r for r in rows if r["study"] == "paper-trades"]
    return rows


def _headlines(trades: str, others=HEADLINE_STUDIES[1:]):
    def render(ctx):
        from aeroshell.studies import tables

        rows = _headline_rows(ctx, trades, others)
        return tables.missing(trades) if rows is None else tables.headlines(rows)
    return render


def _table(study: str, builder: str):
    def render(ctx):
        from aeroshell.studies import tables

        f = ctx.frame(study)
        return tables.missing(study) if f is None else getattr(tables, builder)(f)
    return render


def _readme_trades(ctx: Context, trades: str = "paper-trades") -> str:
    rows = _headline_rows(ctx, trades, others=() if trades != "paper-trades"
                          else HEADLINE_STUDIES[1:])
    if rows is None:
        return "not generated yet"
    r = {row["key"]: row for row in rows}

    def v(key, fmt):
        return "—" if r[key]["aeroshell"] is None else format(r[key]["aeroshell"], fmt)
    return (f"{v('blunt_100t', '.1f')} t ({r['blunt_100t']['detail']}); "
            f"{v('shape_penalty', '.3f')}, {v('direct_blunt', '.3f')}, "
            f"{v('srp_penalty', '.3f')}")


def _run_cost(study: str, short: bool = False):
    def render(ctx):
        m = ctx.manifest.get("studies", {}).get(study)
        f = ctx.frame(study)
        n = "—" if f is None else str(len(f))
        if m is None:
            return (f"{n} cases, run time not recorded" if short else
                    f"`{study}`: no run recorded in docs/studies_results/manifest.json")
        if short:
            return (f"{m['n_cases']} cases, {m['wall_seconds'] / 60:.1f} min on "
                    f"{m['workers']} workers")
        return (f"`{study}`: {m['n_cases']} cases, {m['wall_seconds']:.0f} s wall on "
                f"{m['workers']} workers ({m['computed']} computed, {m['skipped']} resumed)")
    return render


def _cost(ctx: Context) -> str:
    lines = ["| study | cases | wall time | workers | case time: total, median, range | "
             "commit | machine |", "|---|---|---|---|---|---|---|"]
    machine = ctx.manifest.get("machine", {})
    for s in STUDIES:
        f, m = ctx.frame(s["name"]), ctx.manifest.get("studies", {}).get(s["name"])
        if f is None:
            continue
        sec = [float(x) for x in f["seconds"]]
        case = (f"{sum(sec):.0f} s, {statistics.median(sec):.1f} s, "
                f"{min(sec):.1f}–{max(sec):.1f} s")
        if m is None:
            lines.append(f"| `{s['name']}` | {len(f)} | not recorded | — | {case} | — | — |")
        else:
            lines.append(f"| `{s['name']}` | {m['n_cases']} | {m['wall_seconds']:.0f} s | "
                         f"{m['workers']} | {case} | `{m['commit'][:10]}` | "
                         f"{machine.get('cpu', '—')}, {machine.get('cores', '—')} cores |")
    return ("Case time is the sum of the cases' own seconds (from the CSV); wall time, commit "
            "and machine come from docs/studies_results/manifest.json (a resumed run records "
            "only its own wall time).\n\n" + "\n".join(lines))


#: The studies each reading's column of the paper's statements reads (packaging does not
#: depend on the IAD mass: both readings share it).
_PACKAGING = ("table2-packaging", "ellipsled-scaling-packaging")
_READ = ("paper-trades", "ellipsled-scaling", "sensitivity", "fpa-dispersion")


def _statement_rows(ctx: Context):
    from aeroshell.studies import paper_statements as ps

    def frames(suffix):
        got = {n: ctx.frame(f"{n}{suffix}") for n in _READ}
        got.update({n: ctx.frame(n) for n in _PACKAGING})
        return {k: v for k, v in got.items() if v is not None}
    return ps.side_by_side({"aeroshell's choices": frames(""),
                            "paper-implied IAD mass": frames("-paper-implied"),
                            "site at 0 km MOLA": frames("-site-0km-mola")})


def _statements(ctx: Context) -> str:
    from aeroshell.studies import paper_statements as ps

    return ps.markdown(_statement_rows(ctx), ps.CAUSES)


def _statements_tally(ctx: Context) -> str:
    from aeroshell.studies import paper_statements as ps

    t = ps.tally(_statement_rows(ctx))
    return "; ".join(f"{name}: {v['agree']} agree, {v['differ']} differ, "
                     f"{v['unmeasured']} not measured" for name, v in t.items())


def _fpa_guided(suffix: str = ""):
    def render(ctx):
        from aeroshell.studies import tables

        f = ctx.frame(f"fpa-guided{suffix}")
        return (tables.missing(f"fpa-guided{suffix}") if f is None
                else tables.fpa_guided(f, ctx.frame(f"fpa-dispersion{suffix}")))
    return render


#: Block name -> renderer(ctx) -> markdown.
BLOCKS = {
    "paper-statements": _statements,
    "paper-statements-tally": _statements_tally,
    "paper-trades-headlines": _headlines("paper-trades"),
    "paper-trades-best-payload": _table("paper-trades", "best_payload"),
    "paper-trades-by-decelerator": _table("paper-trades", "by_decelerator"),
    "paper-trades-decelerator-numbers": _table("paper-trades", "decelerator_numbers"),
    "paper-trades-heat-loads": _table("paper-trades", "heat_loads"),
    "paper-trades-paper-implied-headlines": _headlines("paper-trades-paper-implied", others=()),
    "paper-trades-paper-implied-best-payload": _table("paper-trades-paper-implied",
                                                      "best_payload"),
    "paper-trades-paper-implied-by-decelerator": _table("paper-trades-paper-implied",
                                                        "by_decelerator"),
    "paper-trades-paper-implied-decelerator-numbers": _table("paper-trades-paper-implied",
                                                             "decelerator_numbers"),
    "paper-trades-paper-implied-heat-loads": _table("paper-trades-paper-implied", "heat_loads"),
    "ellipsled-scaling-table": _table("ellipsled-scaling", "scaling"),
    "sensitivity-fig16": _table("sensitivity", "sensitivity"),
    "sensitivity-k-unity": _table("sensitivity", "k_unity"),
    "fpa-dispersion-table": _table("fpa-dispersion", "fpa"),
    "fpa-guided-table": _fpa_guided(),
    "fpa-guided-paper-implied-table": _fpa_guided("-paper-implied"),
    "fpa-guided-site-0km-mola-table": _fpa_guided("-site-0km-mola"),
    "monte-carlo-percentiles": _table("monte-carlo", "monte_carlo"),
    "studies-cost": _cost,
    "readme-paper-trades": _readme_trades,
    "readme-paper-trades-paper-implied": lambda ctx: _readme_trades(ctx,
                                                                    "paper-trades-paper-implied"),
    "readme-paper-trades-cost": _run_cost("paper-trades", short=True),
}


def rewrite(text: str, ctx: Context, where: str = "") -> tuple[str, list[str]]:
    """``text`` with every generated block rendered again; also the names of the blocks.

    A block whose BEGIN marker is followed by a newline is a block of lines (its body starts
    and ends with a newline); otherwise it is inline (a table cell). Raises ``ValueError`` for
    an unknown block name or an unmatched marker.
    """
    names = []

    def sub(m):
        name = m["name"]
        if name not in BLOCKS:
            raise ValueError(f"{where}: unknown generated block {name!r}; known: "
                             f"{', '.join(BLOCKS)}")
        names.append(name)
        body = BLOCKS[name](ctx).strip()
        return (f"<!-- BEGIN generated:{name} -->" + (f"\n{body}\n" if m["body"].startswith("\n")
                                                      else body) + f"<!-- END generated:{name} -->")

    out = _BLOCK.sub(sub, text)
    left = _OPEN.findall(_BLOCK.sub("", text))
    if left:
        raise ValueError(f"{where}: unmatched marker {left[0][0]} generated:{left[0][1]}")
    return out, names


def rewrite_docs(ctx: Context, root: Path, check: bool = False) -> list[str]:
    """Rewrite (or with ``check``, compare) the generated blocks of :data:`MARKDOWN` under
    ``root``; returns the files that changed (or would)."""
    changed, seen = [], set()
    for rel in MARKDOWN:
        p = Path(root) / rel
        if not p.is_file():
            continue
        old = p.read_text(encoding="utf-8")
        new, names = rewrite(old, ctx, rel)
        seen.update(names)
        if new != old:
            changed.append(rel)
            if not check:
                p.write_text(new, encoding="utf-8")
    unused = sorted(set(BLOCKS) - seen)
    if unused:
        warnings.warn(f"generated blocks in no document: {', '.join(unused)}", stacklevel=2)
    return changed


# ------------------------------------------------------------------------------ running

def machine() -> dict:
    """CPU model with its family and model (docs/_blocks.cpu), core count, OS, Python and the
    arithmetic the studies ran with (:func:`aeroshell.checks.arithmetic.describe`)."""
    sys.path.insert(0, str(ROOT / "docs"))
    from _blocks import cpu
    from aeroshell.checks import arithmetic

    return {"cpu": cpu(), "cores": os.cpu_count(), "system": platform.platform(),
            "python": platform.python_version(), "arithmetic": arithmetic.describe()}


def commit() -> dict:
    """The checked-out commit and whether the source tree differs from it (results excluded)."""
    def git(*a):
        return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True,
                              check=False).stdout.strip()
    dirty = [ln for ln in git("status", "--porcelain").splitlines()
             if "docs/studies_results/" not in ln and not ln.endswith(".md")]
    return {"commit": git("rev-parse", "HEAD") or "unknown", "source_modified": bool(dirty)}


def run_study(name: str, quick: bool, runs: Path, results: Path, workers: int,
              prefix: str | None, cases=None, fresh: bool = False, base: str | None = None,
              reading: str | None = None) -> dict | None:
    """Run (or resume) one study (``base`` under ``reading``, or ``name`` itself), write its
    report, copy its CSV and figures into ``results`` as ``name``; the manifest entry, or
    None when the study file does not exist."""
    from aeroshell.sizing import executors
    from aeroshell.studies import report, study
    from aeroshell.studies import run as srun

    base = base or name
    if base not in study.names():
        warnings.warn(f"study {base!r} does not exist yet (no studies/builtin/{base}.toml): "
                      "skipped", stacklevel=2)
        return None
    s = study.load(base, quick=quick, reading=reading)
    folder = Path(runs) / s.name
    if fresh and folder.is_dir():
        shutil.rmtree(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    ex = executors.get("serial" if workers == 1 else "joblib", workers)
    t0 = time.perf_counter()
    try:
        summary = srun.run(s, folder, ex, progress=True, only=cases)
    finally:
        ex.close()
    wall = time.perf_counter() - t0
    if summary.skipped:
        warnings.warn(f"{s.name}: {summary.skipped} cases resumed from {folder}, computed by an "
                      "earlier run (perhaps of other code): --fresh recomputes them",
                      stacklevel=2)
    written = report.write_report(folder)
    results.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(written["csv"], results / f"{name}.csv")
    figures = []
    for p in written["plots"] if prefix is not None else ():
        dest = results / f"{prefix}{Path(p).name}"
        shutil.copyfile(p, dest)
        figures.append(dest.name)
    print(f"{s.name}: {summary.n_cases} cases ({summary.computed} computed, {summary.skipped} "
          f"resumed, {summary.failed} failed) in {wall:.0f} s -> {results / f'{name}.csv'}")
    return {**commit(), "study": s.name, "quick": quick, "subset": sorted(cases) if cases else None,
            "n_cases": summary.n_cases, "computed": summary.computed,
            "skipped": summary.skipped, "failed": summary.failed, "workers": workers,
            "wall_seconds": wall, "finished_utc": datetime.datetime.now(
                datetime.UTC).isoformat(timespec="seconds"), "figures": figures}


def render_figures(results: Path, only=None) -> list[str]:
    """Draw every study's figures again from its stored CSV (``results/NAME.csv``) with the
    shipped plotting code (what ``aeroshell report`` draws:
    :func:`aeroshell.studies.figures.all_figures` for a ``size`` study,
    :func:`aeroshell.studies.dispersions.png` for a ``dispersion`` one), into the files named by
    each study's figure prefix; the manifest's figure lists follow (a figure no study draws any more
    is removed). Returns the files written. For a change of the figures alone: the numbers do not
    change, so no study needs to run."""
    import pandas as pd
    from aeroshell.studies import dispersions, figures, study
    from aeroshell.studies.report import plot_filename

    manifest = json.loads((results / MANIFEST).read_text())
    written = []
    for s in STUDIES:
        name, prefix = s["name"], s["figure_prefix"]
        if prefix is None or (only and name not in only) or name not in manifest["studies"]:
            continue
        frame = pd.read_csv(results / f"{name}.csv")
        kind = study.load(s.get("study", name)).evaluate
        plots = (figures.all_figures(frame) if kind == "size" else
                 [("dispersion", dispersions.png(frame))] if kind == "dispersion" else [])
        taken: set[str] = set()
        names = [f"{prefix}{plot_filename(n, taken)}" for n, _ in plots]
        for fname, (_, png) in zip(names, plots, strict=True):
            (results / fname).write_bytes(png)
            written.append(fname)
        entry = manifest["studies"][name]
        if entry.get("figures") != names:  # the figures a study has follow the code
            entry["figures"] = names
        entry["figures_drawn_at"] = commit()["commit"]
    listed = {f for e in manifest["studies"].values() for f in e.get("figures", [])}
    for old in sorted(results.glob("*.png")):  # a figure no study draws any more
        if old.name not in listed:
            old.unlink()
    (results / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n")
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs",
                    help="the study folders (resumable stores; default runs/)")
    ap.add_argument("--only", nargs="+", metavar="STUDY", help="these studies only")
    ap.add_argument("--case", action="append", metavar="CASE_ID",
                    help="run only this case id of the one --only study (repeatable)")
    ap.add_argument("--fresh", action="store_true",
                    help="delete each study's store first (no resuming: every case from this "
                         "code; what the published results need)")
    ap.add_argument("--docs-only", action="store_true", help="no running: the blocks only")
    ap.add_argument("--figures", action="store_true",
                    help="no running: draw every study's figures again from its stored CSV "
                         "(after a change of the plotting code), then the blocks")
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 if a generated block is out of date")
    ap.add_argument("--quick", action="store_true", help="the studies' [quick] variants")
    ap.add_argument("--results", type=Path, default=RESULTS,
                    help="where the CSVs, figures and manifest go (default docs/studies_results)")
    ap.add_argument("--docs-root", type=Path, default=None,
                    help="the tree whose README.md and docs/*.md are rewritten (default: this "
                         "repository when --results is the default, else none)")
    a = ap.parse_args(argv)
    known = [s["name"] for s in STUDIES]
    for n in a.only or ():
        if n not in known:
            ap.error(f"--only: unknown study {n!r}; one of {', '.join(known)}")
    if a.case and (not a.only or len(a.only) != 1):
        ap.error("--case needs exactly one --only study")
    if a.workers < 1:
        ap.error("--workers must be >= 1")
    default_results = a.results.resolve() == RESULTS.resolve()
    if a.quick and default_results:
        ap.error("--quick must not write docs/studies_results: give --results DIR")
    docs_root = a.docs_root if a.docs_root is not None else (ROOT if default_results else None)

    if a.figures and not a.check:
        done = render_figures(a.results, a.only)
        print(f"drew {len(done)} figures again from the stored CSVs into {a.results}")
    if not (a.docs_only or a.check or a.figures):
        mpath = a.results / MANIFEST
        manifest = json.loads(mpath.read_text()) if mpath.is_file() else {"studies": {}}
        for s in STUDIES:
            if a.only and s["name"] not in a.only:
                continue
            entry = run_study(s["name"], a.quick, a.runs, a.results, a.workers,
                              s["figure_prefix"], set(a.case) if a.case else None, a.fresh,
                              base=s.get("study"), reading=s.get("reading"))
            if entry is None:
                continue
            manifest["studies"][s["name"]] = entry
            manifest["machine"] = machine()
            manifest["generated_by"] = "python docs/regenerate_studies.py " + " ".join(
                argv if argv is not None else sys.argv[1:])
            a.results.mkdir(parents=True, exist_ok=True)
            mpath.write_text(json.dumps(manifest, indent=2) + "\n")
    if docs_root is None:
        print("no --docs-root: markdown not rewritten")
        return 0
    changed = rewrite_docs(Context(a.results), docs_root, check=a.check)
    if a.check:
        if changed:
            print("generated blocks out of date in: " + ", ".join(changed)
                  + " (python docs/regenerate_studies.py --docs-only)")
            return 1
        print("generated blocks up to date")
        return 0
    print("rewrote " + (", ".join(changed) if changed else "nothing (already up to date)"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
