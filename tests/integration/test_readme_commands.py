"""Every command line of README.md's "Command line" section runs (issue 11): exit status 0 (or the
documented one) and no traceback. Durations, populations and grids are shortened by appending
options, which win over the README's own; outputs go to a temporary folder (cwd and
output.directory). The README line is the test's id."""

import re
import shlex
from pathlib import Path

import pytest

from vehicle_mbs.cli import main

pytestmark = pytest.mark.integration

README = Path(__file__).resolve().parents[2] / "README.md"

#: Appended per command: a short run, small populations and grids.
SHORTER = {
    "run": ["--set", 'run.duration="0.5 s"'],
    "demo": ["--set", 'run.duration="0.5 s"'],
    "optimise": ["--population", "4", "--generations", "1", "--workers", "1"],
    "stability-map": ["--points", "6"],
    "root-locus": ["--points", "6"],
    "ride": ["--points", "64"],
    "sweep": ["--set", 'run.duration="0.5 s"', "--set", 'run.step="4 ms"', "--workers", "1"],
}
#: Documented non-zero statuses (README): crosscheck exits 1 if worse than its tolerance.
ALLOWED_STATUS = {"crosscheck": (0, 1)}
#: Too slow for `make test` even shortened: the nonlinear ramps and runs of bifurcation (minutes) and
#: the bracketing of kicked runs of critical-speed --method time-domain (about 30 s of CPU), the
#: run-ins of curving (17 s simulated per curve, tests/integration/test_curving.py runs a short one).
SLOW = ("bifurcation", "time-domain", "curving")


def readme_lines() -> list[list[str]]:
    """The command lines of the fenced block in the "Command line" section, comments stripped."""
    text = README.read_text(encoding="utf-8")
    section = text.split("\n## Command line", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    lines = [shlex.split(line, comments=True) for line in block.splitlines()]
    return [words for words in lines if words]


def _params():
    out = []
    for words in readme_lines():
        marks = [pytest.mark.slow] if any(word in SLOW for word in words) else []
        out.append(pytest.param(words, id=" ".join(words[1:]), marks=marks))
    return out


def test_readme_has_command_lines():
    lines = readme_lines()
    assert len(lines) >= 10 and all(words[0] == "vehicle-mbs" for words in lines)


@pytest.mark.parametrize("words", _params())
def test_readme_command_runs(words, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    command = words[1]
    argv = [*words[1:], *SHORTER.get(command, []), "--no-progress", "--set", f"output.directory={tmp_path / 'outputs'}"]
    status = main(argv)
    out, err = capsys.readouterr()
    assert status in ALLOWED_STATUS.get(command, (0,)), err
    assert "Traceback" not in err and out.strip()
