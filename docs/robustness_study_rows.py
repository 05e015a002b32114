"""Re-run the study rows of the second robustness review (issue 18: #2, #5, #6, #7, #9, #12,
#13, #14, #15) and print them as a Markdown table.

Run from the checkout: ``python docs/robustness_study_rows.py [FULL_FS] [READ_ONLY_FS]``; the
two optional folders are empty mount points that the script mounts as tmpfs (root: a 128 kB
one, filled by the study, and one remounted read-only after a study is stored in it). Each
row runs in a fresh temporary folder with a tiny custom evaluator (``rows_eval.py``, cheap)
or the ``packaging``/``size`` evaluators refused before any work; the table shows the exit
status and the last line on stderr (or stdout), and whether a traceback was printed.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

EVAL = '''
import time

def echo(case):
    time.sleep(float(case.settings.get("sleep", 0.0)))
    return {"diameter": case.settings.get("diameter", 0.0), "k": case.settings["k"]}

def keys(case):
    return {"../../escaped": 1.0, "/tmp/aeroshell_rows_abs": 2.0, "n\\x00ul": 3.0,
            "\\u00fc/..": 4.0, "y": float(case.settings["k"])}

def blob(case):
    return {"x": "y" * 100000}
'''


def sh(cmd: str, cwd: Path) -> tuple[int, str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(cwd), str(ROOT)]))
    proc = subprocess.Popen(cmd, shell=True, cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=300)
    except subprocess.TimeoutExpired:  # a row that starts the work: stop it and say so
        os.killpg(proc.pid, 9)
        proc.communicate()
        return -9, "(ran for 300 s: NOT refused)"
    p = subprocess.CompletedProcess(cmd, proc.returncode, out, err)
    lines = [x for x in p.stderr.strip().splitlines() if x.startswith("aeroshell:")]
    out = p.stdout.strip().splitlines()
    # a study's own summary line ("study NAME: N cases ..."), not its headline lines after it
    lines = lines or [x for x in out if x.startswith("study ")][:1] or out or [""]
    tb = " (TRACEBACK)" if "Traceback" in p.stderr else ""
    return p.returncode, lines[-1].strip() + tb


def study(d: Path, name="echo", evaluate="rows_eval:echo", fixed="diameter = 4.5\n",
          extra="[factors]\nk = [1, 2]\n", file="s.toml") -> str:
    (d / file).write_text(f'name = "{name}"\nevaluate = "{evaluate}"\n[fixed]\n{fixed}{extra}')
    return file


def main() -> None:
    full = Path(sys.argv[1]) if len(sys.argv) > 1 else None
    ro = Path(sys.argv[2]) if len(sys.argv) > 2 else None
    a = f"{sys.executable} -m aeroshell.cli"
    s = "--executor serial --allow-custom-evaluator"
    rows: list[tuple[str, str, int, str]] = []

    def fresh() -> Path:
        d = Path(tempfile.mkdtemp(prefix="aeroshell-study-rows-"))
        (d / "rows_eval.py").write_text(EVAL)
        return d

    def row(label: str, shown: str, cmd: str, d: Path) -> None:
        rc, text = sh(cmd, d)
        rows.append((label, shown, rc, text))

    # 2: a rerun with an edited [fixed]
    d = fresh()
    f = study(d)
    sh(f"{a} study {f} -o run {s}", d)
    study(d, fixed="diameter = 9\n")
    row("2 definition", "`A study s.toml -o run` after `diameter = 4.5` -> `9` in [fixed]",
        f"{a} study {f} -o run {s}", d)
    row("2 definition", "the same with `--restart`", f"{a} study {f} -o run {s} --restart", d)
    old = d / "run" / "results.sqlite"
    import sqlite3

    db = sqlite3.connect(old)
    db.execute("DELETE FROM study WHERE key = 'digest'")  # a store from before digests
    db.commit()
    db.close()
    row("2 definition", "a store written before digests, same definition",
        f"{a} study {f} -o run {s} 2>&1 | head -1 >&2", d)
    # 15: colliding ids
    d = fresh()
    f = study(d, fixed="", extra='[factors]\ncase = ["x"]\nk = [1]\n'
                                 '[[cases]]\nlabel = "x,k=1"\nk = 2\n')
    row("15 case ids", "a factor `case = [\"x\"]`, `k = [1]` beside `[[cases]] label = "
        "\"x,k=1\"`", f"{a} study {f} -o run {s}", d)
    f = study(d, fixed="", extra='[factors]\na = ["1,b=2", "1"]\nb = ["2,b=2", "2"]\nk = [1]\n')
    row("15 case ids", 'levels `a = ["1,b=2", "1"]`, `b = ["2,b=2", "2"]`',
        f"{a} study {f} -o run {s}", d)
    # 6: names
    for name in ("/abs/path", "../../x", "a\\u0000b", "\\u00fcber"):
        d = fresh()
        f = study(d, name=name)
        row("6 name", f"`name = \"{name}\"`, no `-o`", f"{a} study {f} {s}", d)
    # 7: result keys as paths
    d = fresh()
    f = study(d, fixed="", evaluate="rows_eval:keys")
    sh(f"{a} study {f} -o a/b/run {s}", d)
    rc, text = sh(f"{a} report a/b/run", d)
    outside = sorted(str(p.relative_to(d)) for p in d.rglob("*.png")
                     if p.parent != d / "a" / "b" / "run")
    pngs = sorted(p.name for p in (d / "a" / "b" / "run").glob("*.png"))
    rows.append(("7 report keys", "`A report a/b/run`, keys `../../escaped`, "
                 "`/tmp/aeroshell_rows_abs`, `n\\x00ul`, `ü/..`", rc,
                 f"{text}; PNGs: {', '.join(pngs)}; outside the folder: "
                 f"{', '.join(outside) or 'none'}"
                 f"{'' if not Path('/tmp/aeroshell_rows_abs.png').exists() else ' (ABS!)'}"))
    # 9: custom evaluators
    d = fresh()
    f = study(d, fixed="", evaluate="this:x")
    row("9 custom", "`evaluate = \"this:x\"` without the flag",
        f"{a} study {f} -o run --executor serial", d)
    (d / "s.toml").write_text('name = "s"\nevaluate = "this:x"\nseed = -1\n')
    rc, text = sh(f"{a} study s.toml -o run {s}", d)
    zen = subprocess.run(f"{a} study s.toml -o run {s}", shell=True, cwd=d,
                         capture_output=True, text=True).stdout
    rows.append(("9 custom", "`this:x` with `--allow-custom-evaluator`, `seed = -1`", rc,
                 f"{text}; the Zen printed: {'yes' if 'Beautiful' in zen else 'no'}"))
    # 5: settings
    d = fresh()
    for body, shown in (('evaluate = "size"\n[fixed]\npopulaton = 6\n', "`populaton = 6`"),
                        ('evaluate = "packaging"\n[fixed]\nmodle = "x"\n', "`modle` (packaging)"),
                        ('evaluate = "size"\n[factors]\nentry_mass = [20]\n',
                         "factor `entry_mass`"),
                        ('evaluate = "size"\n[[cases]]\nlabel = "a"\ndecelerater = "srp"\n',
                         "`[[cases]]` key `decelerater`"),
                        ('evaluate = "size"\n[fixed]\npopulation = 2.5\n', "`population = 2.5`"),
                        ('evaluate = "size"\nfactors = [1]\n', "`factors = [1]`")):
        (d / "s.toml").write_text('name = "s"\n' + body)
        row("5 settings", shown, f"{a} study s.toml -o run --executor serial", d)
    # 14: work limits
    d = fresh()
    f = study(d, fixed="", extra=f"[factors]\na = {list(range(1000))}\nk = {list(range(1000))}\n")
    t0 = time.perf_counter()
    rc, text = sh(f"{a} study {f} -o run {s}", d)
    rows.append(("14 work", "10⁶ cases (1000 × 1000 levels)", rc,
                 f"{text}; {time.perf_counter() - t0:.1f} s, run/ "
                 f"{'exists' if (d / 'run').exists() else 'not created'}"))
    (d / "g.toml").write_text('name = "g"\nevaluate = "size"\n[fixed]\npopulation = 1000\n'
                              'generations = 1000\n[factors]\nentry_mass_t = [20, 40, 60]\n')
    row("14 work", "`size`, GA 1000 × 1000, 3 cases", f"{a} study g.toml -o run", d)
    # 12: two studies on one folder
    d = fresh()
    f = study(d, fixed="sleep = 1.0\n", extra="[factors]\nk = [1, 2, 3, 4]\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(d), str(ROOT)]))
    first = subprocess.Popen(f"{a} study {f} -o run {s} --json", shell=True, cwd=d, env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not (d / "run" / "results.sqlite.lock").exists() and first.poll() is None:
        time.sleep(0.05)
    row("12 lock", "a second `A study s.toml -o run` while the first runs",
        f"{a} study {f} -o run {s}", d)
    _, err = first.communicate()
    left = sorted(p.name for p in (d / "run").iterdir())
    rows.append(("12 lock", "the first, when it ends", first.returncode,
                 f"{'traceback' if 'Traceback' in err else 'no traceback'}; "
                 f"run/ holds {', '.join(left)}"))
    # 13: damaged stores
    for how in ("zeroed", "truncated", "junk"):
        d = fresh()
        f = study(d, extra=f"[factors]\nk = {list(range(300))}\n")
        sh(f"{a} study {f} -o run {s}", d)
        p = d / "run" / "results.sqlite"
        data = p.read_bytes()
        p.write_bytes({"zeroed": b"\0" * len(data), "truncated": data[: len(data) // 3],
                       "junk": b"junk" * 1000}[how])
        row("13 store", f"{how} store: `A study s.toml -o run`", f"{a} study {f} -o run {s}", d)
        row("13 store", f"{how} store: `A report run`", f"{a} report run", d)
    if ro is not None:
        d = fresh()
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(ro)], check=True)
        try:
            f = study(d)
            sh(f"{a} study {f} -o {ro}/run {s}", d)
            subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True)
            study(d, extra="[factors]\nk = [1, 2, 3]\n")
            row("13 store", "read-only file system: `A study s.toml -o RO/run` (a case more)",
                f"{a} study {f} -o {ro}/run {s}", d)
            row("13 store", "read-only file system: `A report RO/run`", f"{a} report {ro}/run", d)
        finally:
            subprocess.run(["umount", "-l", str(ro)])
    if full is not None:
        d = fresh()
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=128k", "tmpfs", str(full)],
                       check=True)
        try:
            f = study(d, fixed="", evaluate="rows_eval:blob",
                      extra="[factors]\nk = [1, 2, 3, 4, 5, 6]\n")
            row("13 store", "full file system (128 kB): `A study s.toml -o FULL/run`",
                f"{a} study {f} -o {full}/run {s}", d)
            left = sorted(p.name for p in (full / "run").iterdir())
            rows.append(("13 store", "left in FULL/run", 0, ", ".join(left)))
            row("13 store", "full file system: `A report FULL/run`", f"{a} report {full}/run", d)
        finally:
            subprocess.run(["umount", "-l", str(full)])
    d = fresh()
    f = study(d)
    sh(f"{a} study {f} -o run {s}", d)
    rows.append(("13 store", "a finished study's folder", 0,
                 ", ".join(sorted(p.name for p in (d / "run").iterdir()))))

    print("| row | what (A = aeroshell) | exit | prints |")
    print("|---|---|---|---|")
    for label, shown, rc, text in rows:
        text = text.replace("|", "\\|").replace(str(Path(tempfile.gettempdir())), "/tmp")
        print(f"| {label} | {shown} | {rc} | {text} |")


if __name__ == "__main__":
    main()
