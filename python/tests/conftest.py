"""Shared fixtures: the tool of this build (to compare with the command line), the source tree's
test data, the LASA dataset when present. ctest sets the environment (python/CMakeLists.txt)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ["BMDS_SOURCE_DIR"])
DATA = SOURCE / "tests" / "data"
GOLDEN = SOURCE / "tests" / "golden"
FIRMWARE_EXPECTED = SOURCE / "toolchains" / "firmware_example" / "expected_output.txt"


def run_cli(*args):
    """Runs this build's `bmds` with args; returns the CompletedProcess (text)."""
    return subprocess.run([os.environ["BMDS_EXECUTABLE"], *map(str, args)],
                          capture_output=True, text=True, check=False)


def cli_error(*args):
    """The message `bmds` prints for a bad input (exit 2), without its 'bmds ...: error: '."""
    done = run_cli(*args)
    assert done.returncode == 2, done.stderr
    line = done.stderr.strip().splitlines()[-1]
    return line.split("error: ", 1)[1]


def cli_usage_error(*args):
    """The message `bmds` prints for a bad option (exit 2): the parser's first line."""
    done = run_cli(*args)
    assert done.returncode == 2, done.stderr
    return done.stderr.strip().splitlines()[0]


def pytest_configure(config):
    config.addinivalue_line("markers", "lasa: needs the LASA dataset (ctest: python_module_lasa)")


@pytest.fixture(scope="session")
def lasa_mat_dir():
    """The rule of evaluation::find_lasa_mat_dir: the first of $BMDS_LASA_DIR and
    $BMDS_LASA_DIR_DEFAULT that is set names the dataset (its mat/ folder or the folder that
    holds mat/). Missing, the tests skip; where CI is set they fail (the data is part of CI)."""
    named = os.environ.get("BMDS_LASA_DIR") or os.environ.get("BMDS_LASA_DIR_DEFAULT") or ""
    for folder in (pathlib.Path(named) / "mat", pathlib.Path(named)):
        if named and (folder / "Angle.mat").is_file():
            return folder
    where = f"'{named}'" if named else "no folder (BMDS_LASA_DIR unset)"
    if os.environ.get("CI"):
        pytest.fail(f"LASA dataset not found in {where}, and CI is set: the dataset belongs "
                    "to the CI set-up")
    pytest.skip(f"LASA dataset not found in {where} (set BMDS_LASA_DIR)")
