"""import graspga: numpy in, grasps out, equal to the CLI's grasps.json for the same seed."""
import json
import os

import numpy as np
import pytest

import graspga
from conftest import GLASS, SHARED, cli_plan, comparable

BUDGET = ["--evaluations", "8000", "--threads", "2"]
BUDGET_KW = dict(evaluations=8000, threads=2)


def test_depth_arrays_give_the_cli_grasps(tmp_path):
    depth_png = os.path.join(GLASS, "depth.png")
    cli = cli_plan(tmp_path, depth_png, "--seed", "3", *BUDGET)
    depth = graspga.load_depth(depth_png)
    K = graspga.load_intrinsics(os.path.join(GLASS, "camera_info.yaml"))
    rgb = graspga.load_rgb(os.path.join(GLASS, "rgb.png"))
    assert depth.shape == (480, 640) and depth.dtype == np.float32 and K.shape == (3, 3) and rgb.shape == (480, 640, 3)
    result = graspga.Planner(hand="barrett", seed=3, **BUDGET_KW).plan(depth, K=K, rgb=rgb)
    assert comparable(result.as_dict(), drop_input=True) == comparable(cli, drop_input=True)
    assert result.as_dict()["input"]["points"] == cli["input"]["points"]
    # The numbers as numpy: the top grasp's pose is grasps.json's matrix, X_CO * X_OB.
    best = result.grasps[0]
    assert best.pose_camera.shape == (4, 4)
    np.testing.assert_allclose(best.pose_camera, np.array(cli["pregrasps"][0]["pose_camera"]["matrix"]))
    np.testing.assert_allclose(result.X_CO @ best.pose_object, best.pose_camera, atol=1e-9)
    assert set(best.dof_values) == set(graspga.Planner().dof_names)
    assert result.status == cli["status"] and result.warnings == cli.get("warnings", [])


def test_integer_depth_with_a_scale_is_the_same_as_metres(tmp_path):
    depth = graspga.load_depth(os.path.join(GLASS, "depth.png"))  # the file holds millimetres
    K = graspga.load_intrinsics(os.path.join(GLASS, "camera_info.yaml"))
    planner = graspga.Planner(seed=5, evaluations=3000, threads=1)
    a = planner.plan(depth, K=K)
    b = planner.plan(np.round(depth * 1000).astype(np.uint16), K=K, depth_scale=1000)
    assert comparable(a.as_dict()) == comparable(b.as_dict())
    # In TUM's units (5000 a metre) the same scene: the same table and object, to 0.1 mm.
    c = planner.plan(np.round(depth * 5000).astype(np.uint16), K=K, depth_scale=5000)
    np.testing.assert_allclose(c.as_dict()["table_plane_C"], a.as_dict()["table_plane_C"], atol=1e-3)
    # The Planner's own depth_scale option is the scale of its arrays (it was taken as 1000).
    tum = graspga.Planner(seed=5, evaluations=3000, threads=1, depth_scale=5000)
    d = tum.plan(np.round(depth * 5000).astype(np.uint16), K=K)
    assert comparable(d.as_dict(), drop_input=True) == comparable(c.as_dict(), drop_input=True)
    scene = graspga.segment(np.round(depth * 5000).astype(np.uint16), K=K, depth_scale=5000)
    assert len(scene.objects) == 1


