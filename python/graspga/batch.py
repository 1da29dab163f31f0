"""graspga batch: plan every scene of a manifest, one JSON line per scene, on Dask.

    graspga batch MANIFEST --out results.jsonl                      # a local cluster on this machine's cores
    graspga batch MANIFEST --out results.jsonl --scheduler tcp://host:8786   # an existing Dask cluster

The manifest (docs/batch.md) is JSON Lines: an optional first line ``{"defaults": {...}}``,
then one scene per line: ``{"id": "glass_v0", "input": "scenes/glass_v0/depth.png",
"hand": "barrett", "options": {"seed": 1}}`` (plus ``intrinsics``, ``rgb``, ``depth_scale``);
paths are relative to the manifest's folder. ``options`` are ``graspga plan``'s by long name.

The output holds each scene once: only this process writes it, one whole line per finished
scene (result, or its error kind). A re-run skips the scenes already there (resume), and a
line cut short by a kill is dropped and redone. A worker that dies mid-scene loses nothing:
the scheduler runs the scene again on another worker.
"""

import argparse
import fcntl
import json
import logging
import os
import re
import signal
import socket
import statistics
import sys
import time

from . import manifest as _manifest

# Exit codes, as the CLI's (docs/cli.md).
EXIT_USAGE, EXIT_OUTPUT, EXIT_INTERRUPTED = 2, 7, 130


class BatchError(Exception):
    def __init__(self, message, code):
        super().__init__(message)
        self.code = code


# --- the task: one scene, on a worker ---------------------------------------------------------

_planners = {}


def _planner(hand, options):
    """Planners built once per worker for each (hand, options): the hand loads once."""
    import graspga
    key = json.dumps([hand, options], sort_keys=True)
    if key not in _planners:
        if len(_planners) > 64:
            _planners.clear()
        _planners[key] = graspga.Planner(hand=hand, **options)
    return _planners[key]


def scene_folder(save_dir, scene_id):
    """The folder of a scene's files under --save: its id, as a relative path of safe names."""
    parts = [re.sub(r"[^A-Za-z0-9._#+-]", "_", p) for p in scene_id.split("/")]
    parts = [p for p in parts if p not in ("", ".", "..")] or ["scene"]
    return os.path.join(save_dir, *parts)


_malloc_tuned = False


def _tune_malloc():
    """Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which turns off glibc's
    dynamic mmap threshold: every large buffer of a plan is then mapped and unmapped again.
    A fixed 32 MiB threshold (the dynamic one's ceiling) and a 64 MiB trim threshold give
    the allocation pattern of a plain process back (glibc only; elsewhere nothing)."""
    global _malloc_tuned
    if _malloc_tuned:
        return
    _malloc_tuned = True
    if os.environ.get("MALLOC_TRIM_THRESHOLD_") is None or os.environ.get("GRASPGA_KEEP_MALLOC"):
        return
    try:
        import ctypes
        libc = ctypes.CDLL(None)
        M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
        libc.mallopt(M_MMAP_THRESHOLD, 32 << 20)
        libc.mallopt(M_TRIM_THRESHOLD, 64 << 20)
    except (OSError, AttributeError):
        pass


def plan_scene(scene, save_dir=None):
    """Plans one manifest scene; returns its results line (JSON text, no newline). Every
    graspga error is a result (``status`` "error" with its kind), never an exception. With
    ``save_dir`` the plan's files (view.html, grasps.json, ...) go to its folder there."""
    import graspga
    _tune_malloc()
    t0 = time.perf_counter()
    line = {"id": scene["id"], "input": scene["input"], "hand": scene["hand"]}
    try:
        planner = _planner(scene["hand"], scene["options"])
        folder = scene_folder(save_dir, scene["id"]) if save_dir else None
        result = planner.plan(scene["input"], intrinsics=scene.get("intrinsics"), rgb=scene.get("rgb"),
                              depth_scale=scene.get("depth_scale"), out=folder)
        line["status"] = result.status
        line["result"] = result.as_dict()
        if folder:
            line["saved"] = folder
    except graspga.Error as e:
        line["status"] = "error"
        line["error"] = {"kind": e.kind, "exit_code": e.exit_code, "message": str(e)}
        if getattr(e, "result", None) is not None:
            line["result"] = e.result.as_dict()
    line["seconds"] = round(time.perf_counter() - t0, 4)
    line["worker"] = "{}:{}".format(socket.gethostname(), os.getpid())
    return json.dumps(line, separators=(",", ":"))


