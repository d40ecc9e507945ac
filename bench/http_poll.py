#!/usr/bin/env python3
"""What a dashboard costs the simulations (docs/server.md, HTTP): two long jobs run on a
two-worker daemon while a poller GETs /v1/jobs every 100 ms over a kept-alive connection, for a
minute in all, in windows that alternate with quiet ones (quiet, polled, polled, quiet, ...: a
linear drift of the machine falls on both alike). A window's throughput is the steps both jobs
advanced in it (their stored progress, a frame every 2000 steps) over its length; the result is
the mean polled window over the mean quiet one. On a shared machine that ratio moves by a few per
cent from window to window whatever the poller does, so the windows also measure, from
/proc/PID/task, the share of their cores the two worker threads got, which is what a poller can
take from a CPU-bound simulation, the time the workers' frame commits took (from /metrics) and the
CPU the daemon's other threads spent.

Usage: bench/http_poll.py [--daemon build/release/server/grainstormd] [--window 10] [--rounds 3]
"""
import argparse
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def start_daemon(binary, data):
    out = open(os.path.join(data, "stdout"), "w+")
    proc = subprocess.Popen(
        [binary, "--port", "0", "--http-port", "0", "--data", data, "--workers", "2",
         "--log-level", "warn"],
        stdout=out, stderr=subprocess.DEVNULL)
    ports = {}
    while len(ports) < 2:
        if proc.poll() is not None:
            sys.exit("grainstormd exited at start")
        out.seek(0)
        for line in out.read().splitlines():
            for name, prefix in (("rpc", "grainstormd listening on"), ("http", "grainstormd http on")):
                if line.startswith(prefix):
                    ports[name] = int(line.rsplit(":", 1)[1])
        time.sleep(0.05)
    return proc, ports


class Rpc:
    def __init__(self, port):
        self.file = socket.create_connection(("127.0.0.1", port)).makefile("rw")
        self.next_id = 1

    def call(self, method, params):
        self.file.write(json.dumps({"jsonrpc": "2.0", "id": self.next_id, "method": method,
                                    "params": params}) + "\n")
        self.file.flush()
        self.next_id += 1
        answer = json.loads(self.file.readline())
        if "error" in answer:
            sys.exit(f"{method}: {answer['error']}")
        return answer["result"]


class Poller(threading.Thread):
    """GET `target` every 100 ms while `on` is set."""

    def __init__(self, port, target):
        super().__init__(daemon=True)
        self.connection = http.client.HTTPConnection("127.0.0.1", port)
        self.target = target
        self.on = threading.Event()
        self.latencies = []

    def run(self):
        while True:
            self.on.wait()
            began = time.perf_counter()
            self.get()
            self.latencies.append(time.perf_counter() - began)
            time.sleep(max(0.0, 0.1 - (time.perf_counter() - began)))

    def get(self):
        try:
            self.connection.request("GET", self.target)
            response = self.connection.getresponse()
        except (http.client.RemoteDisconnected, ConnectionError):
            # The daemon closes a kept-alive connection idle past --request-timeout (the quiet
            # windows): open another, as a browser does.
            self.connection.close()
            self.connection.request("GET", self.target)
            response = self.connection.getresponse()
        response.read()
        assert response.status == 200, response.status


def thread_ticks(pid):
    """CPU time (utime + stime, clock ticks) of each thread of the daemon."""
    ticks = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            ticks[tid] = int(fields[11]) + int(fields[12])
        except OSError:
            pass
    return ticks


def worker_share(before, after, seconds):
    """The share of their two cores the two busiest threads (the workers) got, and the CPU
    seconds of the daemon's other threads (connections, requests, the store)."""
    hz = os.sysconf("SC_CLK_TCK")
    used = sorted((after[t] - before.get(t, 0) for t in after), reverse=True)
    return sum(used[:2]) / hz / (2 * seconds), sum(used[2:]) / hz


def frame_writes(http_port):
    """(seconds, count) of the frame writes so far, from /metrics."""
    connection = http.client.HTTPConnection("127.0.0.1", http_port)
    connection.request("GET", "/metrics")
    values = {}
    for line in connection.getresponse().read().decode().splitlines():
        for name in ("grainstorm_frame_write_seconds_sum", "grainstorm_frame_write_seconds_count"):
            if line.startswith(name + " "):
                values[name] = float(line.split()[1])
    connection.close()
    return values["grainstorm_frame_write_seconds_sum"], values["grainstorm_frame_write_seconds_count"]