def test_a_file_input_gives_the_cli_grasps_exactly(tmp_path):
    path = os.path.join(GLASS, "depth.png")
    cli = cli_plan(tmp_path, path, "--seed", "4", *BUDGET)
    result = graspga.Planner(seed=4, **BUDGET_KW).plan(path)
    assert comparable(result.as_dict()) == comparable(cli)
    # plan(out=...) writes the CLI's files; to_json() is grasps.json's text.
    again = graspga.Planner(seed=4, **BUDGET_KW).plan(path, out=tmp_path / "py")
    with open(tmp_path / "py" / "grasps.json") as f:
        assert f.read() == again.to_json()
        assert comparable(again.as_dict()) == comparable(cli)
    for name in ("view.html", "scene.ply", "convergence.csv", "overlay.png"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    for name in ("overlay.png", "convergence.png", "convergence.csv"):
        assert (tmp_path / "py" / name).stat().st_size > 0
    assert (tmp_path / "py" / "view.html").read_bytes() == (tmp_path / "cli" / "view.html").read_bytes()
    assert (tmp_path / "py" / "scene.ply").read_bytes() == (tmp_path / "cli" / "scene.ply").read_bytes()


@pytest.mark.skipif(not os.path.isfile(os.path.join(SHARED, "object_only", "krylon.pcd")),
                    reason="../shared/data/object_only/krylon.pcd not present")
def test_points_array_gives_the_cli_grasps(tmp_path):
    pcd = os.path.join(SHARED, "object_only", "krylon.pcd")
    cli = cli_plan(tmp_path, pcd, "--seed", "2", "--no-table", *BUDGET)
    points = graspga.load_points(pcd)
    assert points.ndim == 2 and points.shape[1] == 3
    result = graspga.Planner(seed=2, no_table=True, **BUDGET_KW).plan(points)
    assert comparable(result.as_dict(), drop_input=True) == comparable(cli, drop_input=True)


def test_segment_gives_arrays():
    scene = graspga.segment(os.path.join(GLASS, "depth.png"))
    assert scene.has_table and scene.target == 0 and len(scene.objects) == 1
    obj = scene.objects[0]
    assert obj.points_C.ndim == 2 and obj.points_C.shape[1] == 3 and obj.points_C.dtype == np.float32
    assert obj.status == "complete"
    assert scene.labels.shape == (480, 640)
    n = scene.plane["normal_C"]
    assert abs(np.linalg.norm(n) - 1) < 1e-5
    # Object points lie above the table: on the normal's side, by up to the object's height.
    heights = obj.points_C @ n + scene.plane["d_m"]
    assert np.median(heights) > 0.01
    assert 0.1 < obj.height_m < 0.15  # the generator's glass: 120 mm
    # The same scene from arrays.
    depth = graspga.load_depth(os.path.join(GLASS, "depth.png"))
    K = graspga.load_intrinsics(os.path.join(GLASS, "camera_info.yaml"))
    again = graspga.segment(depth, K=K)
    np.testing.assert_array_equal(again.objects[0].points_C, obj.points_C)
    np.testing.assert_array_equal(again.labels, scene.labels)


def test_options_have_the_cli_names_and_checks():
    p = graspga.Planner(hand="human", seed=9, max_q=40, standoff=60)
    text = p.describe()
    assert 'max-q: "40"' in text and 'standoff: "60"' in text and 'hand: "human"' in text
    assert p.hand == "human" and len(p.dof_names) == 20
    assert "Planner" in repr(p)
    assert "evaluations" in graspga.Planner.__doc__ and graspga.Planner.plan.__doc__


def test_the_documented_example_runs():
    import subprocess
    import sys
    from conftest import ROOT
    r = subprocess.run([sys.executable, os.path.join(ROOT, "docs", "examples", "plan_glass.py")],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "top grasp: Q = " in r.stdout and "hand base in the camera frame" in r.stdout


def _tum_poses(path):
    """The X_WC of a TUM RGB-D trajectory (timestamp tx ty tz qx qy qz qw), as 4x4 arrays."""
    poses = []
    for line in open(path):
        if not line.strip() or line.startswith("#"):
            continue
        _, x, y, z, qx, qy, qz, qw = map(float, line.split())
        R = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                      [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                      [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, (x, y, z)
        poses.append(X)
    return poses


def _fused(d):
    d = comparable(d, drop_input=True)
    d["input"] = dict(d["input"], multi_view=dict(d["input"]["multi_view"]))
    d["input"]["multi_view"].pop("fusion_ms", None)
    for v in d["input"]["multi_view"]["views"]:
        v.pop("path", None)
    return d


def test_several_views_as_files_or_arrays_with_their_poses(tmp_path):
    import subprocess
    from conftest import BUILD
    subprocess.run([os.path.join(BUILD, "bin", "graspga-make-scenes"), "--out", str(tmp_path / "s"), "--objects",
                    "glass", "--views-per-scene", "2", "--no-pcd"], check=True, stdout=subprocess.DEVNULL)
    scene = tmp_path / "s" / "glass_mv2"
    views = [str(scene / "view_0" / "depth.png"), str(scene / "view_1" / "depth.png")]
    cli = cli_plan(tmp_path, views[0], views[1], "--seed", "2", *BUDGET)
    planner = graspga.Planner(seed=2, **BUDGET_KW)
    beside = planner.plan(views)  # each view's pose.yaml, as the CLI
    assert _fused(beside.as_dict()) == _fused(cli)
    X_WC = _tum_poses(scene / "trajectory.txt")
    K = graspga.load_intrinsics(str(scene / "view_0" / "camera_info.yaml"))
    files = planner.plan(views, poses=X_WC)
    arrays = planner.plan([graspga.load_depth(v) for v in views], K=K, poses=X_WC)
    assert _fused(files.as_dict()) == _fused(arrays.as_dict())  # the same views, from files or numpy
    for r in (beside, files, arrays):
        best = r.grasps[0]
        np.testing.assert_allclose(r.X_WF @ best.pose_camera, best.pose_world, atol=1e-9)
        np.testing.assert_allclose(best.pose_world, beside.grasps[0].pose_world, atol=1e-5)  # 9-digit pose.yaml
    world = graspga.Planner(seed=2, frame="world", **BUDGET_KW).plan(views)
    assert world.grasps[0].pose_camera is None and world.X_CO is None
    np.testing.assert_allclose(world.grasps[0].pose_world, beside.grasps[0].pose_world, atol=1e-9)
    np.testing.assert_allclose(world.X_WO, beside.X_WF @ beside.X_CO, atol=1e-9)
    with pytest.raises(graspga.UsageError, match="need poses"):
        planner.plan([graspga.load_depth(v) for v in views], K=K)
    with pytest.raises(graspga.BadInputError, match=r"poses\[1\]: .*last row"):
        planner.plan([graspga.load_depth(v) for v in views], K=K, poses=[X_WC[0], 2 * X_WC[1]])
    with pytest.raises(graspga.UsageError, match="several views"):
        graspga.Planner(frame="world").plan(views[0])


def test_segment_takes_several_views(tmp_path):
    import subprocess
    from conftest import BUILD
    subprocess.run([os.path.join(BUILD, "bin", "graspga-make-scenes"), "--out", str(tmp_path / "s"), "--objects",
                    "glass", "--views-per-scene", "2", "--no-pcd"], check=True, stdout=subprocess.DEVNULL)
    scene = tmp_path / "s" / "glass_mv2"
    views = [str(scene / "view_0" / "depth.png"), str(scene / "view_1" / "depth.png")]
    X_WC = _tum_poses(scene / "trajectory.txt")
    K = graspga.load_intrinsics(str(scene / "view_0" / "camera_info.yaml"))
    files = graspga.segment(views, poses=X_WC)
    arrays = graspga.segment([graspga.load_depth(v) for v in views], K=K, poses=X_WC)
    assert len(files.objects) == len(arrays.objects) == 1
    np.testing.assert_array_equal(files.objects[0].points_C, arrays.objects[0].points_C)
    np.testing.assert_allclose(files.X_WF, X_WC[0], atol=1e-6)  # the first camera (re-orthonormalised)
    # Fused, the glass has more points than one view gives.
    one = graspga.segment(views[0])
    assert one.X_WF is None
    assert len(files.objects[0].points_C) > len(one.objects[0].points_C)
    with pytest.raises(graspga.UsageError, match="need poses"):
        graspga.segment([graspga.load_depth(v) for v in views], K=K)