# --- the results file -------------------------------------------------------------------------

class ResultsFile:
    """The output: locked against a second batch, read for resume, appended line by line."""

    def __init__(self, path):
        self.path = path
        self.created = not os.path.exists(path)
        try:
            self.fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        except OSError as e:
            raise BatchError("{}: cannot open for writing ({})".format(path, e.strerror), EXIT_OUTPUT)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            raise BatchError("{}: another graspga batch is writing it".format(path), EXIT_OUTPUT)
        self.done = {}
        self.dropped_partial = False
        self._read()
        self._last_sync = time.monotonic()

    def _read(self):
        size = os.fstat(self.fd).st_size
        data = os.pread(self.fd, size, 0) if size else b""
        end = data.rfind(b"\n") + 1
        if end < len(data):  # a line cut short by a kill: ours, not finished; redo that scene
            os.ftruncate(self.fd, end)
            self.dropped_partial = True
        for number, raw in enumerate(data[:end].splitlines(), 1):
            try:
                rec = json.loads(raw)
                ok = isinstance(rec, dict) and isinstance(rec.get("id"), str) and "status" in rec
            except ValueError:
                ok = False
            if not ok:
                raise BatchError("{}:{}: not a graspga batch results line (expected a JSON object with id and "
                                 "status); refusing to append to a file graspga did not write".format(
                                     self.path, number), EXIT_OUTPUT)
            self.done[rec["id"]] = rec

    def append(self, line):
        data = (line + "\n").encode()
        written = os.write(self.fd, data)  # one write of a whole line (O_APPEND)
        if written != len(data):
            raise BatchError("{}: short write ({} of {} bytes): disk full?".format(self.path, written, len(data)),
                             EXIT_OUTPUT)
        if time.monotonic() - self._last_sync > 2.0:
            os.fsync(self.fd)
            self._last_sync = time.monotonic()

    def close(self):
        try:
            os.fsync(self.fd)
            empty = os.fstat(self.fd).st_size == 0
        finally:
            os.close(self.fd)
        if self.created and empty:  # nothing written (e.g. the scheduler was not reached): leave nothing
            os.unlink(self.path)


# --- progress ---------------------------------------------------------------------------------

def _describe(rec):
    if rec["status"] == "error":
        return "error ({})".format(rec["error"]["kind"])
    result = rec.get("result", {})
    grasps = result.get("pregrasps", [])
    text = rec["status"]
    if grasps:
        closed = grasps[0]["closed_grasp"]
        text += "  Q {:.1f} mm  {}".format(grasps[0]["q_mm"], "eps {:.3f}".format(closed["epsilon"])
                                           if closed["force_closure"] else "no force closure")
    warnings = result.get("warnings", [])
    if warnings:  # the plan's doubts, as the CLI prints them: here the first, the rest in the line
        text += "  warning: {}{}".format(warnings[0], " (+{} more)".format(len(warnings) - 1)
                                         if len(warnings) > 1 else "")
    return text


class Progress:
    def __init__(self, total, already, quiet):
        self.total, self.already, self.quiet = total, already, quiet
        self.count = 0
        self.t0 = time.monotonic()

    def scene(self, rec):
        self.count += 1
        if self.quiet:
            return
        elapsed = time.monotonic() - self.t0
        rate = self.count / elapsed if elapsed > 0 else 0
        left = (self.total - self.count) / rate if rate > 0 else 0
        print("graspga batch: [{:>{w}}/{}] {}  {}  {:.1f} s  ({:.1f} scenes/min, {:.0f} s left)".format(
            self.already + self.count, self.already + self.total, rec["id"], _describe(rec), rec.get("seconds", 0),
            60 * rate, left, w=len(str(self.already + self.total))), file=sys.stderr, flush=True)


