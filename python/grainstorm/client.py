"""A client of grainstormd's JSON-RPC port (docs/server.md), with the standard library only.

    from grainstorm import Client
    with Client("127.0.0.1:7878") as c:
        job = c.submit(scene)                # a dict: the scene file's JSON
        for frame in c.watch(job["id"]):     # each frame once, in order, until the job ends
            print(frame["step"], frame["charge"]["mean_abs"])
        print(c.result(job["id"])["summary"]["averages"])
"""

import base64
import json
import os
import socket

TERMINAL = ("succeeded", "failed", "cancelled")


class RpcError(Exception):
    """An error the daemon answered: its JSON-RPC code, message and data (`path`, `reason`)."""

    def __init__(self, code, message, data=None):
        self.code = code
        self.message = message
        self.data = data if isinstance(data, dict) else {}
        super().__init__(f"{message} ({code})" + (f": {self.reason}" if self.reason else ""))

    @property
    def path(self):
        """The JSON pointer into the params of the offending value, or None."""
        return self.data.get("path")

    @property
    def reason(self):
        return self.data.get("reason")


class JobFailed(Exception):
    """watch(..., check=True) of a job that ended failed or cancelled."""

    def __init__(self, job_id, state, error):
        self.job_id, self.state, self.error = job_id, state, error
        super().__init__(f"job {job_id} {state}" + (f": {error}" if error else ""))


def _address(server):
    server = server or os.environ.get("GRAINSTORM_SERVER") or "127.0.0.1:7878"
    host, _, port = server.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError(f"expected HOST:PORT, got {server!r}")
    return host, int(port)


class Client:
    """One connection to grainstormd. Not shared between threads: open one per thread.

    `server` is HOST:PORT (default $GRAINSTORM_SERVER, then 127.0.0.1:7878); `token` is sent
    to the methods that need it (default $GRAINSTORM_TOKEN); `timeout` bounds each read, in
    seconds (None: wait as long as the daemon takes).
    """

    def __init__(self, server=None, token=None, timeout=None):
        self._socket = socket.create_connection(_address(server), timeout=timeout)
        self._file = self._socket.makefile("rwb")
        self._token = token if token is not None else os.environ.get("GRAINSTORM_TOKEN")
        self._next_id = 1
        self._notifications = []

    def close(self):
        self._file.close()
        self._socket.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- the methods ----------------------------------------------------------------------------

    def info(self):
        return self.call("server.info")

    def validate(self, scene):
        """The completed scene with its derived values; RpcError (-32602, `path`) when invalid."""
        return self.call("scene.validate", {"scene": scene})["scene"]

    def submit(self, scene, priority=0, id=None):
        """Queues a scene; the job's status. With `id`, a retry of the same scene is no new job."""
        params = {"scene": scene, "priority": priority}
        if id is not None:
            params["id"] = id
        return self.call("job.submit", self._with_token(params))

    def status(self, job_id):
        return self.call("job.status", {"id": job_id})

    def list(self, state=None, limit=None):
        """Every job (newest first), or those in `state`, following the pages; `limit`: at most."""
        jobs, before = [], None
        while limit is None or len(jobs) < limit:
            params = {} if state is None else {"state": state}
            if before is not None:
                params["before"] = before
            if limit is not None:
                params["limit"] = min(1000, limit - len(jobs))
            page = self.call("job.list", params)
            jobs += page["jobs"]
            before = page["next"]
            if before is None:
                break
        return jobs

    def cancel(self, job_id):
        """The job's status after the cancel; `cancel_requested` is False when it had ended."""
        return self.call("job.cancel", self._with_token({"id": job_id}))

    def delete(self, job_id):
        return self.call("job.delete", self._with_token({"id": job_id}))

    def result(self, job_id):
        """{id, state, error?, summary?} once the job ended; RpcError -32005 before."""
        return self.call("job.result", {"id": job_id})

    def trajectory(self, job_id, path):
        """Writes the job's output.trajectory file (job.trajectory, page by page) to `path`;
        returns its name on the daemon (trajectory.gsd or trajectory.lammpstrj)."""
        written, name = 0, None
        with open(path, "wb") as out:
            while True:
                page = self.call("job.trajectory", {"id": job_id, "offset": written})
                name, data = page["file"], base64.b64decode(page["data"], validate=True)
                out.write(data)
                written += len(data)
                if not data or written >= page["size"]:
                    return name

    def watch(self, job_id, from_seq=0, check=False):
        """The job's frames from `from_seq` on, each once and in order, until it ends.

        Frames the daemon dropped for a slow reader (job.gap) are fetched again from the store,
        so none is missing. With `check`, a job that ends failed or cancelled raises JobFailed
        after its last frame; else the iteration just stops (see status() or result()).
        """
        next_seq, ahead = from_seq, {}
        self.call("job.watch", {"id": job_id, "from_seq": next_seq})
        while True:
            method, params = self._notification(job_id)
            if method == "job.frame":
                seq = params["frame"]["seq"]
                if seq >= next_seq:
                    ahead[seq] = params["frame"]
                while next_seq in ahead:
                    yield ahead.pop(next_seq)
                    next_seq += 1
            elif method == "job.gap":
                self.call("job.watch", {"id": job_id, "from_seq": next_seq})
            elif method == "job.error":
                error = params["error"]
                raise RpcError(error["code"], error["message"], error.get("data"))
            elif method == "job.state" and params["state"] in TERMINAL:
                # The end may overtake frames a re-watch after a gap still replays.
                if next_seq < self.status(job_id)["progress"]["frames"]:
                    self.call("job.watch", {"id": job_id, "from_seq": next_seq})
                    continue
                if check and params["state"] != "succeeded":
                    raise JobFailed(job_id, params["state"], params.get("error"))
                return

    def frames(self, job_id, from_seq=0):
        """Every frame of the job as a pandas DataFrame, one row per frame, nested keys joined
        with dots (`charge.mean_abs`); the histogram and the profile stay lists. Needs pandas;
        waits for the job to end."""
        import pandas

        rows = list(self.watch(job_id, from_seq))
        return pandas.json_normalize(rows).set_index("seq")

    # -- the wire -------------------------------------------------------------------------------

    def call(self, method, params=None):
        """Any method: its result, or RpcError. Notifications that arrive first are kept."""
        request_id = self._next_id
        self._next_id += 1
        self._send({"jsonrpc": "2.0", "id": request_id, "method": method,
                    "params": params or {}})
        while True:
            message = self._receive()
            if "id" not in message:
                self._notifications.append(message)
                continue
            if message["id"] not in (request_id, None):
                continue
            if "error" in message:
                error = message["error"]
                raise RpcError(error["code"], error["message"], error.get("data"))
            return message["result"]

    def _with_token(self, params):
        if self._token:
            params["token"] = self._token
        return params

    def _notification(self, job_id):
        while True:
            message = self._notifications.pop(0) if self._notifications else self._receive()
            params = message.get("params", {})
            if "id" not in message and params.get("id") == job_id:
                return message["method"], params

    def _send(self, message):
        self._file.write(json.dumps(message).encode() + b"\n")
        self._file.flush()

    def _receive(self):
        line = self._file.readline()
        if not line:
            raise ConnectionError("grainstormd closed the connection")
        return json.loads(line)
