"""The example script reproduces the demo's Table 1: its printed rows equal the rows
`ferrocam demo` prints in the same test run."""

import subprocess
import sys


def table_rows(text: str) -> list[str]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Table 1"))
    return [line.rstrip() for line in lines[start : start + 6]]


def test_example_prints_the_demo_table1(repo, cli_path, tmp_path):
    demo = subprocess.run(
        [str(cli_path), "demo", "--out", str(tmp_path / "demo")],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    script = subprocess.run(
        [sys.executable, str(repo / "examples" / "python" / "table1.py")],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    assert table_rows(script) == table_rows(demo)