def summary(records, wall_s, workers):
    """The closing lines: counts by status and error kind, throughput, the batch's overhead."""
    by = {}
    for r in records:
        key = r["status"] if r["status"] != "error" else "error: " + r["error"]["kind"]
        by[key] = by.get(key, 0) + 1
    seconds = [r.get("seconds", 0.0) for r in records]
    n = len(records)
    lines = ["{} scenes in {:.1f} s ({:.1f} scenes/min) on {} workers: {}".format(
        n, wall_s, 60 * n / wall_s if wall_s > 0 else 0, workers,
        ", ".join("{} {}".format(v, k) for k, v in sorted(by.items())))]
    if n:
        doubted = sum(1 for r in records if r.get("result", {}).get("warnings"))
        lines.append("median plan {:.2f} s; {} scene(s) with warnings (in their lines)".format(
            statistics.median(seconds), doubted))
    written = sorted(r["written_at"] for r in records if "written_at" in r)
    if len(written) > 2 * workers:  # the steady state, start-up and the last scenes left out
        median = statistics.median(seconds)
        overhead = max(0.0, (written[-1] - written[0]) * workers / (len(written) - 1) - statistics.mean(seconds))
        lines[-1] += "; batch overhead {:.3f} s a scene ({:.1f}% of the median plan: scheduling, transfer, " \
                     "writing, idle workers)".format(overhead, 100 * overhead / median if median > 0 else 0)
    return lines


# --- the run ----------------------------------------------------------------------------------

def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run(args):
    scenes = _manifest.read_manifest(args.manifest, threads_per_scene=args.threads_per_scene)
    if os.path.abspath(args.out) == os.path.abspath(args.manifest):
        raise BatchError("--out {} is the manifest".format(args.out), EXIT_OUTPUT)
    out = ResultsFile(args.out)
    try:
        todo = [s for s in scenes if s["id"] not in out.done]
        say = (lambda m: None) if args.quiet else (lambda m: print("graspga batch: " + m, file=sys.stderr,
                                                                     flush=True))
        if out.dropped_partial:
            say("dropped a partial last line of {} (an interrupted write); that scene runs again".format(args.out))
        if out.done:
            say("{} of the {} scenes are already in {}: resuming with {}".format(
                len(scenes) - len(todo), len(scenes), args.out, len(todo)))
        if not todo:
            say("nothing to do")
            return 0
        signal.signal(signal.SIGTERM, _interrupt)
        t0 = time.monotonic()
        records = []
        progress = Progress(len(todo), len(scenes) - len(todo), args.quiet)
        try:
            workers = _run_dask(todo, args, out, records, progress, say)
        except KeyboardInterrupt:
            say("interrupted: {} scenes of {} are in {}; the same command resumes".format(
                len(out.done) + len(records), len(scenes), args.out))
            return EXIT_INTERRUPTED
        for line in summary(records, time.monotonic() - t0, workers):
            say(line)
        return 0
    finally:
        out.close()


