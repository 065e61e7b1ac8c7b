"""Shared helpers of the Python API tests (run by pytest; ctest runs each file with PYTHONPATH
pointing at build/python, see python/CMakeLists.txt)."""

import json
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def write_graph(folder, text, name="graph.yaml"):
    """Writes a graph file (dedented) and returns its path as a str."""
    path = Path(folder) / name
    path.write_text(textwrap.dedent(text).lstrip())
    return str(path)


def read_jsonl(path):
    return [json.loads(line) for line in Path(path).read_text().splitlines()]


def rss_mb():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


@pytest.fixture
def graph_dir(tmp_path):
    return tmp_path
