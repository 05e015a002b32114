"""What the command line says about itself: ``--version``; usage errors as one line without
a doubled ``aeroshell:`` prefix; every default in ``--help``; no Sphinx markup in any help
text; ``-o/--output`` for the main output of every command that writes one (the old
``--out`` spellings hidden but still read); numbers printed at their precision (no ``-0``,
no ``1e-18`` noise) and progress bars that end at their total."""

from __future__ import annotations

import argparse
import re
from importlib import metadata

import pytest

from aeroshell import _parser, cli


def _parsers():
    """``(name, parser)`` of the top-level parser and every sub-command, nested ones too."""
    out, todo = [], [("aeroshell", cli.build_parser())]
    while todo:
        name, p = todo.pop()
        out.append((name, p))
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                todo.extend((f"{name} {k}", sub) for k, sub in a.choices.items())
    return out


PARSERS = _parsers()


def _main(capsys, argv):
    rc = cli.main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def test_version_prints_the_installed_version(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    out = capsys.readouterr().out
    assert e.value.code == 0
    assert out == f"aeroshell {metadata.version('aeroshell')}\n"
    assert re.fullmatch(r"aeroshell \d+\.\d+\.\d+\S*\n", out)


@pytest.mark.parametrize("argv, start", [
    (["--bogus"], "aeroshell: error: unrecognized arguments: --bogus"),
    (["aero", "x", "--bogus"], "aeroshell: error: unrecognized arguments: --bogus"),
    (["aero", "x", "--alpha"], "aeroshell: error: aero: argument --alpha: expected one "),
    (["mesh", "sphere-cone", "--diameter", "x"],
     "aeroshell: error: mesh sphere-cone: argument --diameter: invalid float value"),
    (["nope"], "aeroshell: error: argument COMMAND: invalid choice: 'nope'"),
])
def test_usage_errors_are_one_line_with_one_prefix(capsys, argv, start):
    rc, out, err = _main(capsys, argv)
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(start) and err.count("aeroshell") == 1


def test_a_range_starting_with_minus_says_to_use_the_equals_form(capsys):
    rc, _, err = _main(capsys, ["aero", "x", "--alpha", "-30:60:1"])
    assert rc == 2 and "--alpha=VALUE" in err
    # a plain negative number is a value, not an option (argparse's own rule)
    args = cli.build_parser().parse_args(["areas", "x", "--alpha", "-19.3"])
    assert args.alpha == "-19.3"


def _shows_default(text: str, value) -> bool:
    t = re.escape(_parser.default_text(value))
    return re.search(rf"(\[|default:? |= ){t}(\]|\)|,|;|\s|$)", text) is not None


@pytest.mark.parametrize("name, parser", PARSERS, ids=[n for n, _ in PARSERS])
def test_every_default_is_shown(name, parser):
    fmt = parser._get_formatter()
    missing = []
    for a in parser._actions:
        d = a.default
        if (d is None or d is argparse.SUPPRESS or a.help == argparse.SUPPRESS
                or isinstance(d, bool) or a.nargs == 0 or d == []):
            continue
        text = " ".join(fmt._expand_help(a).split())
        if not _shows_default(text, d):
            missing.append(f"{'/'.join(a.option_strings) or a.dest} (default {d!r}): {text!r}")
    assert missing == [], f"{name} --help hides defaults: {missing}"


def test_the_defaults_the_issue_named_are_shown():
    helps = {n: " ".join(p.format_help().split()) for n, p in PARSERS}
    aero = helps["aeroshell aero"]
    for default in ("[modified- newtonian]", "[occlusion]", "[zero]", "[4]"):
        assert default in aero, default
    assert "[modified-newtonian]" in helps["aeroshell trim"]
    assert "[turbulent]" in helps["aeroshell heat"]


MARKUP = re.compile(r"``|:(mod|func|class|data|meth|attr|exc|ref):`")


@pytest.mark.parametrize("name, parser", PARSERS, ids=[n for n, _ in PARSERS])
def test_no_sphinx_markup_in_help(name, parser):
    text = parser.format_help() + parser.format_usage()
    assert not MARKUP.search(text), f"{name}: {MARKUP.search(text).group(0)!r} in its help"


def test_markup_removal_keeps_flag_tables_aligned():
    text = ("``--alpha``         angles\n"
            "``-o/--output``     the table; see :mod:`aeroshell.aero.flow`\n")
    out = _parser.plain_text(text)
    assert out == ("--alpha             angles\n"
                   "-o/--output         the table; see aeroshell.aero.flow\n")


@pytest.mark.parametrize("command", ["aero", "calibrate", "fly", "size", "study", "demo",
                                     "mesh sphere-cone", "mesh case"])
def test_the_main_output_is_dash_o_output(command):
    parser = dict(PARSERS)[f"aeroshell {command}"]
    opts = {s: a for a in parser._actions for s in a.option_strings}
    assert "-o" in opts and "--output" in opts and opts["-o"] is opts["--output"]


@pytest.mark.parametrize("command, old", [("study", "--out"), ("demo", "--out")])
def test_the_old_output_spelling_is_hidden_and_still_read(command, old):
    parser = cli.build_parser()
    argv = [command, *(["s.toml"] if command == "study" else []), old, "somewhere"]
    new = [command, *(["s.toml"] if command == "study" else []), "-o", "somewhere"]
    assert vars(parser.parse_args(argv))["output_dir"] == "somewhere"
    assert vars(parser.parse_args(new))["output_dir"] == "somewhere"
    sub = dict(PARSERS)[f"aeroshell {command}"]
    assert f"{old} " not in sub.format_help().replace("--output", "")


def test_negative_zero_and_noise_are_not_printed():
    pd = pytest.importorskip("pandas")
    from aeroshell.commands import _args

    f = pd.DataFrame({"alpha_deg": [-10.0, 0.0], "CA": [1.6038, 1.65],
                      "CY": [-1.9899e-18, -0.0], "Cm": [0.038069, -0.0]})
    text = _args.table_text(f, digits=6, shared=("CA", "CY", "Cm"))
    assert "e-" not in text and not re.search(r"-0(?![.\d])", text)
    assert "0.03807" in text and "1.6038" in text  # 6 digits of the largest coefficient
    assert _args.no_negative_zero("impact   -0.000 AGL -0.0005 1e-05") == \
        "impact    0.000 AGL -0.0005 1e-05"


def test_the_aero_progress_bar_ends_at_its_total(monkeypatch):
    """The bar counts a direction once for its occlusion rows and once for its kernel batch,
    on a convex mesh as on any other (it showed 1065 of 1001)."""
    pytest.importorskip("tqdm")
    import numpy as np
    import tqdm
    from aeroshell.aero import panel
    from aeroshell.geometry import shapes

    bars = []

    class Bar:
        def __init__(self, total, **kw):
            self.total, self.n = total, 0
            bars.append(self)

        def update(self, k=1):
            self.n += k

        def close(self):
            pass

    monkeypatch.setattr(tqdm, "tqdm", Bar)
    for mesh in (shapes.pathfinder_like(10.0).build(1.5), shapes.Ellipsled().build(2.0)):
        for shadow in ("occlusion", "backface"):
            panel.sweep(mesh, np.radians(np.arange(-30.0, 31.0, 0.5)), shadow=shadow,
                        progress=True)
    assert len(bars) == 4 and all(b.n == b.total for b in bars), [(b.n, b.total) for b in bars]


def test_a_cg_is_x_y_z_for_every_command(capsys):
    """view --cg and trim --cg take the same x,y,z (m); two numbers are refused by both."""
    from tests.cli_helpers import one_line_error

    for argv in (["view", "sphere_cone_10m", "--max-edge", "1.5", "--cg", "2,0.3",
                  "--html", "v.html"],
                 ["trim", "sphere_cone_10m", "--max-edge", "1.5", "--cg", "2,0.3"]):
        rc = cli.main(argv)
        one_line_error(rc, capsys.readouterr().err, "--cg", "x,y,z")
