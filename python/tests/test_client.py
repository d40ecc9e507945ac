"""The Python client against a real daemon: each call answers what the JSON-RPC method does."""

import importlib.util
import json
import os
import subprocess

import pytest

from grainstorm import Client, JobFailed, RpcError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def tiny_scene(seed=1, steps=2000, every=100):
    return {"version": 1, "name": f"tiny-{seed}", "seed": seed,
            "box": {"x": 4, "y": 4, "sides": "periodic"}, "grains": {"count": 20},
            "effects": {"gravity": {"g": 1}, "splash_floor": {"v0": 2.7},
                        "field": {"levitation_charge": 50}, "charging": {"rule": "share"}},
            "run": {"steps": steps, "warmup_steps": steps // 4},
            "output": {"every": every, "histogram_bins": 8}}


def local_frames(scene, tmp_path):
    """`grainstorm run` of the same scene: the frames the daemon must reproduce bit for bit."""
    cli = os.environ.get("GRAINSTORM_CLI", os.path.join(ROOT, "build/release/client/grainstorm"))
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    out = subprocess.run([cli, "run", str(path), "--json"], check=True, capture_output=True,
                         text=True).stdout.splitlines()
    lines = [json.loads(line) for line in out]
    return [line for line in lines if "summary" not in line]


def test_submit_watch_and_result_equal_a_local_run(daemon, tmp_path):
    scene = tiny_scene(3)
    with Client(daemon) as c:
        job = c.submit(scene)
        assert job["created"] and job["state"] in ("queued", "running")
        frames = list(c.watch(job["id"]))
        assert frames == local_frames(scene, tmp_path)
        assert [f["seq"] for f in frames] == list(range(20))
        result = c.result(job["id"])
        assert result["state"] == "succeeded"
        assert result["summary"]["steps"] == 2000
        assert c.status(job["id"])["progress"]["frames"] == 20


def test_watch_from_a_seq_replays_the_rest(daemon):
    with Client(daemon) as c:
        job_id = c.submit(tiny_scene(4))["id"]
        everything = list(c.watch(job_id))
        assert list(c.watch(job_id, from_seq=15)) == everything[15:]


def test_list_follows_the_pages_and_filters_by_state(daemon):
    with Client(daemon) as c:
        ids = [c.submit(tiny_scene(s, steps=400))["id"] for s in range(5)]
        for job_id in ids:
            list(c.watch(job_id))
        listed = c.list()
        assert [j["id"] for j in listed] == ids[::-1]
        assert [j["id"] for j in c.list(limit=2)] == ids[::-1][:2]
        assert {j["id"] for j in c.list(state="succeeded")} == set(ids)
        assert c.list(state="running") == []


def test_cancel_says_whether_it_stopped_the_job(daemon):
    with Client(daemon) as c:
        running = c.submit(tiny_scene(5, steps=20_000_000, every=1000))["id"]
        queued = c.submit(tiny_scene(6))["id"]
        answer = c.cancel(queued)
        assert answer["cancel_requested"] and answer["state"] == "cancelled"
        assert c.cancel(running)["cancel_requested"]
        with pytest.raises(JobFailed) as failed:
            list(c.watch(running, check=True))
        assert failed.value.state == "cancelled"
        assert not c.cancel(running)["cancel_requested"]


def test_errors_carry_the_code_and_the_json_path(daemon):
    with Client(daemon) as c:
        with pytest.raises(RpcError) as unknown:
            c.status("no-such-job")
        assert unknown.value.code == -32001 and unknown.value.path == "/id"
        bad = tiny_scene()
        bad["grains"]["count"] = -3
        with pytest.raises(RpcError) as invalid:
            c.validate(bad)
        assert invalid.value.code == -32602 and invalid.value.path == "/scene/grains/count"
        job_id = c.submit(tiny_scene(7, steps=20_000_000, every=1000))["id"]
        with pytest.raises(RpcError) as early:
            c.result(job_id)
        assert early.value.code == -32005
        c.cancel(job_id)
        assert c.info()["name"] == "grainstormd"


def test_a_client_chosen_id_makes_submit_idempotent(daemon):
    with Client(daemon) as c:
        first = c.submit(tiny_scene(8), id="bed-a")
        again = c.submit(tiny_scene(8), id="bed-a")
        assert first["created"] and not again["created"] and again["id"] == "bed-a"
        with pytest.raises(RpcError) as conflict:
            c.submit(tiny_scene(9), id="bed-a")
        assert conflict.value.code == -32006


@pytest.mark.skipif(importlib.util.find_spec("pandas") is None, reason="pandas is not installed")
def test_frames_make_a_dataframe_indexed_by_seq(daemon):
    with Client(daemon) as c:
        job_id = c.submit(tiny_scene(10))["id"]
        frames = list(c.watch(job_id))
        table = c.frames(job_id)
        assert list(table.index) == list(range(20))
        assert list(table["charge.mean_abs"]) == [f["charge"]["mean_abs"] for f in frames]
        assert list(table["levitated"]) == [f["levitated"] for f in frames]


def test_a_trajectory_is_fetched_equal_to_a_local_runs(daemon, tmp_path):
    scene = tiny_scene(5, steps=3000)
    scene["output"]["trajectory"] = {"every": 500, "format": "gsd"}
    cli = os.environ.get("GRAINSTORM_CLI", os.path.join(ROOT, "build/release/client/grainstorm"))
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    subprocess.run([cli, "run", str(tmp_path / "scene.json"), "--out", str(tmp_path / "local")],
                   check=True, capture_output=True)
    with Client(daemon) as c:
        job = c.submit(scene)
        list(c.watch(job["id"]))
        name = c.trajectory(job["id"], tmp_path / "fetched.gsd")
        with pytest.raises(RpcError) as none:
            c.trajectory(c.submit(tiny_scene(6, steps=200))["id"], tmp_path / "none")
    assert name == "trajectory.gsd"
    assert (tmp_path / "fetched.gsd").read_bytes() == (tmp_path / "local/trajectory.gsd").read_bytes()
    assert none.value.code == -32602 and none.value.data["path"] == "/id"
