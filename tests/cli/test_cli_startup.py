"""The CLI parses first: --help, CMD --help and argument errors import no heavy layer.

Checked through ``sys.modules`` in a fresh interpreter, not by timing (the timing is
``benchmarks/bench_cli.py``).  The parser's choices are literals (``dfhunt.cli._choices``)
so that parsing needs no compute layer; each is checked here against what it mirrors.
"""

import ast
import json
import pathlib
import subprocess
import sys

import pytest

import dfhunt
import dfhunt.cli
from dfhunt.cli import _choices

#: Never imported to parse the command line or to refuse it.
HEAVY = ("control", "scipy", "matplotlib")
#: Not imported either for --help and usage errors (argparse-level), where nothing is computed.
COMPUTE = ("numpy", "dfhunt.engine", "dfhunt.wheelset", "dfhunt.geometry", "dfhunt.results",
           "dfhunt.plotting", "dfhunt.nonlinearities")
COMMANDS = ("report", "linear", "curve", "limit-cycles", "bifurcation", "orbit", "contact", "conicity")



def loaded(modules, names):
    return sorted(n for n in names if n in modules or any(m.startswith(n + ".") for m in modules))


@pytest.mark.parametrize("args", [["--help"], ["--version"]] + [[c, "--help"] for c in COMMANDS])
def test_help_imports_nothing_heavy(args, cli_probe):
    status, modules, err = cli_probe(args)
    assert status == 0, err
    assert loaded(modules, HEAVY + COMPUTE) == []


@pytest.mark.parametrize("args", [
    [],
    ["frobnicate"],
    ["curve", "--conicity-df", "kb"],
    ["curve", "--no-such-option"],
    ["limit-cycles"],                      # --speed is required
    ["contact", "--rail", "r.prr"],        # --wheel is required
    ["linear", "--method", "guess"],
])
def test_usage_errors_import_nothing_heavy(args, cli_probe):
    status, modules, err = cli_probe(args)
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("dfhunt: error:")
    assert loaded(modules, HEAVY + COMPUTE) == []


@pytest.mark.parametrize("args, match, not_loaded", [
    (["curve", "--amplitudes", "x:y"], "START:STOP:STEP", HEAVY + COMPUTE),
    (["curve", "--amplitudes", "0.01,inf"], "finite", HEAVY + COMPUTE),
    (["linear", "--conicity", "abc"], "not a number", HEAVY + COMPUTE),
    (["limit-cycles", "--speed", "fast"], "not a number", HEAVY + COMPUTE),
    (["orbit", "--speed", "1:2:0"], "STEP", HEAVY + COMPUTE),
    (["report", "--amplitudes", "0.1:0.0:0.01"], "STOP", HEAVY + COMPUTE),
    # well-formed numbers out of range: numpy holds them, still no model layer
    (["curve", "--amplitudes=-0.1,0.1"], ">= 0", HEAVY),
    (["bifurcation", "--out", "never-created", "--speeds=-1,2"], "> 0", HEAVY),
])
def test_malformed_values_refused_before_the_model_loads(args, match, not_loaded, tmp_path, cli_probe):
    status, modules, err = cli_probe(args, cwd=tmp_path)
    assert status == 2 and match in err and err.count("\n") == 1
    assert loaded(modules, not_loaded) == []
    assert loaded(modules, ("dfhunt.wheelset", "dfhunt.engine", "dfhunt.geometry")) == []
    assert not (tmp_path / "never-created").exists()


def test_probe_sees_heavy_imports_when_a_command_runs(cli_probe):
    # the probe can fail: a command that computes loads the model layer and numpy ...
    status, modules, err = cli_probe(["linear", "--json"])
    assert status == 0, err
    assert loaded(modules, ("numpy", "dfhunt.wheelset", "dfhunt.engine")) == ["dfhunt.engine", "dfhunt.wheelset",
                                                                              "numpy"]
    # ... but neither python-control nor scipy, which it does not use (seconds of start-up)
    assert loaded(modules, HEAVY) == []


@pytest.mark.parametrize("args", [["assess", "--json"], ["linear", "--profile", "cone:0.05", "--json"]])
def test_computing_commands_do_not_import_python_control(args, cli_probe):
    status, modules, err = cli_probe(args)
    assert status == 0, err
    assert loaded(modules, ("control", "matplotlib", "scipy.signal", "scipy.integrate")) == []


