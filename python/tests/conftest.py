"""Shared helpers of the classy tests: the repository, the built module, ./class on a temporary ini."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
CLASS_BIN = os.path.abspath(os.path.join(ROOT, os.environ.get("CLASS_BIN", "class")))

import classy  # noqa: E402  (the module built in place by `make python`)
from classfile import read_columns  # noqa: E402


def read_class_file(path):
    """A CLASS output file read independently of classy (python/classfile.py): {column name: array}."""
    table = read_columns(path)
    assert all(len(c) == len(next(iter(table.values()))) for c in table.values()), path
    return table


def run_class(ini_text, tmp_path, name="run.ini"):
    """Runs ./class on ini_text written to tmp_path/name; returns (status, stdout, stderr)."""
    path = tmp_path / name
    path.write_text(ini_text)
    p = subprocess.run([CLASS_BIN, str(path)], capture_output=True, text=True, cwd=str(tmp_path), timeout=120)
    return p.returncode, p.stdout, p.stderr, str(path)


def run_class_params(params, tmp_path):
    """./class on the parameters {key: value} with root tmp_path/run_; asserts it succeeds and returns that root."""
    root = "%s/run_" % tmp_path
    status, _, err, _ = run_class("".join("%s = %s\n" % kv for kv in params.items()) + "root = %s\n" % root, tmp_path)
    assert status == 0, err
    return root


@pytest.fixture(scope="session")
def class_bin():
    if not os.access(CLASS_BIN, os.X_OK):
        pytest.fail("%s is not built (run make)" % CLASS_BIN)
    return CLASS_BIN
