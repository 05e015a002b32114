"""Case files held like options: one schema per case-file kind, every table, key, type and
physical range checked before any work, one line naming the file, the key path and the range."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from aeroshell.checks import schema
from aeroshell.sizing import case_schema as scs
from aeroshell.studies import settings_schema
from aeroshell.trajectory import flight_schema as fsch

from aeroshell import case_schema as acs

ROOT = Path(__file__).resolve().parents[2]
MSL = (ROOT / "aeroshell" / "cases" / "msl.toml").read_text()


def _case(tmp_path, text, name="c.toml"):
    f = tmp_path / name
    f.write_text(text)
    return str(f)


def _error(path) -> str:
    with pytest.raises(ValueError) as err:
        acs.check_case(path)
    msg = str(err.value)
    assert msg.startswith(f"case {path!r}") and "\n" not in msg, msg
    return msg


@pytest.mark.parametrize("old, new, words", [
    ("[optimisation]\n", "[optimization]\n", ["[optimization]: unknown table",
                                              "did you mean [optimisation]?"]),
    ("[sizing]\n", "[sizng]\n", ["[sizng]: unknown table", "did you mean [sizing]?"]),
    ("[flight.entry]\n", "[flight.entyr]\n", ["did you mean [flight.entry]?"]),
    ("speed = 6300.0", "sped = 6300.0", ["[flight.entry] sped: unknown key",
                                         "did you mean speed?"]),
    ("description = ", "descripton = ", ["descripton: unknown key",
                                         "did you mean description?"]),
    ("deploy_mach = 1.8", "deploy_mach = 1.8\njettison_mach = 1.0",
     ["[flight.decelerator] jettison_mach", "type = 'parachute' does not take it"]),
])
def test_unknown_tables_and_keys_are_refused_with_a_suggestion(tmp_path, old, new, words):
    assert old in MSL
    msg = _error(_case(tmp_path, MSL.replace(old, new, 1)))
    for w in words:
        assert w in msg, (w, msg)


@pytest.mark.parametrize("old, new, words", [
    ("altitude = 125.0e3", "altitude = 1e300",
     ["[flight.entry] altitude must be a number in (0, 1e+06] m, got 1e+300"]),
    ("altitude = 125.0e3", "altitude = [1]", ["[flight.entry] altitude must be a number"]),
    ("fpa_deg = -14.0  ", "fpa_deg = nan  ", ["[flight.entry] fpa_deg must be a number in "
                                              "(-90, 90) deg, got nan"]),
    ("ld = 0.21", "ld = [0.21]", ["[flight.aero] ld must be a number in [-10, 10]"]),
    ("diameter = 19.7", 'diameter = "4.5"', ["[flight.decelerator] diameter must be a number "
                                             "in [0.01, 1000] m, got '4.5'"]),
    ("diameter = 19.7", "diameter = 1e300", ["[flight.decelerator] diameter", "got 1e+300"]),
    ("dt = 0.5 ", "skip_altitude = 'abc'\ndt = 0.5 ", ["[flight] skip_altitude must be"]),
    ("dt = 0.5 ", "skip_altitude = inf\ndt = 0.5 ", ["[flight] skip_altitude", "got inf"]),
    ("dt = 0.5 ", "skip_altitude = true\ndt = 0.5 ", ["[flight] skip_altitude", "got True"]),
    ("n_engines = 1 ", "n_engines = inf ", ["[sizing] n_engines must be an integer in "
                                            "[1, 1000], got inf"]),
    ("n_engines = 1 ", "n_engines = 2.7 ", ["[sizing] n_engines", "got 2.7"]),
    ("crew = false", 'crew = "abc"', ["[sizing] crew must be true or false, got 'abc'"]),
    ("crew = false", "crew = nan", ["[sizing] crew must be true or false, got nan"]),
    ("crew = false", "crew = [true]", ["[sizing] crew must be true or false"]),
    ("crew = false", "crew = false\nconstraints = 5",
     ["[sizing] constraints must be an array of tables [[sizing.constraints]], got 5"]),
    ("seed = 1", "seed = 0.0", ["[optimisation] seed must be an integer in [0, 4294967295], "
                                "got 0.0"]),
    ('"bank.bank_deg" = [0.0, 180.0]', '"entry.fpa_deg" = [-200, 200]',
     ["[optimisation.variables] 'entry.fpa_deg' must be a list of 2 numbers, each in "
      "(-90, 90) deg, got [-200, 200]"]),
    ('"bank.bank_deg" = [0.0, 180.0]', '"bank.bank_deg" = [90.0, 10.0]',
     ["'bank.bank_deg': upper 10 must exceed lower 90"]),
    ("mass = 2616.0", "mass = true", ["[flight] mass must be a number", "got True"]),
    ("[flight.entry]", "[flight.entry]\nradius = 3.5e6", ["give altitude or radius, not both"]),
])
def test_wrong_types_and_ranges_are_one_line_with_the_valid_range(tmp_path, old, new, words):
    assert old in MSL, old
    msg = _error(_case(tmp_path, MSL.replace(old, new, 1)))
    for w in words:
        assert w in msg, (w, msg)


@pytest.mark.parametrize("text, words", [
    ("flight = 5\n", ["flight must be a table [flight], got 5"]),
    ("[flight]\nmass = 1000.0\nentry = 3\n", ["[flight] entry must be a table [flight.entry]"]),
    ("[flight]\nmass = 1000.0\nbank = [1, 2]\n", ["[flight] bank must be a table"]),
    ("[flight]\nmass = 1000.0\n[flight.aero]\nalpha_deg = [0]\n",
     ["[flight.aero] alpha_deg must be a number in [-90, 90] deg"]),
    ("[flight]\natmosphere = 'x.txt'\nmass = 1.0\n",
     ["[flight] atmosphere must be one of 'pathfinder', 'exponential' or a file name ending "
      "in .csv or a table"]),
    ("[flight]\nmass = 1.0\natmosphere = {scale_height = -1.0}\n",
     ["[flight.atmosphere] scale_height must be a number in (0, 1e+06] m"]),
    ("[flight]\natmosphere = 'pathfinder'\n", ["[flight] needs mass"]),
    ("x = " + "[" * 3000 + "]" * 3000 + "\n", ["is not valid TOML: nested too deeply"]),
    ("[vehicles.a]\ntype = 'Ellipsled'\nlength = 1e300\n",
     ["[vehicles.a] length must be a number in [0.001, 10000] m, got 1e+300"]),
    ("[vehicles.a]\ntype = 'Cube'\n", ["[vehicles.a] type must be one of 'SphereCone'"]),
    ("[vehicles.a]\ntype = 'IADVehicle'\nbody = {type = 'SphereCone', diametr = 4.0}\n",
     ["[vehicles.a.body] diametr: unknown key; did you mean diameter?"]),
])
def test_whole_file_shapes_are_one_line(tmp_path, text, words):
    msg = _error(_case(tmp_path, text))
    for w in words:
        assert w in msg, (w, msg)


def test_every_shipped_case_passes_and_names_its_inputs(tmp_path):
    for f in [*(ROOT / "aeroshell" / "cases").glob("*.toml"),
              *(ROOT / "studies" / "cases").glob("*.toml")]:
        assert acs.check_case(str(f)).inputs == [f]
    # the files a case names are inputs, relative to the case file's folder as the flight
    # reads them (the crew limit file: relative to the working folder, as sizing reads it)
    sub = tmp_path / "sub"
    sub.mkdir()
    text = (MSL.replace('atmosphere = "pathfinder"', 'atmosphere = "atm.csv"')
            .replace('model = "sutton-graves"', 'model = "database"\ndatabase = "h.parquet"')
            .replace("nose_radius = 1.125 ", "alpha_deg = -14.0 ")
            .replace("crew = false", 'crew = true\ncrew_limit_file = "crew.csv"'))
    path = _case(sub, text)
    assert acs.check_case(path).inputs == [Path(path), sub / "atm.csv", sub / "h.parquet",
                                           Path("crew.csv")]


def test_copied_names_match_the_modules_they_come_from():
    from aeroshell.aero import heating
    from aeroshell.sizing import mass_models, scale_factors
    from aeroshell.trajectory import flight_case

    assert set(fsch.PLANETS) == set(flight_case.PLANETS)
    assert fsch.REGIMES == heating.REGIMES and fsch.EDGE_MODELS == heating.EDGE_MODELS
    assert set(scs.K_SOURCES) == set(scale_factors.K_SOURCES)
    assert scs.IAD_MASS_MODELS == mass_models.IAD_MASS_MODELS
    assert set(fsch.SHAPE_PARAMS) == set(flight_case.SHAPES)
    from aeroshell import cases

    assert set(acs.VEHICLE_SHAPES) == set(cases.SHAPE_TYPES)


def test_every_flight_dataclass_field_has_a_schema_key():
    """A key the flight reads but the schema refuses would make a valid case unusable."""
    from aeroshell.trajectory import decelerators, descent, fly

    def keys(t):
        return set(t.keys) | {k for v in t.variants.values() for k in v.keys}

    assert set(fly.EntryState.__dataclass_fields__) <= keys(fsch.ENTRY)
    for name, cls in (("parachute", decelerators.Parachute), ("iad", decelerators.IAD),
                      ("srp", decelerators.Retropropulsion)):
        assert set(cls.__dataclass_fields__) == set(fsch.DECELERATOR.variants[name].keys)
    assert (set(descent.GravityTurn.__dataclass_fields__)
            == set(fsch.DESCENT.variants["gravity_turn"].keys))


def test_one_implementation_for_studies_and_case_files():
    assert settings_schema.Setting is schema.Setting
    assert settings_schema.check_value is schema.check_value
    assert settings_schema.suggestion is schema.suggestion


def test_a_case_is_checked_without_numpy(tmp_path):
    code = ("import sys; from aeroshell import case_schema as c; c.check_case('msl'); "
            "assert 'numpy' not in sys.modules, 'numpy imported'")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_the_library_loaders_refuse_with_the_same_line(tmp_path):
    """aeroshell.trajectory.flight_case.load and aeroshell.sizing.flight_sizing.load check their
    tables too."""
    from aeroshell.sizing import flight_sizing
    from aeroshell.trajectory import flight_case

    path = _case(tmp_path, MSL.replace("altitude = 125.0e3", "altitude = 1e300"))
    for load in (flight_case.load, flight_sizing.load):
        with pytest.raises(ValueError, match=r"\[flight.entry\] altitude must be a number"):
            load(path)
    path = _case(tmp_path, MSL.replace("seed = 1", "seed = 0.5"))
    with pytest.raises(ValueError, match=r"^case .*\[optimisation\] seed must be an integer"):
        flight_sizing.load(path)
    # what only the flight knows is named with the file too
    path = _case(tmp_path, MSL.replace("altitude = 125.0e3", "altitude = 10.0"))
    with pytest.raises(ValueError, match=r"^case .*entry altitude 10 m is below the ground"):
        flight_case.load(path)
    assert tomllib.loads(MSL)["flight"]["entry"]["altitude"] == 125e3


def test_the_docs_hold_the_schema_tables():
    """docs/trajectory.md and docs/sizing.md list every key as the schema has it."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("case_schema_table",
                                                  ROOT / "docs" / "case_schema_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for kind, doc in (("flight", "trajectory.md"), ("case", "trajectory.md"),
                      ("sizing", "sizing.md")):
        assert mod.table(kind) in (ROOT / "docs" / doc).read_text(), (kind, doc)
