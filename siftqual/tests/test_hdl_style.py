"""The RTL keeps the style `make lint` holds it to (verible lint and format).

CI runs `make lint` after the tests; running its HDL half here too lets the
inner loop catch a long line or a misformatted block before a push does.  The
file lists stay in the Makefile, the one place they are written.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_rtl_passes_verible_and_clang_format() -> None:
    venv_bin = Path(sys.executable).parent
    proc = subprocess.run(
        ["make", "--no-print-directory", "-s", "lint-hdl", f"BIN={venv_bin}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    report = "\n".join(
        line
        for line in (proc.stdout + proc.stderr).splitlines()
        if not line.startswith(str(venv_bin))
    )
    assert proc.returncode == 0, report