def test_import_dfhunt_is_light():
    code = "import json, sys, dfhunt, dfhunt.cli; print(json.dumps(sorted(sys.modules)))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    modules = set(json.loads(proc.stdout))
    assert loaded(modules, HEAVY + COMPUTE) == []


def _module_level_imports(path):
    """(module name, relative level) of every import statement at the top of ``path``."""
    tree = ast.parse(path.read_text())
    for node in tree.body:  # top level only: imports inside functions (and TYPE_CHECKING) are fine
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, 0
        elif isinstance(node, ast.ImportFrom):
            yield node.module or "", node.level


def test_cli_modules_import_only_stdlib_and_each_other_at_module_level():
    cli_dir = pathlib.Path(dfhunt.cli.__file__).parent
    offenders = []
    for path in sorted(cli_dir.glob("*.py")) + [pathlib.Path(dfhunt.__file__)]:
        in_cli = path.parent == cli_dir
        for name, level in _module_level_imports(path):
            top = name.split(".")[0]
            if level == 0 and top in sys.stdlib_module_names:
                continue
            if in_cli and level == 1:  # from . / from ._common: the CLI's own light modules
                continue
            offenders.append(f"{path.name}: {'.' * level}{name}")
    assert offenders == []


# -- the parser's literal choices mirror the registries ---------------------------------

def test_presets_and_conicity_df_variants():
    from dfhunt.wheelset.parameters import available_presets
    from dfhunt.wheelset.report_df import CONICITY_DF_VARIANTS

    assert _choices.PRESETS == tuple(available_presets())
    assert _choices.CONICITY_DF_VARIANTS == tuple(CONICITY_DF_VARIANTS)


def test_method_choices():
    from dfhunt.geometry.conicity import CONICITY_METHODS
    from dfhunt.geometry.contact._setup import LATERAL_REFERENCES
    from dfhunt.wheelset import HUNTING_METHODS, SPEED_METHODS
    from dfhunt.wheelset.linear import LINEAR_METHODS

    assert _choices.LINEAR_METHODS == tuple(LINEAR_METHODS)
    assert _choices.HUNTING_METHODS == tuple(HUNTING_METHODS)
    assert _choices.SPEED_METHODS == tuple(SPEED_METHODS)
    assert _choices.CONICITY_METHODS == tuple(sorted(CONICITY_METHODS))
    assert _choices.LATERAL_REFERENCES == tuple(sorted(LATERAL_REFERENCES))


def test_contact_setup_defaults():
    from dfhunt.geometry import ContactSetup

    setup = ContactSetup()
    for name, value in _choices.CONTACT_SETUP_DEFAULTS.items():
        assert getattr(setup, name) == value, name
    assert setup.radius_left == _choices.CONTACT_SETUP_DEFAULTS["radius_right"]  # --wheel-radius sets both


def test_default_amplitudes_are_the_appendix_c_grid():
    from dfhunt.cli._common import parse_amplitudes
    from dfhunt.wheelset.appendix_c import APPENDIX_C

    grid = parse_amplitudes(_choices.APPENDIX_C_AMPLITUDES)
    assert grid.tolist() == APPENDIX_C["Y"].tolist()   # the printed table's 20 amplitudes, exactly
    parser = dfhunt.cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for command in ("curve", "report"):
        action = next(a for a in sub.choices[command]._actions if a.dest == "amplitudes")
        assert action.default == _choices.APPENDIX_C_AMPLITUDES, command


def test_parser_offers_the_choices():
    parser = dfhunt.cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    def choices(command, dest):
        return tuple(next(a for a in sub.choices[command]._actions if a.dest == dest).choices)
    assert choices("linear", "method") == _choices.LINEAR_METHODS
    assert choices("limit-cycles", "method") == _choices.HUNTING_METHODS
    assert choices("bifurcation", "method") == _choices.SPEED_METHODS
    assert choices("curve", "conicity_df") == _choices.CONICITY_DF_VARIANTS
    assert choices("orbit", "conicity_df") == _choices.CONICITY_DF_VARIANTS + ("both",)
    assert choices("conicity", "method") == _choices.CONICITY_METHODS
    assert choices("contact", "lateral_reference") == _choices.LATERAL_REFERENCES
