"""Each subcommand's --help: what it does, examples and its exit statuses; -v and -q."""

from __future__ import annotations

import logging

import pytest

from harness.cli import build_parser, main
from harness.cli_help import EPILOGS

COMMANDS = sorted(EPILOGS)


@pytest.mark.parametrize("command", COMMANDS)
def test_help_shows_examples_and_exit_statuses(command, capsys):
    with pytest.raises(SystemExit) as stop:
        main([*command.split(), "--help"])
    assert stop.value.code == 0
    out = " ".join(capsys.readouterr().out.split())  # as read, whatever the wrapping
    what, examples, _ = EPILOGS[command]
    assert "examples:" in out and " ".join(examples[0].split("#")[0].split()) in out
    assert "exit status:" in out and "130 interrupted" in out and "2 " in out
    assert what.split()[0] in out


def test_every_subcommand_has_an_epilog():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) == {c.split()[0] for c in COMMANDS}


@pytest.mark.parametrize(("flag", "level"), [("-q", logging.WARNING), ("-v", logging.DEBUG)])
def test_verbosity_sets_the_tracer_logger(flag, level, tmp_path):
    assert main(["validate", flag, str(tmp_path / "none.toml")]) == 2
    assert logging.getLogger("tracer").getEffectiveLevel() == level
    assert main(["validate", str(tmp_path / "none.toml")]) == 2
    assert logging.getLogger("tracer").getEffectiveLevel() == logging.INFO


def test_quiet_and_verbose_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["validate", "-q", "-v", "x.toml"])
    assert stop.value.code == 2 and "not allowed with" in capsys.readouterr().err
