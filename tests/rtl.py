"""Run an RTL block's cocotb tests from pytest (through pfhost.rtl.runner, shared with pfhost bench)."""
from __future__ import annotations

from typing import Mapping

import pytest

from pfhost.rtl.runner import SimError, repo_root
from pfhost.rtl.runner import run_cocotb as _run

ROOT = repo_root()


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | None = None) -> None:
    try:
        total, failed = _run(toplevel, test_module, parameters, tag, extra_env, testcase, waves, wrapper)
    except SimError as e:
        pytest.fail(str(e))
    assert failed == 0, f"{failed} of {total} cocotb tests failed for {toplevel} (the log above shows the first divergence)"
