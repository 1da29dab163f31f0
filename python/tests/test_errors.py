"""Every error kind raised as its exception (with the CLI's exit code), never a crash."""
import os
import shutil
import stat

import numpy as np
import pytest

import graspga
from conftest import GLASS

K = np.array([[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]])
FAST = dict(evaluations=2000, threads=1)


def table_points(with_object):
    """A 1 m table seen from 0.8 m above (camera frame, z forward), optionally with a box on it."""
    rng = np.random.default_rng(1)
    xy = rng.uniform(-0.5, 0.5, size=(20000, 2))
    pts = np.column_stack([xy, np.full(len(xy), 0.8)])
    if with_object:
        box = rng.uniform([-0.03, -0.03, 0.7], [0.03, 0.03, 0.8], size=(3000, 3))
        pts = np.vstack([pts, box])
    return pts.astype(np.float32)


def test_the_classes():
    for cls, kind, code in [(graspga.UsageError, "usage", 2), (graspga.BadInputError, "bad_input", 3),
                            (graspga.EmptyCloudError, "empty_cloud", 4), (graspga.NoPlaneError, "no_plane", 5),
                            (graspga.NoObjectError, "no_object", 6), (graspga.OutputError, "output", 7),
                            (graspga.NoPregraspError, "no_pregrasp", 8)]:
        assert issubclass(cls, graspga.Error) and issubclass(cls, RuntimeError)
        assert cls.kind == kind and cls.exit_code == code
    assert issubclass(graspga.UsageError, ValueError) and issubclass(graspga.BadInputError, ValueError)


def test_usage():
    with pytest.raises(graspga.UsageError, match="pc"):
        graspga.Planner(pc=5)
    with pytest.raises(graspga.UsageError, match="out"):
        graspga.Planner(out="folder")  # a command-line option only: results are returned
    with pytest.raises(graspga.UsageError, match="no-such-option"):
        graspga.Planner(no_such_option=1)
    with pytest.raises(graspga.UsageError, match="friction"):
        graspga.Planner(friction=float("nan"))
    with pytest.raises(graspga.UsageError):
        graspga.Planner(object="99", **FAST).plan(os.path.join(GLASS, "depth.png"))
    with pytest.raises(graspga.UsageError, match="K"):
        graspga.Planner(**FAST).plan(os.path.join(GLASS, "depth.png"), K=K)


def test_bad_input(tmp_path):
    p = graspga.Planner(**FAST)
    with pytest.raises(graspga.BadInputError, match="nonexistent"):
        p.plan(str(tmp_path / "nonexistent.png"))
    with pytest.raises(graspga.BadInputError, match="needs K"):
        p.plan(np.zeros((48, 64), np.float32))
    with pytest.raises(graspga.BadInputError, match="3x3"):
        p.plan(np.zeros((48, 64), np.float32), K=np.eye(2))
    with pytest.raises(graspga.BadInputError, match="rgb"):
        p.plan(np.ones((48, 64), np.float32), K=K, rgb=np.zeros((10, 10, 3), np.uint8))
    with pytest.raises(graspga.BadInputError, match="48 x 65|65x48"):
        graspga.segment(np.ones((48, 64), np.float32), K=K, rgb=np.zeros((48, 65, 3), np.uint8))
    with pytest.raises(graspga.BadInputError, match="not finite"):
        p.plan(np.ones((48, 64), np.float32), K=np.array([[np.nan, 0, 1], [0, 1, 1], [0, 0, 1]]))
    with pytest.raises(graspga.BadInputError, match="dimensions"):
        p.plan(np.zeros((2, 2, 2, 2), np.float32))
    bad = tmp_path / "hand.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(graspga.BadInputError):
        graspga.Planner(hand=str(bad))


def test_empty_cloud():
    with pytest.raises(graspga.EmptyCloudError):
        graspga.Planner(**FAST).plan(np.full((100, 3), np.nan, np.float32))
    with pytest.raises(graspga.EmptyCloudError):
        graspga.Planner(**FAST).plan(np.zeros((0, 3), np.float32))


def test_no_plane():
    rng = np.random.default_rng(2)
    blob = rng.uniform([-1, -1, 1], [1, 1, 3], size=(20000, 3)).astype(np.float32)  # 2 m of noise, no plane
    with pytest.raises(graspga.NoPlaneError):
        graspga.Planner(**FAST).plan(blob)


def test_no_object():
    with pytest.raises(graspga.NoObjectError):  # the table given (--up): nothing on it
        graspga.segment(table_points(with_object=False), up=(0, 0, -1))


def test_no_pregrasp_carries_the_result():
    with pytest.raises(graspga.NoPregraspError) as e:
        graspga.Planner(max_q=0.001, **FAST).plan(os.path.join(GLASS, "depth.png"))
    assert e.value.result.status == "no_pregrasp" and e.value.result.grasps == []
    assert e.value.result.diagnosis and "no collision-free pregrasp" in str(e.value)


def test_output(tmp_path):
    (tmp_path / "grasps.json").write_text("the user's own file\n")
    with pytest.raises(graspga.OutputError, match="grasps.json"):
        graspga.Planner(**FAST).plan(table_points(with_object=True), out=tmp_path)
    assert (tmp_path / "grasps.json").read_text() == "the user's own file\n"
    # Never over an input: a depth image named as one of plan's outputs, planned into its folder.
    d = tmp_path / "input"
    d.mkdir()
    shutil.copy(os.path.join(GLASS, "depth.png"), d / "overlay.png")
    shutil.copy(os.path.join(GLASS, "camera_info.yaml"), d / "camera_info.yaml")
    with pytest.raises(graspga.OutputError, match="overlay.png"):
        graspga.Planner(**FAST).plan(str(d / "overlay.png"), out=d)
    assert (d / "overlay.png").read_bytes() == open(os.path.join(GLASS, "depth.png"), "rb").read()
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(stat.S_IRUSR | stat.S_IXUSR)
        with pytest.raises(graspga.OutputError):
            graspga.Planner(**FAST).plan(table_points(with_object=True), out=ro)
