"""Shared fixtures of the Python tests: the CLI binary and the bundled sample."""
import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("GRASPGA_BUILD_DIR", os.path.join(ROOT, "build"))
GRASPGA = os.environ.get("GRASPGA_BIN", os.path.join(BUILD, "bin", "graspga"))
GLASS = os.path.join(ROOT, "data", "samples", "glass")
MIXED = os.path.join(ROOT, "data", "samples", "mixed")
SHARED = os.path.join(ROOT, "..", "shared", "data")


def run_cli(*args, check=True):
    r = subprocess.run([GRASPGA, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and r.returncode != 0:
        raise AssertionError("graspga {} failed ({}): {}".format(" ".join(args), r.returncode, r.stderr))
    return r


def cli_plan(tmp_path, input, *options):
    out = tmp_path / "cli"
    run_cli("plan", input, "--out", str(out), "-q", *options)
    with open(out / "grasps.json") as f:
        return json.load(f)


def comparable(d, drop_input=False):
    """grasps.json less what differs between two runs of the same plan: the timings (and, for
    arrays, the input's path and the options that only describe how a file is read: its
    intrinsics, colour image and depth scale)."""
    d = dict(d)
    d.pop("timings_ms", None)
    if drop_input:
        d["input"] = {k: v for k, v in d["input"].items() if k not in ("path", "intrinsics")}
        params = dict(d["params"])
        params["perception"] = {k: v for k, v in params["perception"].items()
                                if k not in ("intrinsics", "rgb", "depth-scale")}
        d["params"] = params
    return d


@pytest.fixture(scope="session")
def graspga_module():
    import graspga
    return graspga
