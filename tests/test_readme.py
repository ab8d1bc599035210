"""The README's Python quickstart and its two commands are real."""

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

README = Path(__file__).resolve().parents[1] / "README.md"


def test_quickstart_runs(tmp_path, monkeypatch):
    text = README.read_text()
    block = re.search(r"## Quickstart \(Python\)\s+```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    ns = {}
    exec(compile(block, "README quickstart", "exec"), ns)
    assert round(ns["lin"].critical_speed, 3) == 184.160
    assert (tmp_path / "curve.csv").read_text().startswith("# units:")


def test_two_commands_are_the_ones_ci_runs():
    text = README.read_text()
    cmds = re.findall(r"```bash\n(?:#[^\n]*\n)?(.*?)\n```", text, re.S)
    assert any("dfhunt report" in c for c in cmds)
    test_cmd = next(c for c in cmds if "pytest" in c)
    ci = (README.parent / ".ci" / "run").read_text()
    assert "-m pytest -n auto --dist loadfile --nbmake tests notebooks" in test_cmd
    assert "-m pytest -n auto --dist loadfile --nbmake tests notebooks" in ci


def console_blocks(text):
    """The README's ```console blocks: (command line after '$ ', the output printed below it)."""
    out = []
    for block in re.findall(r"```console\n(.*?)```", text, re.S):
        first, _, rest = block.partition("\n")
        assert first.startswith("$ dfhunt "), first
        out.append((first[2:], rest))
    return out


def test_readme_console_blocks_are_what_the_cli_prints(capsys):
    """Every ``$ dfhunt ...`` block in the README is the command's real output, character for character."""
    import shlex

    from dfhunt.cli import main

    blocks = console_blocks(README.read_text())
    assert len(blocks) >= 2
    for command, expected in blocks:
        argv = shlex.split(command)[1:]
        assert main(argv) == 0, command
        printed = capsys.readouterr().out
        assert printed.rstrip("\n") == expected.rstrip("\n"), command
