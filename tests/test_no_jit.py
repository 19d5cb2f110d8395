"""The kernel's tests with ``NUMBA_DISABLE_JIT=1``: its functions then run as the plain Python they are written in,
so that coverage sees the kernel, and the suite covers it on a machine without numba (``jit.njit`` returns the
function itself there too).  Not marked slow: the kernel's test files are small (about 5 s in all, as Python)."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_kernels_tests_pass_as_plain_python():
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-W", "ignore::RuntimeWarning",
                        "tests/test_kernel.py", "tests/test_judge.py"], cwd=ROOT, env=env, capture_output=True,
                       timeout=1800)
    assert p.returncode == 0, p.stdout.decode()[-4000:] + p.stderr.decode()[-2000:]
    assert " passed" in p.stdout.decode()
