"""graspga: grasp planning from depth images, clouds and meshes.

A depth image (or a cloud, or a mesh) goes in; the table is removed, the target object is
segmented and modelled, a genetic algorithm plans the pregrasp and the grasp it closes into
is scored by its wrench space. The same library as the ``graspga`` command line, with numpy
in and out::

    import graspga
    planner = graspga.Planner(hand="barrett", seed=1)        # options: as the CLI's, same units
    result = planner.plan("data/samples/glass/depth.png")    # or plan(depth, K=K, rgb=rgb)
    best = result.grasps[0]
    print(result.status, best.q_mm, best.closed.epsilon)
    print(best.pose_camera)                                  # 4x4, metres, camera frame C

Frames and units: metres and radians; poses are 4x4 numpy arrays ``X_AB`` (frame B in A):
``pose_camera`` is the hand's base link in the camera (input) frame C, ``pose_object`` in the
object frame O. Q is in millimetres, the paper's convention.

Errors are exceptions under :class:`graspga.Error`, one class per kind (``UsageError``,
``BadInputError``, ``EmptyCloudError``, ``NoPlaneError``, ``NoObjectError``,
``OutputError``, ``NoPregraspError``), each with ``kind`` and the CLI's ``exit_code``.
The GIL is released while a scene is planned: threads plan side by side.
"""

import json as _json
import os as _os

import numpy as _np

from . import _graspga as _core
from ._graspga import (BadInputError, EmptyCloudError, Error, NoObjectError, NoPlaneError, NoPregraspError,
                       OutputError, UsageError)

__version__ = "0.1.0"
__all__ = ["Planner", "PlanResult", "Grasp", "ClosedGrasp", "Scene", "SceneObject", "segment", "load_depth",
           "load_rgb", "load_intrinsics", "load_points", "Error", "UsageError", "BadInputError", "EmptyCloudError",
           "NoPlaneError", "NoObjectError", "OutputError", "NoPregraspError", "option_args"]