def steps(rpc, ids):
    return sum(rpc.call("job.status", {"id": i})["progress"]["step"] for i in ids)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--daemon", default=os.path.join(ROOT, "build/release/server/grainstormd"))
    parser.add_argument("--window", type=float, default=10.0, help="seconds")
    parser.add_argument("--rounds", type=int, default=3, help="of quiet, polled, polled, quiet")
    parser.add_argument("--every", type=int, default=2000, help="steps between frames")
    parser.add_argument("--target", default="/v1/jobs", help="what the poller GETs")
    args = parser.parse_args()
    # The demo's bed at rest under gravity: every step costs the same, so that the windows measure
    # the machine and the poller, not the changing dynamics of a driven bed.
    with open(os.path.join(ROOT, "scenes/demo.json")) as f:
        scene = json.load(f)
    scene["effects"] = {"gravity": {"g": 1}}
    scene["run"]["steps"] = 50_000_000
    scene["output"]["every"] = args.every
    with tempfile.TemporaryDirectory() as data:
        proc, ports = start_daemon(args.daemon, data)
        try:
            rpc = Rpc(ports["rpc"])
            ids = [rpc.call("job.submit", {"scene": dict(scene, seed=s)})["id"] for s in (1, 2)]
            while steps(rpc, ids) == 0 or any(
                    rpc.call("job.status", {"id": i})["state"] != "running" for i in ids):
                time.sleep(0.1)
            poller = Poller(ports["http"], args.target)
            poller.start()
            rates = {False: [], True: []}
            shares = {False: [], True: []}
            writes = {False: [0.0, 0.0], True: [0.0, 0.0]}
            others = {False: 0.0, True: 0.0}
            for polled in [False, True, True, False] * args.rounds:
                if polled:
                    poller.on.set()
                start_time, start_steps = time.perf_counter(), steps(rpc, ids)
                start_ticks = thread_ticks(proc.pid)
                start_writes = frame_writes(ports["http"])
                time.sleep(args.window)
                seconds = time.perf_counter() - start_time
                rate = (steps(rpc, ids) - start_steps) / seconds
                share, other = worker_share(start_ticks, thread_ticks(proc.pid), seconds)
                end_writes = frame_writes(ports["http"])
                for k in (0, 1):
                    writes[polled][k] += end_writes[k] - start_writes[k]
                poller.on.clear()
                rates[polled].append(rate)
                shares[polled].append(share)
                others[polled] += other
                print(f"{'polled' if polled else 'quiet '} window: {rate:.5g} steps/s (both jobs), "
                      f"workers on {100 * share:.2f} % of their cores, other threads {other:.3f} "
                      f"CPU s", flush=True)
            for i in ids:
                rpc.call("job.cancel", {"id": i})
        finally:
            proc.terminate()
            proc.wait()
    quiet, polled = statistics.mean(rates[False]), statistics.mean(rates[True])
    # Each quiet window beside its polled neighbour: the spread of their ratios.
    ratios = [p / q for p, q in zip(rates[True], rates[False])]
    error = statistics.stdev(ratios) / len(ratios) ** 0.5 if len(ratios) > 1 else float("nan")
    lat = sorted(poller.latencies)
    share_quiet, share_polled = statistics.mean(shares[False]), statistics.mean(shares[True])
    print(f"scene: the demo's bed at rest, {scene['grains']['count']} grains, two jobs on two workers; "
          f"{len(rates[True])} polled and {len(rates[False])} quiet windows of {args.window:g} s")
    print(f"quiet  {quiet:.5g} steps/s, polled {polled:.5g} steps/s")
    print(f"poller: {len(lat)} GET {args.target}, median {1000 * lat[len(lat) // 2]:.2f} ms, "
          f"p99 {1000 * lat[int(len(lat) * 0.99)]:.2f} ms")
    print(f"throughput polled / quiet = {polled / quiet:.4f} ({100 * (polled / quiet - 1):+.2f} %, "
          f"standard error of the paired ratios {100 * error:.2f} %)")
    print(f"workers' share of their cores: quiet {100 * share_quiet:.2f} %, polled "
          f"{100 * share_polled:.2f} % (polled / quiet {share_polled / share_quiet:.4f})")
    print(f"frame commits: {1e6 * writes[False][0] / writes[False][1]:.1f} us each quiet, "
          f"{1e6 * writes[True][0] / writes[True][1]:.1f} us polled")
    print(f"the daemon's other threads: {1000 * others[False] / len(shares[False]) / args.window:.2f} "
          f"ms CPU a second quiet, {1000 * others[True] / len(shares[True]) / args.window:.2f} "
          f"polled ({1000 * (others[True] - others[False]) / len(lat):.3f} ms a GET)")


if __name__ == "__main__":
    main()
