"""docs/python.md's worked example, run as written from the repository root (the figure goes
to a scratch directory)."""
import os
import re
import subprocess
import sys

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def test_the_worked_example_runs(tmp_path):
    doc = open(os.path.join(SOURCE, "docs", "python.md")).read()
    code = re.search(r"```python\n(.*?)```", doc, re.S).group(1)
    code = code.replace('fig.savefig("example.png"', f'fig.savefig("{tmp_path}/example.png"')
    out = subprocess.run([sys.executable, "-c", code], cwd=SOURCE, capture_output=True, text=True,
                         env=dict(os.environ, MPLBACKEND="Agg"))
    assert out.returncode == 0, out.stderr
    assert "I_c (Eq. 11): paper 0.00675" in out.stdout
    assert os.path.getsize(tmp_path / "example.png") > 10000
