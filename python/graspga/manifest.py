"""Batch manifests: reading them (for graspga batch) and building them from folders of data.

    graspga manifest DATA_DIR --out manifest.jsonl                 # depth images, clouds, meshes found in DATA_DIR
    graspga manifest ycb/ --views 3 --scenes scenes/ --out m.jsonl  # meshes rendered into 3 table-top views each

A manifest is JSON Lines (docs/batch.md). Its first line may be ``{"defaults": {...}}``
(``hand``, ``options``, ``depth_scale``, ``intrinsics`` for every scene); then one scene a
line with ``input`` (required), ``id`` (default: the input's path), ``hand``, ``options``
(``graspga plan``'s options by long name), ``intrinsics``, ``rgb``, ``depth_scale``.
Relative paths are relative to the manifest's folder. Lines that are empty or start with
``#`` are skipped.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys

SCENE_KEYS = {"id", "input", "hand", "options", "intrinsics", "rgb", "depth_scale"}
DEFAULT_KEYS = {"hand", "options", "intrinsics", "depth_scale"}
DEPTH_EXT = {".png", ".tif", ".tiff", ".exr"}
CLOUD_EXT = {".pcd", ".ply"}
MESH_EXT = {".obj", ".stl"}
EXIT_USAGE, EXIT_BAD_INPUT, EXIT_OUTPUT = 2, 3, 7
MAX_SCENES = 10_000_000


class ManifestError(Exception):
    def __init__(self, message, code=EXIT_BAD_INPUT):
        super().__init__(message)
        self.code = code


def _resolve(base, path, where, key):
    if not isinstance(path, str) or not path:
        raise ManifestError("{}: {} must be a non-empty path string".format(where, key))
    return os.path.normpath(os.path.join(base, path))


def _scene(raw, defaults, base, where, threads_per_scene):
    if not isinstance(raw, dict):
        raise ManifestError("{}: expected a JSON object (a scene), found {}".format(where, type(raw).__name__))
    unknown = set(raw) - SCENE_KEYS
    if unknown:
        raise ManifestError("{}: unknown key(s) {} (a scene has {})".format(
            where, ", ".join(sorted(unknown)), ", ".join(sorted(SCENE_KEYS))))
    if "input" not in raw:
        raise ManifestError("{}: a scene needs \"input\" (a depth image, cloud or mesh)".format(where))
    options = dict(defaults.get("options", {}))
    scene_options = raw.get("options", {})
    if not isinstance(scene_options, dict):
        raise ManifestError("{}: options must be an object of graspga plan options".format(where))
    options.update(scene_options)
    for k, v in options.items():
        if not isinstance(v, (str, int, float, bool, list)) or k in ("out", "print_config", "quiet"):
            raise ManifestError("{}: option {!r} cannot be set in a manifest".format(where, k))
    if threads_per_scene is not None and "threads" not in options:
        options["threads"] = threads_per_scene
    scene = {"input": _resolve(base, raw["input"], where, "input"),
             "hand": raw.get("hand", defaults.get("hand", "barrett")), "options": options}
    if not isinstance(scene["hand"], str):
        raise ManifestError("{}: hand must be a name or a path".format(where))
    if scene["hand"].endswith((".yaml", ".yml")):
        scene["hand"] = _resolve(base, scene["hand"], where, "hand")
    for key in ("intrinsics", "rgb"):
        value = raw.get(key, defaults.get(key) if key != "rgb" else None)
        if value is not None:
            scene[key] = _resolve(base, value, where, key)
    depth_scale = raw.get("depth_scale", defaults.get("depth_scale"))
    if depth_scale is not None:
        if isinstance(depth_scale, bool) or not isinstance(depth_scale, (int, float)) or not depth_scale > 0:
            raise ManifestError("{}: depth_scale must be a number > 0 (units per metre)".format(where))
        scene["depth_scale"] = float(depth_scale)
    scene_id = raw.get("id", os.path.relpath(scene["input"], base))
    if not isinstance(scene_id, str) or not scene_id or "\n" in scene_id:
        raise ManifestError("{}: id must be a non-empty string on one line".format(where))
    scene["id"] = scene_id
    return scene


def read_manifest(path, threads_per_scene=None):
    """The scenes of a manifest (.jsonl; or .json: {"defaults": ..., "scenes": [...]}), paths
    made absolute, defaults applied, ids unique. Raises ManifestError naming the line."""
    try:
        with open(path, "rb") as f:
            data = f.read(1 << 30)
    except OSError as e:
        raise ManifestError("{}: cannot read the manifest ({})".format(path, e.strerror))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ManifestError("{}: not UTF-8 text (byte {})".format(path, e.start))
    base = os.path.dirname(os.path.abspath(path))
    entries = []  # (where, object)
    if path.endswith(".json"):
        try:
            doc = json.loads(text)
        except ValueError as e:
            raise ManifestError("{}: not JSON ({})".format(path, e))
        if not isinstance(doc, dict) or not isinstance(doc.get("scenes"), list):
            raise ManifestError("{}: expected {{\"defaults\": {{...}}, \"scenes\": [...]}}".format(path))
        defaults = doc.get("defaults", {})
        entries = [("{}: scenes[{}]".format(path, i), s) for i, s in enumerate(doc["scenes"])]
    else:
        defaults = {}
        for number, line in enumerate(text.splitlines(), 1):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            where = "{}:{}".format(path, number)
            try:
                obj = json.loads(line)
            except ValueError as e:
                raise ManifestError("{}: not a JSON object ({})".format(where, e))
            if isinstance(obj, dict) and "defaults" in obj and not entries:
                if set(obj) != {"defaults"}:
                    raise ManifestError("{}: a defaults line has only \"defaults\"".format(where))
                defaults = obj["defaults"]
                continue
            entries.append((where, obj))
            if len(entries) > MAX_SCENES:
                raise ManifestError("{}: more than {} scenes".format(path, MAX_SCENES))
    if not isinstance(defaults, dict) or set(defaults) - DEFAULT_KEYS:
        raise ManifestError("{}: defaults may set {} only".format(path, ", ".join(sorted(DEFAULT_KEYS))))
    scenes, seen = [], {}
    for where, raw in entries:
        s = _scene(raw, defaults, base, where, threads_per_scene)
        if s["id"] in seen:
            raise ManifestError("{}: id {!r} is also the id at {} (ids must be unique: the results file "
                                "holds each scene once)".format(where, s["id"], seen[s["id"]]))
        seen[s["id"]] = where
        scenes.append(s)
    if not scenes:
        raise ManifestError("{}: no scenes".format(path))
    return scenes


# --- building manifests from folders ----------------------------------------------------------

def _is_depth_image(path):
    name = os.path.basename(path).lower()
    parent = os.path.basename(os.path.dirname(path)).lower()
    return os.path.splitext(name)[1] in DEPTH_EXT and (name.startswith("depth") or parent == "depth")


def _intrinsics_for(path):
    """camera_info.yaml beside the image, or beside its depth/ folder (the TUM layout)."""
    here = os.path.dirname(path)
    for d in (here, os.path.dirname(here)):
        for name in ("camera_info.yaml", "camera_info.yml", "intrinsics.yaml"):
            if os.path.isfile(os.path.join(d, name)):
                return os.path.join(d, name)
    return None


def find_inputs(folders):
    """(kind, path, folder) of the inputs under the folders, sorted: depth images (named depth* or in a
    depth/ folder), clouds (.pcd, .ply), meshes (.obj, .stl)."""
    found = []
    for top in folders:
        if os.path.isfile(top):
            walk = [(os.path.dirname(top), [], [os.path.basename(top)])]
        elif os.path.isdir(top):
            walk = os.walk(top)
        else:
            raise ManifestError("{}: no such file or folder".format(top), EXIT_BAD_INPUT)
        for d, dirs, files in walk:
            dirs.sort()
            for name in sorted(files):
                p = os.path.join(d, name)
                ext = os.path.splitext(name)[1].lower()
                root = top if os.path.isdir(top) else os.path.dirname(top)
                if _is_depth_image(p):
                    found.append(("depth", p, root))
                elif ext in CLOUD_EXT and not name.startswith(("object_", "labels", "scene")):
                    found.append(("cloud", p, root))
                elif ext in MESH_EXT and not name.startswith("object_"):
                    found.append(("mesh", p, root))
    return found


def _render_views(meshes, views, scenes_dir, seed, make_scenes):
    """Renders `views` table-top views of each mesh with graspga-make-scenes; their depth images."""
    out = []
    for mesh in meshes:
        cmd = [make_scenes, "--mesh", mesh, "--views", str(views), "--seed", str(seed), "--out", scenes_dir,
               "--no-pcd"]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise ManifestError("{}: graspga-make-scenes failed: {}".format(mesh, r.stderr.strip()), r.returncode)
        for line in r.stdout.splitlines():
            if line.startswith("wrote "):
                out.append(os.path.join(line[len("wrote "):], "depth.png"))
    return out


def build(args):
    inputs = find_inputs(args.folders)
    meshes = [p for k, p, _ in inputs if k == "mesh"]
    others = [(k, p, top) for k, p, top in inputs if k != "mesh"]
    if args.views:
        make_scenes = args.make_scenes or os.environ.get("GRASPGA_MAKE_SCENES") or shutil.which("graspga-make-scenes") or os.path.join(
            os.path.dirname(os.path.abspath(sys.argv[0])), "graspga-make-scenes")
        if not os.path.exists(make_scenes):
            raise ManifestError("--views needs graspga-make-scenes (give --make-scenes PATH)", EXIT_USAGE)
        scenes_dir = args.scenes or os.path.join(os.path.dirname(os.path.abspath(args.out)), "scenes")
        others += [("depth", p, scenes_dir)
                   for p in _render_views(meshes, args.views, scenes_dir, args.seeds[0], make_scenes)]
    else:
        others += [(k, p, top) for k, p, top in inputs if k == "mesh"]
    base = os.path.dirname(os.path.abspath(args.out))
    lines = []
    options = {}
    for kv in args.option or []:
        if "=" not in kv:
            raise ManifestError("--option {!r}: expected NAME=VALUE".format(kv), EXIT_USAGE)
        k, v = kv.split("=", 1)
        options[k.replace("-", "_")] = _value(v)
    defaults = {"hand": args.hand}
    if args.depth_scale is not None:
        defaults["depth_scale"] = args.depth_scale
    if options:
        defaults["options"] = options
    lines.append(json.dumps({"defaults": defaults}))
    skipped = []
    for kind, p, top in sorted(others, key=lambda kp: kp[1]):
        rel = os.path.relpath(p, base)
        entry = {"input": rel}
        if kind == "depth":
            k = _intrinsics_for(p)
            if k is None and not args.intrinsics:
                skipped.append(p)
                continue
            if k is not None and os.path.dirname(k) != os.path.dirname(p):
                entry["intrinsics"] = os.path.relpath(k, base)
            elif args.intrinsics:
                entry["intrinsics"] = os.path.relpath(os.path.abspath(args.intrinsics), base)
        name = os.path.splitext(os.path.relpath(p, top))[0].replace(os.sep, "/")
        if len(args.folders) > 1 and top != (args.scenes or ""):
            name = os.path.basename(os.path.normpath(top)) + "/" + name
        for seed in args.seeds:
            e = dict(entry, id=name if len(args.seeds) == 1 else "{}#seed{}".format(name, seed))
            e["options"] = {"seed": seed}
            lines.append(json.dumps(e))
    if len(lines) == 1:
        raise ManifestError("no depth image (with camera_info.yaml), cloud or mesh found in {}".format(
            ", ".join(args.folders)), EXIT_BAD_INPUT)
    if os.path.exists(args.out) and not args.force:
        raise ManifestError("{}: exists (give --force to replace it)".format(args.out), EXIT_OUTPUT)
    tmp = "{}.partial-{}".format(args.out, os.getpid())
    try:
        with open(tmp, "w") as f:
            f.write("\n".join(lines) + "\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, args.out)
    except OSError as e:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise ManifestError("{}: cannot write ({})".format(args.out, e.strerror), EXIT_OUTPUT)
    print("graspga manifest: {} scenes written to {}".format(len(lines) - 1, args.out), file=sys.stderr)
    for p in skipped:
        print("graspga manifest: warning: {}: a depth image without camera_info.yaml beside it (give "
              "--intrinsics); left out".format(p), file=sys.stderr)
    return 0


def _value(text):
    try:
        return json.loads(text)
    except ValueError:
        return text


def main(argv=None):
    p = argparse.ArgumentParser(prog="graspga manifest", description=__doc__.split("\n\n")[0])
    p.add_argument("folders", nargs="+", help="folders (or files) of depth images, clouds and meshes")
    p.add_argument("--out", required=True, help="the manifest to write (.jsonl)")
    p.add_argument("--hand", default="barrett", help="the hand of every scene (default barrett)")
    p.add_argument("--seeds", default="1", help="planner seeds, one scene each: 1,2,3 (default 1)")
    p.add_argument("--option", action="append", metavar="NAME=VALUE",
                   help="a graspga plan option for every scene, e.g. --option evaluations=20000 (repeatable)")
    p.add_argument("--intrinsics", help="camera_info.yaml for depth images that have none beside them")
    p.add_argument("--depth-scale", type=float,
                   help="16-bit depth units per metre of every depth image (default 1000 = mm; TUM RGB-D: 5000)")
    p.add_argument("--views", type=int, default=0,
                   help="render this many table-top views of each mesh (graspga-make-scenes) instead of planning "
                        "on the mesh itself")
    p.add_argument("--scenes", help="with --views: where the views go (default: scenes/ beside --out)")
    p.add_argument("--make-scenes", help="with --views: the graspga-make-scenes program")
    p.add_argument("--force", action="store_true", help="replace --out if it exists")
    args = p.parse_args(argv)
    try:
        args.seeds = [int(s) for s in args.seeds.split(",")]
        if any(s < 0 for s in args.seeds):
            raise ValueError
    except ValueError:
        p.error("--seeds: expected non-negative integers separated by commas")
    if args.depth_scale is not None and not (0 < args.depth_scale < 1e9):
        p.error("--depth-scale must be > 0 (units per metre)")
    if args.views < 0 or args.views > 1000:
        p.error("--views must be 0 to 1000")
    try:
        return build(args)
    except ManifestError as e:
        print("graspga manifest: error: {}".format(e), file=sys.stderr)
        return e.code


if __name__ == "__main__":
    sys.exit(main())