def _run_dask(todo, args, out, records, progress, say):
    """Sends each scene to the cluster's workers; writes each result as it comes."""
    import dask
    from distributed import Client, LocalCluster, as_completed
    from distributed.scheduler import KilledWorker
    cluster = None
    # A local cluster's workers (the setting travels with the workers it spawns) run without
    # the statistical profiler, which samples the task thread every 10 ms.
    with dask.config.set({"distributed.scheduler.allowed-failures": args.retries,
                          "distributed.worker.profile.enabled": False}):
        if args.scheduler:
            try:
                client = Client(args.scheduler, timeout=args.connect_timeout)
            except (OSError, TimeoutError, ValueError) as e:
                raise BatchError("cannot reach the Dask scheduler at {} within {:g} s ({}: {})".format(
                    args.scheduler, args.connect_timeout, type(e).__name__, e), EXIT_USAGE)
        else:
            workers = args.workers or os.cpu_count() or 1
            say("starting a local Dask cluster: {} worker processes, 1 thread each".format(workers))
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR)
            client = Client(cluster)
        try:
            n_workers = len(client.scheduler_info().get("workers", {})) or (args.workers or 1)
            if args.scheduler:
                say("connected to {} ({} workers)".format(args.scheduler, n_workers))
            # Keys from the scene ids: a scene resubmitted by a second client is the same task.
            save_dir = os.path.abspath(args.save) if args.save else None
            futures = client.map(plan_scene, todo, save_dir=save_dir, key=["graspga-scene-" + s["id"] for s in todo],
                                 pure=False)
            by_key = {f.key: s for f, s in zip(futures, todo)}
            for future in as_completed(futures):
                scene = by_key[future.key]
                try:
                    line = future.result()
                except KilledWorker as e:
                    line = json.dumps({"id": scene["id"], "input": scene["input"], "hand": scene["hand"],
                                       "status": "error",
                                       "error": {"kind": "worker_died", "exit_code": 1,
                                                 "message": "every worker that ran this scene died ({} tries): "
                                                            "{}".format(args.retries + 1, e)}},
                                      separators=(",", ":"))
                except Exception as e:  # a bug in the task, not a graspga error: record it, go on
                    line = json.dumps({"id": scene["id"], "input": scene["input"], "hand": scene["hand"],
                                       "status": "error",
                                       "error": {"kind": "internal", "exit_code": 1,
                                                 "message": "{}: {}".format(type(e).__name__, e)}},
                                      separators=(",", ":"))
                future.release()
                rec = json.loads(line)
                if rec["id"] in out.done:
                    continue
                rec["written_at"] = round(time.time(), 3)  # unix seconds, when this line was written
                line = line[:-1] + ',"written_at":{}}}'.format(rec["written_at"])
                out.append(line)
                out.done[rec["id"]] = True
                records.append(rec)
                progress.scene(rec)
            return n_workers
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


def add_arguments(p):
    p.add_argument("manifest", help="the scenes: JSON Lines (docs/batch.md), e.g. from `graspga manifest`")
    p.add_argument("--out", required=True, help="results, one JSON line per scene (appended; a re-run resumes)")
    p.add_argument("--save", metavar="DIR",
                   help="also write each scene's files (view.html, grasps.json, overlay.png, ...) into DIR/ID/ "
                        "(on the workers: a folder they all reach)")
    p.add_argument("--scheduler", help="a Dask scheduler's address (tcp://host:8786); default: a local cluster")
    p.add_argument("--workers", type=int, default=0,
                   help="local cluster: worker processes (default: this machine's cores)")
    p.add_argument("--threads-per-scene", type=int, default=1,
                   help="planner threads per scene, where the manifest does not say (default 1: one scene a core)")
    p.add_argument("--retries", type=int, default=3,
                   help="how many workers may die running one scene before it is recorded as an error (default 3)")
    p.add_argument("--connect-timeout", type=float, default=30.0, help="seconds to reach --scheduler")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress, no summary")


def main(argv=None):
    p = argparse.ArgumentParser(prog="graspga batch", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(p)
    args = p.parse_args(argv)
    if args.workers < 0 or args.workers > 4096:
        p.error("--workers must be 0 (all cores) to 4096")
    if args.threads_per_scene < 0 or args.threads_per_scene > 1024:
        p.error("--threads-per-scene must be 0 (all cores) to 1024")
    if args.retries < 0 or args.retries > 100:
        p.error("--retries must be 0 to 100")
    try:
        return run(args)
    except (BatchError, _manifest.ManifestError) as e:
        print("graspga batch: error: {}".format(e), file=sys.stderr)
        return e.code


if __name__ == "__main__":
    sys.exit(main())
