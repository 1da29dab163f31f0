"""graspga batch on Dask: a scheduler and 2 worker processes on the loopback address, a
20-scene manifest; every scene once, with a worker killed mid-run, and after an interrupt."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import GLASS, GRASPGA, MIXED

SCENES = 20
OPTIONS = {"evaluations": 3000}


def write_manifest(path, n=SCENES, extra=None):
    lines = [json.dumps({"defaults": {"hand": "barrett", "options": OPTIONS}})]
    for k in range(n):
        sample = GLASS if k % 2 == 0 else MIXED
        lines.append(json.dumps({"id": "scene-{:02d}".format(k),
                                 "input": os.path.relpath(os.path.join(sample, "depth.png"), os.path.dirname(path)),
                                 "options": {"seed": k + 1}}))
    lines += extra or []
    path.write_text("\n".join(lines) + "\n")
    return path


def read_results(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.endswith("\n")]


def wait_for_lines(path, n, proc, timeout=300):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if len(read_results(path)) >= n:
            return
        if proc.poll() is not None:
            raise AssertionError("the batch ended early ({}): {}".format(proc.returncode, proc.stderr.read()))
        time.sleep(0.05)
    raise AssertionError("no {} lines in {} s".format(n, timeout))


def assert_each_scene_once(path):
    ids = [r["id"] for r in read_results(path)]
    assert sorted(ids) == ["scene-{:02d}".format(k) for k in range(SCENES)], ids
    for r in read_results(path):
        assert r["status"] in ("holds", "weak", "none_hold"), r.get("error")
        assert r["result"]["schema"] == "graspga.grasps/1"


class Cluster:
    """dask-scheduler and dask-worker processes (no nanny: a killed worker stays dead)."""

    def __init__(self, tmp_path, workers=2):
        self.file = tmp_path / "scheduler.json"
        env = dict(os.environ)
        self.scheduler = subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(self.file)],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        t0 = time.time()
        while not self.file.exists() or not self.file.read_text().strip():
            assert time.time() - t0 < 60, "the scheduler did not start"
            time.sleep(0.1)
        self.address = json.loads(self.file.read_text())["address"]
        self.workers = [subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file", str(self.file),
             "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env) for _ in range(workers)]
        from distributed import Client
        with Client(self.address, timeout=60) as c:
            c.wait_for_workers(workers, timeout=60)

    def close(self):
        for p in self.workers + [self.scheduler]:
            if p.poll() is None:
                p.terminate()
        for p in self.workers + [self.scheduler]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


def batch(*args, **kw):
    return subprocess.Popen([GRASPGA, "batch", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kw)


def test_every_scene_once_on_a_cluster(tmp_path, cluster):
    manifest = write_manifest(tmp_path / "manifest.jsonl")
    out = tmp_path / "results.jsonl"
    p = batch(str(manifest), "--out", str(out), "--scheduler", cluster.address)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    assert_each_scene_once(out)
    assert "20 scenes in" in err and "scenes/min" in err
    workers = {r["worker"] for r in read_results(out)}
    assert len(workers) == 2  # both workers planned
    # A re-run has nothing to do and writes nothing.
    before = out.read_bytes()
    p = batch(str(manifest), "--out", str(out), "--scheduler", cluster.address)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 0 and "nothing to do" in err
    assert out.read_bytes() == before


def test_a_worker_killed_mid_run_loses_nothing(tmp_path, cluster):
    manifest = write_manifest(tmp_path / "manifest.jsonl")
    out = tmp_path / "results.jsonl"
    p = batch(str(manifest), "--out", str(out), "--scheduler", cluster.address)
    wait_for_lines(out, 4, p)
    cluster.workers[0].send_signal(signal.SIGKILL)  # mid-scene: both workers are busy
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    assert_each_scene_once(out)
    assert cluster.workers[0].poll() is not None


def test_resume_after_an_interrupt_and_a_kill(tmp_path, cluster):
    manifest = write_manifest(tmp_path / "manifest.jsonl")
    out = tmp_path / "results.jsonl"
    # Interrupted (Ctrl-C) with a local cluster of its own.
    p = batch(str(manifest), "--out", str(out), "--workers", "2")
    wait_for_lines(out, 3, p)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130 and "resumes" in err, err
    first = len(read_results(out))
    assert 3 <= first < SCENES
    # Killed outright while on the cluster, then a line cut short as a kill mid-write leaves it.
    p = batch(str(manifest), "--out", str(out), "--scheduler", cluster.address)
    wait_for_lines(out, first + 2, p)
    p.kill()
    p.wait()
    with open(out, "a") as f:
        f.write('{"id": "scene-19", "status": "hol')
    p = batch(str(manifest), "--out", str(out), "--scheduler", cluster.address)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    assert "partial last line" in err and "resuming" in err
    assert_each_scene_once(out)


def test_bad_manifests_and_outputs(tmp_path):
    out = tmp_path / "results.jsonl"
    cases = [
        ("not json\n", "not a JSON object"),
        ('{"input": "a.png", "colour": 1}\n', "unknown key"),
        ('{"id": "a", "input": "a.png"}\n{"id": "a", "input": "b.png"}\n', "ids must be unique"),
        ('{"id": "a"}\n', "needs \"input\""),
        ('{"defaults": {"speed": 1}}\n{"input": "a.png"}\n', "defaults may set"),
        ("", "no scenes"),
    ]
    for k, (text, message) in enumerate(cases):
        m = tmp_path / "m{}.jsonl".format(k)
        m.write_text(text)
        p = batch(str(m), "--out", str(out))
        _, err = p.communicate(timeout=60)
        assert p.returncode == 3 and message in err and "m{}.jsonl".format(k) in err, (text, err)
    assert not out.exists() or out.read_text() == ""
    # A results file that graspga did not write is never appended to.
    manifest = write_manifest(tmp_path / "manifest.jsonl", n=2)
    foreign = tmp_path / "notes.jsonl"
    foreign.write_text("my notes\n")
    p = batch(str(manifest), "--out", str(foreign))
    _, err = p.communicate(timeout=60)
    assert p.returncode == 7 and "did not write" in err
    assert foreign.read_text() == "my notes\n"
    # A scene whose input fails is a line with its error kind, and the others still run.
    manifest = write_manifest(tmp_path / "m-err.jsonl", n=1,
                              extra=[json.dumps({"id": "missing", "input": "missing/depth.png"})])
    p = batch(str(manifest), "--out", str(tmp_path / "r2.jsonl"), "--workers", "1", "--save", str(tmp_path / "files"))
    _, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    by_id = {r["id"]: r for r in read_results(tmp_path / "r2.jsonl")}
    assert by_id["missing"]["status"] == "error" and by_id["missing"]["error"]["kind"] == "bad_input"
    assert by_id["scene-00"]["status"] in ("holds", "weak", "none_hold")
    # --save: the CLI's files of each planned scene, in a folder named after its id.
    assert by_id["scene-00"]["saved"] == str(tmp_path / "files" / "scene-00")
    for name in ("grasps.json", "view.html", "overlay.png", "scene.ply"):
        assert (tmp_path / "files" / "scene-00" / name).is_file(), name
    assert not (tmp_path / "files" / "missing" / "grasps.json").exists()


def test_manifest_builder(tmp_path):
    out = tmp_path / "manifest.jsonl"
    r = subprocess.run([GRASPGA, "manifest", os.path.dirname(GLASS), "--out", str(out), "--seeds", "1,2"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert lines[0] == {"defaults": {"hand": "barrett"}}
    ids = sorted(x["id"] for x in lines[1:])
    assert ids == ["glass/depth#seed1", "glass/depth#seed2", "mixed/depth#seed1", "mixed/depth#seed2"]
    # Never over an existing file.
    r = subprocess.run([GRASPGA, "manifest", os.path.dirname(GLASS), "--out", str(out)], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    assert r.returncode == 7 and "exists" in r.stderr


@pytest.mark.skipif(not os.path.isdir(os.path.join(os.path.dirname(GLASS), "..", "..", "..", "shared", "data", "ycb")),
                    reason="../shared/data/ycb not present")
def test_manifest_of_meshes_with_generated_views(tmp_path):
    ycb = os.path.join(os.path.dirname(GLASS), "..", "..", "..", "shared", "data", "ycb")
    out = tmp_path / "m.jsonl"
    r = subprocess.run([GRASPGA, "manifest", ycb, "--views", "2", "--scenes", str(tmp_path / "scenes"), "--out",
                        str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert r.returncode == 0, r.stderr
    scenes = [json.loads(x) for x in out.read_text().splitlines()[1:]]
    assert len(scenes) == 4  # 2 meshes x 2 views
    for s in scenes:
        assert os.path.isfile(os.path.join(tmp_path, s["input"])) and s["input"].endswith("depth.png")
    # Without --views the meshes themselves are the inputs.
    r = subprocess.run([GRASPGA, "manifest", ycb, "--out", str(tmp_path / "m2.jsonl")], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    assert r.returncode == 0, r.stderr
    assert all(json.loads(x)["input"].endswith(".obj") for x in (tmp_path / "m2.jsonl").read_text().splitlines()[1:])