def option_args(options):
    """Keyword options as the command line's arguments: ``max_q=30`` -> ``--max-q 30``,
    ``paper=True`` -> ``--paper``, ``crop=(a, b, ...)`` -> ``--crop a,b,...``; None is left out.
    """
    args = []
    for name, value in options.items():
        if value is None:
            continue
        flag = "--" + name.replace("_", "-")
        if isinstance(value, bool):
            if value:
                args.append(flag)
            continue
        if isinstance(value, (list, tuple, _np.ndarray)):
            args += [flag, ",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in value)]
        elif isinstance(value, float):
            args += [flag, repr(value)]
        else:
            args += [flag, str(_os.fspath(value)) if isinstance(value, _os.PathLike) else str(value)]
    return args


def _matrix(pose):
    return _np.array(pose["matrix"], dtype=float)


def _pose(d, key):
    """The 4x4 pose under ``key``, or None where grasps.json has none (``*_world`` with one
    view; ``*_camera`` with ``frame="world"``)."""
    return _matrix(d[key]) if key in d else None


class ClosedGrasp:
    """The grasp a pregrasp closes into (executed from its start pose on the model)."""

    def __init__(self, d):
        self.pose_camera = _pose(d, "pose_camera")
        self.pose_world = _pose(d, "pose_world")
        self.pose_object = _matrix(d["pose_object"])
        self.dof_values = dict(d["dof_values"])
        self.joint_values = dict(d["joint_values"])
        self.contact_links = list(d["contact_links"])
        self.contacts = d["contacts"]
        self.collision_free = d["collision_free"]
        self.force_closure = d["force_closure"]
        self.epsilon = d["epsilon"]
        self.volume = d["volume"]
        self.friction = d["friction"]
        self.contacts_on_observed = d["contacts_on_observed"]
        self.contacts_on_inferred = d["contacts_on_inferred"]

    def __repr__(self):
        return "ClosedGrasp(force_closure={}, epsilon={:.4f}, contacts={}, on_inferred={})".format(
            self.force_closure, self.epsilon, self.contacts, self.contacts_on_inferred)


class Grasp:
    """One reported grasp: the pregrasp the GA found (pose, DOF, Q), its execution and the
    closed grasp. ``json`` is its entry in grasps.json's ``pregrasps``."""

    def __init__(self, d):
        self.json = d
        self.rank = d["rank"]
        self.q_mm = d["q_mm"]
        self.pose_camera = _pose(d, "pose_camera")
        self.pose_world = _pose(d, "pose_world")  # several views (None with one)
        self.pose_object = _matrix(d["pose_object"])
        self.dof_values = dict(d["dof_values"])
        self.joint_values = dict(d["joint_values"])
        self.eigengrasp_amplitudes = list(d["eigengrasp_amplitudes"])
        self.contacts = list(d["contacts"])
        ex = d["execution"]
        self.start_pose_camera = _pose(ex, "start_pose_camera")
        self.start_pose_world = _pose(ex, "start_pose_world")
        self.start_dof_values = dict(ex["start_dof_values"])
        self.approach_direction_camera = (_np.array(ex["approach_direction_camera"], dtype=float)
                                          if "approach_direction_camera" in ex else None)
        self.approach_direction_world = (_np.array(ex["approach_direction_world"], dtype=float)
                                         if "approach_direction_world" in ex else None)
        self.standoff_m = ex["standoff_m"]
        self.closed = ClosedGrasp(d["closed_grasp"])

    @property
    def holds(self):
        """Force closure on the model, the closed hand collision-free."""
        return bool(self.closed.force_closure and self.closed.collision_free)

    def __repr__(self):
        frame, pose = ("camera", self.pose_camera) if self.pose_camera is not None else ("world", self.pose_world)
        p = pose[:3, 3]
        return "Grasp(rank={}, q_mm={:.2f}, position_{}_m=[{:.3f}, {:.3f}, {:.3f}], {})".format(
            self.rank, self.q_mm, frame, p[0], p[1], p[2],
            "force closure, epsilon {:.4f}".format(self.closed.epsilon) if self.closed.force_closure
            else "no force closure")


class PlanResult:
    """A plan's result: ``status`` (holds, weak, none_hold, ranked_by_q, no_pregrasp),
    ``warnings`` (the lines the CLI prints), ``grasps`` (ranked), ``X_CO`` (the object frame
    in the camera's; ``X_WO`` instead with ``frame="world"``), ``X_WF`` (several views: the
    first camera's frame F in the views' world W), and every number of grasps.json in
    ``as_dict()`` / ``to_json()``."""

    def __init__(self, text):
        self._text = text
        self._d = _json.loads(text)
        d = self._d
        self.status = d["status"]
        self.warnings = list(d.get("warnings", []))
        self.diagnosis = list(d.get("diagnosis", []))
        self.grasps = [Grasp(g) for g in d["pregrasps"]]
        self.X_CO = _pose(d["object"], "X_CO")  # None with frame="world"
        self.X_WO = _pose(d["object"], "X_WO")  # frame="world" only
        mv = d["input"].get("multi_view")
        self.X_WF = _np.array(mv["X_WF"], dtype=float) if mv else None  # several views: the output frame F in W
        self.hand = d["hand"]["name"]
        self.evaluations = d["planner"]["evaluations"]
        self.timings_ms = dict(d.get("timings_ms", {}))

    def to_json(self):
        """grasps.json's text, exactly as ``graspga plan`` writes it (docs/formats.md)."""
        return self._text

    def as_dict(self):
        """grasps.json as a dict (a copy)."""
        return _json.loads(self._text)

    def __repr__(self):
        return "PlanResult(status={!r}, hand={!r}, grasps={}, warnings={})".format(
            self.status, self.hand, len(self.grasps), len(self.warnings))


def _is_array(x):
    return isinstance(x, _np.ndarray) or (hasattr(x, "__array__") and not isinstance(x, (str, bytes)))


def _path(x, what):
    if isinstance(x, (str, _os.PathLike)):
        return _os.fspath(x)
    raise TypeError("{}: expected a file path or a numpy array, got {}".format(what, type(x).__name__))


def _finish(text, error):
    result = PlanResult(text)
    if error:
        e = NoPregraspError(error)
        e.result = result
        raise e
    return result


class Planner:
    """A planner for one hand and one set of options, built once, used for many scenes.

    ``Planner(hand="barrett", **options)``: every option of ``graspga plan`` by its long name,
    dashes as underscores, in the CLI's units (lengths in millimetres where the CLI's are:
    ``graspga plan --help`` and ``Planner.describe()`` list them with their units), e.g.
    ``seed=1, evaluations=20000, threads=1, friction=0.5, paper=True, config="my.yaml",
    object="largest"``. A bad name or value raises :class:`UsageError` at once; a hand
    that does not load, :class:`BadInputError`.

    The same seed gives the same grasps as the CLI, for any thread count. A Planner may be
    used from several Python threads at once; the GIL is released while planning.
    """

    _CLI_ONLY = ("out", "quiet", "q", "print_config")  # out: a plan()'s argument

    def __init__(self, hand="barrett", **options):
        for name in self._CLI_ONLY:
            if name in options:
                raise UsageError("{}: not a Planner option (a plan's result is returned; plan(..., out=folder) "
                                 "writes the CLI's files)".format(name))
        self.options = dict(options, hand=hand)
        self._core = _core.PlannerCore(option_args(self.options))

    @property
    def hand(self):
        """The hand's name."""
        return self._core.hand_name

    @property
    def dof_names(self):
        """The hand's DOF, in the order of ``dof_values``."""
        return list(self._core.dof_names)

    def describe(self):
        """The options in force with their units (``graspga plan --print-config``)."""
        return self._core.describe()

    def plan(self, input, K=None, rgb=None, depth_scale=None, intrinsics=None, out=None, poses=None):
        """Plans grasps of the target object in one scene.

        input: a file (depth image, .pcd/.ply cloud, .obj/.stl/.ply mesh; a depth image's
        camera_info.yaml and rgb.png beside it are found as the CLI finds them), or a numpy
        array: an H x W depth image (float metres, or integer units with ``depth_scale``
        units per metre, default 1000) with ``K`` (3x3, pixels) and optional ``rgb``
        (H x W x 3 uint8); N x 3 points or H x W x 3 organized points (metres, camera frame).
        intrinsics / rgb (for a file input): paths, as the CLI's --intrinsics and --rgb.
        out: a folder to write the files ``graspga plan --out`` writes (grasps.json, view.html,
        overlay.png or view.png, scene.ply, the convergence history), checked before any work
        as the CLI checks it (:class:`OutputError`: not writable, or it would replace an input
        or a file graspga did not write there).

        Several views of the scene (docs/multiview.md): ``input`` a list of files or of
        arrays, fused in the first view's camera frame. ``poses``: each view's camera pose
        X_WC in a world shared by the views, as a list of 4x4 arrays (metres), a TUM RGB-D
        trajectory file, or a list of pose files (4x4 text or YAML); for files it may be left
        out (each depth image's pose.yaml, each PCD's VIEWPOINT), for arrays it is needed.
        ``K`` and ``rgb`` for arrays: one K for every view or a list, a list of colour images.
        Each grasp then has ``pose_world`` (X_WF @ pose_camera) beside ``pose_camera``; with
        ``Planner(frame="world")`` only the world poses.

        Returns a :class:`PlanResult`. Raises :class:`NoPregraspError` (with ``.result``,
        whose ``diagnosis`` says why) when no collision-free pregrasp was found, and the
        other :class:`Error` kinds for bad input, no table, no object.
        """
        out_dir = "" if out is None else _path(out, "out")
        if isinstance(input, (list, tuple)):
            return self._plan_views(list(input), K, rgb, depth_scale, intrinsics, out_dir, poses)
        if poses is not None:
            raise UsageError("poses: for several views (give input as a list of views)")
        if _is_array(input):
            arr = _np.asarray(input)
            if intrinsics is not None:
                raise UsageError("intrinsics: a file path goes with a file input; give K=... with an array")
            text, error = self._core.plan_arrays(arr, None if K is None else _np.asarray(K, dtype=float),
                                                 None if rgb is None else _np.asarray(rgb),
                                                 None if depth_scale is None else float(depth_scale), out_dir)
        else:
            if K is not None:
                raise UsageError("K: a camera matrix goes with an array input; give intrinsics=PATH with a file")
            text, error = self._core.plan_file(_path(input, "input"),
                                               "" if intrinsics is None else _path(intrinsics, "intrinsics"),
                                               "" if rgb is None else _path(rgb, "rgb"),
                                               None if depth_scale is None else float(depth_scale), out_dir)
        return _finish(text, error)

    def _plan_views(self, views, K, rgb, depth_scale, intrinsics, out_dir, poses):
        if len(views) < 2:
            raise UsageError("several views: give at least 2 (got {})".format(len(views)))
        if all(_is_array(v) for v in views):
            if intrinsics is not None:
                raise UsageError("intrinsics: a file path goes with file inputs; give K=... with arrays")
            if poses is None or isinstance(poses, (str, _os.PathLike)) or not all(_is_array(p) for p in poses):
                raise UsageError("views given as arrays need poses=[X_WC, ...]: one 4x4 camera pose per view")
            Ks, rgbs = _per_view(K, len(views), "K"), _per_view(rgb, len(views), "rgb")
            text, error = self._core.plan_view_arrays(
                [_np.asarray(v) for v in views], [None if k is None else _np.asarray(k, dtype=float) for k in Ks],
                [None if c is None else _np.asarray(c) for c in rgbs], [_np.asarray(p, dtype=float) for p in poses],
                None if depth_scale is None else float(depth_scale), out_dir)
            return _finish(text, error)
        if any(_is_array(v) for v in views):
            raise UsageError("several views: all files or all arrays, not both")
        if K is not None or rgb is not None:
            raise UsageError("K / rgb: with file views each depth image's camera_info.yaml and rgb.png are used "
                             "(intrinsics=PATH for all)")
        paths = [_path(v, "input[{}]".format(k)) for k, v in enumerate(views)]
        pose_files, matrices = _view_poses(poses)
        text, error = self._core.plan_views(paths, pose_files, matrices,
                                            "" if intrinsics is None else _path(intrinsics, "intrinsics"),
                                            None if depth_scale is None else float(depth_scale), out_dir)
        return _finish(text, error)

    def __repr__(self):
        return "Planner({})".format(", ".join(["hand={!r}".format(self.hand)] + [
            "{}={!r}".format(k, v) for k, v in self.options.items() if k != "hand"]))


class SceneObject:
    """One segmented object: ``points_C`` (N x 3, metres), ``normals_C``, ``centroid_C``,
    ``bbox_min_C`` / ``bbox_max_C``, ``height_m`` above the table, ``status`` (complete,
    cut, fragment) and ``cut_by`` (image_border, crop_box, max_range, height_limit)."""

    def __init__(self, d):
        self.__dict__.update(d)

    def __repr__(self):
        return "SceneObject(id={}, points={}, status={!r}, height_m={:.3f})".format(
            self.id, len(self.points_C), self.status, self.height_m)


class Scene:
    """A segmented scene: ``plane`` (``normal_C``, ``d_m``: n.p + d = 0; None without a
    table), ``objects``, ``labels`` (one per input point, H x W for an organized input: 0
    nothing, 1 table, 2 + k object k), ``target`` (the id the planner would take, -1 with
    ``target_error``), ``plane_report`` and ``warnings``."""

    def __init__(self, d):
        self.has_table = d["has_table"]
        self.plane = d["plane"]
        self.plane_report = d["plane_report"]
        self.table_hull_C = d["table_hull_C"]
        self.labels = d["labels"]
        self.objects = [SceneObject(o) for o in d["objects"]]
        self.target = d["target"]
        self.target_error = d["target_error"]
        self.warnings = list(d["warnings"])
        self.X_WF = d["X_WF"]  # several views: the scene's frame (the first camera's) in W; else None

    def __repr__(self):
        return "Scene(objects={}, target={}, has_table={})".format(len(self.objects), self.target, self.has_table)


def _view_poses(poses, what="poses"):
    """poses for several views: ([pose files], [4x4 arrays]) from a trajectory file, a list of
    files or a list of arrays."""
    if poses is None:
        return [], []
    if isinstance(poses, (str, _os.PathLike)):
        return [_path(poses, what)], []
    poses = list(poses)
    if all(_is_array(p) for p in poses):
        return [], [_np.asarray(p, dtype=float) for p in poses]
    if all(isinstance(p, (str, _os.PathLike)) for p in poses):
        return [_path(p, "{}[{}]".format(what, k)) for k, p in enumerate(poses)], []
    raise UsageError("poses: a trajectory file, a list of pose files, or a list of 4x4 arrays")


def _per_view(value, n, what):
    values = list(value) if isinstance(value, (list, tuple)) else [value] * n
    if len(values) != n:
        raise UsageError("{}: one for every view, or one for all ({} views)".format(what, n))
    return values


def segment(input, K=None, rgb=None, depth_scale=None, intrinsics=None, poses=None, **options):
    """Finds the table and the objects on it (``graspga segment``): input as for
    :meth:`Planner.plan`, several views included (a list, with ``poses``; the scene is then
    in the first view's camera frame, ``Scene.X_WF`` its pose in the views' world); options
    those of ``graspga segment`` (e.g. ``voxel=0.004``, ``up=(0, -1, 0)``, ``no_table=True``,
    ``object="largest"``). Returns a :class:`Scene`.
    """
    args = option_args(options)
    if isinstance(input, (list, tuple)):
        views = list(input)
        if len(views) < 2:
            raise UsageError("several views: give at least 2 (got {})".format(len(views)))
        files, matrices = _view_poses(poses)
        if all(_is_array(v) for v in views):
            if not matrices or len(matrices) != len(views):
                raise UsageError("views given as arrays need poses=[X_WC, ...]: one 4x4 camera pose per view")
            Ks = [None if k is None else _np.asarray(k, dtype=float) for k in _per_view(K, len(views), "K")]
            rgbs = [None if c is None else _np.asarray(c) for c in _per_view(rgb, len(views), "rgb")]
            d = _core.segment_view_arrays([_np.asarray(v) for v in views], Ks, rgbs, matrices, args,
                                          None if depth_scale is None else float(depth_scale))
        elif any(_is_array(v) for v in views):
            raise UsageError("several views: all files or all arrays, not both")
        else:
            d = _core.segment_views([_path(v, "input[{}]".format(k)) for k, v in enumerate(views)], files, matrices,
                                    args, "" if intrinsics is None else _path(intrinsics, "intrinsics"),
                                    None if depth_scale is None else float(depth_scale))
        return Scene(d)
    if poses is not None:
        raise UsageError("poses: for several views (give input as a list of views)")
    if _is_array(input):
        d = _core.segment_arrays(_np.asarray(input), args, None if K is None else _np.asarray(K, dtype=float),
                                 None if rgb is None else _np.asarray(rgb),
                                 None if depth_scale is None else float(depth_scale))
    else:
        d = _core.segment_file(_path(input, "input"), args, "" if intrinsics is None else _path(intrinsics, "intrinsics"),
                               "" if rgb is None else _path(rgb, "rgb"),
                               None if depth_scale is None else float(depth_scale))
    return Scene(d)


def load_depth(path, depth_scale=1000.0):
    """A depth image as an H x W float32 array in metres (0 = no reading); 16-bit images are
    divided by ``depth_scale`` (units per metre: 1000 = mm, TUM: 5000)."""
    return _core.load_depth(_path(path, "path"), float(depth_scale))


def load_rgb(path):
    """A colour image as an H x W x 3 uint8 array (R, G, B)."""
    return _core.load_rgb(_path(path, "path"))


def load_intrinsics(path):
    """The 3x3 camera matrix K (pixels) of a ROS camera_info or OpenCV calibration file."""
    return _core.load_intrinsics(_path(path, "path"))[0]


def load_points(path):
    """A PCD/PLY cloud (or a mesh's vertices) as float32 points in metres: N x 3, or
    H x W x 3 for an organized cloud (NaN where there is no reading)."""
    return _core.load_points(_path(path, "path"))
