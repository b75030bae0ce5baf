"""Shared fixtures: the hybridgait binary (to compare the module's documents with --json)."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    """cli(*args) -> (exit code, parsed --json document or None, stderr)."""
    binary = os.environ.get("HYBRIDGAIT_CLI")
    if not binary:
        pytest.fail("HYBRIDGAIT_CLI is not set (run the tests through ctest)")

    def run(*args):
        p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=120)
        doc = json.loads(p.stdout) if p.stdout.strip().startswith("{") else None
        return p.returncode, doc, p.stderr

    return run


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("HYBRIDGAIT_SOURCE_DIR",
                          os.path.join(os.path.dirname(__file__), "..", ".."))
