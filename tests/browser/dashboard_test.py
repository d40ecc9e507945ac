#!/usr/bin/python3
"""The dashboard (server/dashboard.html, served by grainstormd at GET /) in headless Chromium.

Starts a daemon with an HTTP port, submits a long job over JSON-RPC, opens the page on that job and
checks, by reading its DOM through the Chrome DevTools Protocol, that the histogram and the time
series fill from the job's event stream and keep updating live, that the queue lists the job as
running, and that after a `job.cancel` the page shows `cancelled` and has closed its stream. No
JavaScript exception may be thrown and no request may leave the daemon's origin. Writes
ARTIFACTS/dashboard.png (and, on a failure, dashboard-failure.png).

Every wait is for a condition, polled every 100 ms; the deadlines only bound a failure.

    dashboard_test.py --daemon build/release/server/grainstormd --artifacts DIR

Standard library only: Chromium is driven over --remote-debugging-pipe (CDP messages, each ended
by a NUL byte, read on its fd 3 and written on its fd 4).
"""

import argparse
import base64
import fcntl
import json
import os
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse

CHROMIUM = '/usr/bin/chromium'
POLL_S = 0.1
PAGE_DEADLINE_S = 120      # from opening the page to the end of the checks
START_DEADLINE_S = 30      # daemon and browser start-up

# Long enough never to end by itself during the test; a frame every 10 000 steps is several
# frames a second on one core of the 2-core test machine, and every frame carries levitated
# grains and charge (levitation_removal keeps grains from escaping the box).
SCENE = {
    'version': 1,
    'name': 'dashboard',
    'seed': 7,
    'box': {'x': 8, 'y': 8, 'sides': 'periodic'},
    'grains': {'count': 200},
    'effects': {
        'gravity': {'g': 1},
        'splash_floor': {'v0': 2.7},
        'field': {'levitation_charge': 50},
        'charging': {'rule': 'share'},
        'levitation_removal': {},
    },
    'run': {'steps': 50_000_000, 'warmup_steps': 0},
    'output': {'every': 10_000, 'histogram_bins': 16},
}


class Failure(Exception):
    """A check that failed; its message says what was expected and what was found."""


def tail(path, lines=40):
    try:
        with open(path, errors='replace') as f:
            return ''.join(f.readlines()[-lines:])
    except OSError:
        return ''


# -------------------------------------------------------------------------------------------------
# The daemon
# -------------------------------------------------------------------------------------------------

class Daemon:
    """grainstormd on free ports; its stdout and stderr go to files (nothing can block on a pipe)."""

    LINE = re.compile(r'^grainstormd (listening|http) on ([0-9.]+):(\d+)\s*$')

    def __init__(self, path, tmp):
        self.stdout_path = os.path.join(tmp, 'daemon.stdout')
        self.stderr_path = os.path.join(tmp, 'daemon.stderr')
        data = os.path.join(tmp, 'data')
        os.mkdir(data)
        with open(self.stdout_path, 'w') as out, open(self.stderr_path, 'w') as err:
            self.process = subprocess.Popen(
                [path, '--port', '0', '--http-port', '0', '--data', data, '--workers', '1'],
                stdin=subprocess.DEVNULL, stdout=out, stderr=err)
        self.rpc_port, self.http_port = self._read_ports()
        self.sock = socket.create_connection(('127.0.0.1', self.rpc_port), timeout=30)
        self.reader = self.sock.makefile('r', encoding='utf-8')
        self.next_id = 1

    def _read_ports(self):
        """Reads stdout until both `grainstormd listening on ADDR:PORT` and `grainstormd http on ADDR:PORT`."""
        deadline = time.monotonic() + START_DEADLINE_S
        ports = {}
        while True:
            with open(self.stdout_path) as f:
                for line in f:
                    m = self.LINE.match(line)
                    if m:
                        ports[m.group(1)] = int(m.group(3))
            if len(ports) == 2:
                return ports['listening'], ports['http']
            if self.process.poll() is not None:
                raise Failure(f'grainstormd exited with {self.process.returncode} before printing its ports; '
                              f'stdout:\n{tail(self.stdout_path)}\nstderr:\n{tail(self.stderr_path)}')
            if time.monotonic() > deadline:
                raise Failure(f'grainstormd did not print both "grainstormd listening on ADDR:PORT" and '
                              f'"grainstormd http on ADDR:PORT" within {START_DEADLINE_S} s; '
                              f'stdout:\n{tail(self.stdout_path)}')
            time.sleep(POLL_S)

    def rpc(self, method, params):
        """One JSON-RPC request; notifications (none are expected: nothing is watched) are skipped."""
        request_id = self.next_id
        self.next_id += 1
        line = json.dumps({'jsonrpc': '2.0', 'id': request_id, 'method': method, 'params': params})
        self.sock.sendall(line.encode() + b'\n')
        while True:
            answer = self.reader.readline()
            if not answer:
                raise Failure(f'{method}: grainstormd closed the JSON-RPC connection')
            message = json.loads(answer)
            if message.get('id') != request_id:
                continue
            if 'error' in message:
                raise Failure(f'{method} failed: {message["error"]}')
            return message['result']

    def stop(self):
        """SIGTERM, as an operator would; returns the exit status (the daemon is killed after 60 s)."""
        try:
            self.sock.close()
        except (OSError, AttributeError):
            pass
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
                return 'killed after 60 s'
        return self.process.returncode


# -------------------------------------------------------------------------------------------------
# Chromium over the DevTools pipe
# -------------------------------------------------------------------------------------------------

class Browser:
    """Headless Chromium; `call` sends one CDP command and waits for its answer, keeping events."""

    def __init__(self, tmp):
        self.log_path = os.path.join(tmp, 'chromium.log')
        profile = os.path.join(tmp, 'profile')
        to_browser_r, self.to_browser = os.pipe()       # Chromium reads commands on its fd 3
        self.from_browser, from_browser_w = os.pipe()   # and writes answers and events on its fd 4

        def map_fds():
            # In the child only: the two pipe ends become fds 3 and 4, inheritable (every other
            # descriptor of this process is close-on-exec). Copies above 10 first, so that neither
            # end is overwritten by the other's dup2 whatever their numbers.
            high_r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            high_w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(high_r, 3)
            os.dup2(high_w, 4)

        # Chromium keeps crash reports and a dconf cache under the home directory: this run's go
        # into its temporary directory with everything else.
        env = dict(os.environ, HOME=tmp, XDG_CONFIG_HOME=os.path.join(tmp, 'config'),
                   XDG_CACHE_HOME=os.path.join(tmp, 'cache'))
        with open(self.log_path, 'w') as log:
            self.process = subprocess.Popen(
                [CHROMIUM, '--headless=new', '--no-sandbox', '--disable-gpu', f'--user-data-dir={profile}',
                 '--window-size=1280,900', '--remote-debugging-pipe', '--no-first-run',
                 '--no-default-browser-check', '--disable-extensions', '--disable-background-networking',
                 '--disable-component-update', '--disable-sync', '--hide-scrollbars', '--mute-audio',
                 'about:blank'],
                stdin=subprocess.DEVNULL, stdout=log, stderr=log, env=env, close_fds=False,
                preexec_fn=map_fds, start_new_session=True)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b''
        self.next_id = 1
        self.events = []      # (method, params, sessionId) of every event, in order

    def call(self, method, params=None, session=None, timeout=30):
        message_id = self.next_id
        self.next_id += 1
        message = {'id': message_id, 'method': method, 'params': params or {}}
        if session:
            message['sessionId'] = session
        data = json.dumps(message).encode() + b'\0'
        while data:
            data = data[os.write(self.to_browser, data):]
        deadline = time.monotonic() + timeout
        while True:
            for reply in self._read(deadline - time.monotonic()):
                if reply.get('id') == message_id:
                    if 'error' in reply:
                        raise Failure(f'CDP {method} failed: {reply["error"]}')
                    return reply.get('result', {})
            if time.monotonic() > deadline:
                raise Failure(f'CDP {method}: no answer within {timeout} s; chromium log:\n{tail(self.log_path)}')

    def pump(self):
        """Takes in the events that arrived meanwhile."""
        self._read(0)

    def _read(self, timeout):
        """Messages that arrive within `timeout` s (at least those already there); events are kept."""
        replies = []
        ready, _, _ = select.select([self.from_browser], [], [], max(timeout, 0))
        while ready:
            chunk = os.read(self.from_browser, 1 << 20)
            if not chunk:
                raise Failure(f'chromium closed its DevTools pipe (exit {self.process.poll()}); '
                              f'log:\n{tail(self.log_path)}')
            self.buffer += chunk
            ready, _, _ = select.select([self.from_browser], [], [], 0)
        *complete, self.buffer = self.buffer.split(b'\0')
        for raw in complete:
            message = json.loads(raw)
            if 'id' in message:
                replies.append(message)
            else:
                self.events.append((message['method'], message.get('params', {}), message.get('sessionId')))
        return replies

    def close(self):
        if self.process.poll() is None:
            try:
                self.call('Browser.close', timeout=10)
            except Failure:
                pass
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        # Whatever Chromium left (its zygote, renderers) is in the session it was started in.
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self.process.wait()
        for fd in (self.to_browser, self.from_browser):
            try:
                os.close(fd)
            except OSError:
                pass


# -------------------------------------------------------------------------------------------------
# The page
# -------------------------------------------------------------------------------------------------

# What the checks need from the DOM, in one evaluation. JOB_ID is replaced by the JSON of the id.
PROBE = r'''
(() => {
  const q = (s) => document.querySelector(s);
  const bars = [...document.querySelectorAll('#histogram rect.bar')];
  const series = (id) => {
    const svg = q(id);
    if (!svg) return null;
    const lines = svg.querySelectorAll('polyline.series');
    const points = lines.length ? (lines[0].getAttribute('points') || '').trim() : '';
    return {
      polylines: lines.length,
      held: svg.dataset.points === undefined ? null : Number(svg.dataset.points),
      drawn: points ? points.split(/\s+/).length : 0,
    };
  };
  const jobId = JOB_ID;
  const rows = [...document.querySelectorAll('table#jobs tr[data-job]')];
  const row = rows.find((r) => r.dataset.job === jobId);
  const text = (s) => (q(s) ? q(s).textContent.trim() : null);
  return {
    bars: bars.length,
    positive_bars: bars.filter((b) => parseFloat(b.getAttribute('height')) > 0).length,
    seq: q('#histogram') && q('#histogram').dataset.seq !== '' ? Number(q('#histogram').dataset.seq) : null,
    levitated: series('#series-levitated'),
    mean_abs: series('#series-mean-abs'),
    frames_received: text('#frames-received'),
    job_state: text('#job-state'),
    job_rows: rows.filter((r) => r.dataset.job === jobId).length,
    row_state: row ? (row.dataset.state || null) : null,
    row_text: row ? [...row.cells].map((c) => c.textContent.trim()).join(' | ') : null,
    stream_open: window.dashboard ? window.dashboard.streamOpen : 'window.dashboard missing',
    gaps: window.dashboard ? window.dashboard.gaps : null,
  };
})()
'''


class Page:
    def __init__(self, browser, url, job_id):
        self.browser = browser
        parts = urllib.parse.urlsplit(url)
        self.origin = f'{parts.scheme}://{parts.netloc}'
        self.probe_js = PROBE.replace('JOB_ID', json.dumps(job_id))
        target = browser.call('Target.createTarget', {'url': 'about:blank'})['targetId']
        self.session = browser.call('Target.attachToTarget', {'targetId': target, 'flatten': True})['sessionId']
        for domain in ('Runtime', 'Log', 'Page', 'Network'):
            self.call(f'{domain}.enable')
        self.call('Emulation.setDeviceMetricsOverride',
                  {'width': 1280, 'height': 900, 'deviceScaleFactor': 1, 'mobile': False})
        result = self.call('Page.navigate', {'url': url})
        if result.get('errorText'):
            raise Failure(f'navigating to {url} failed: {result["errorText"]}')

    def call(self, method, params=None, timeout=30):
        return self.browser.call(method, params, session=self.session, timeout=timeout)

    def probe(self):
        result = self.call('Runtime.evaluate', {'expression': self.probe_js, 'returnByValue': True})
        if 'exceptionDetails' in result:
            return {'probe_error': result['exceptionDetails'].get('text'),
                    'exception': result['exceptionDetails'].get('exception', {}).get('description')}
        return result['result'].get('value')

    def wait_for(self, what, predicate, deadline):
        """Probes the DOM every POLL_S until `predicate(snapshot)` holds; fails at the deadline."""
        while True:
            self.check_events()
            snapshot = self.probe()
            if snapshot and 'probe_error' not in snapshot and predicate(snapshot):
                return snapshot
            if time.monotonic() > deadline:
                raise Failure(f'timed out waiting for {what}; the page had:\n{json.dumps(snapshot, indent=2)}')
            time.sleep(POLL_S)

    def check_events(self):
        """No exception thrown on the page, no console error, no request outside the daemon's origin."""
        self.browser.pump()
        for method, params, session in self.browser.events:
            if session != self.session:
                continue
            if method == 'Runtime.exceptionThrown':
                details = params.get('exceptionDetails', {})
                description = details.get('exception', {}).get('description') or details.get('text')
                raise Failure(f'the page threw: {description} '
                              f'(at {details.get("url")}:{details.get("lineNumber")}:{details.get("columnNumber")})')
            if method == 'Runtime.consoleAPICalled' and params.get('type') == 'error':
                values = [a.get('value', a.get('description')) for a in params.get('args', [])]
                raise Failure(f'the page logged an error: {values}')
            if method == 'Log.entryAdded' and params['entry'].get('source') == 'javascript' \
                    and params['entry'].get('level') == 'error':
                raise Failure(f'the page logged a JavaScript error: {params["entry"].get("text")}')
            if method == 'Network.requestWillBeSent':
                url = params['request']['url']
                if not (url.startswith(self.origin + '/') or url.startswith('data:') or url == 'about:blank'):
                    raise Failure(f'the page made an external request: {url} (only {self.origin}/ is allowed)')
        self.browser.events = [e for e in self.browser.events if e[2] != self.session]

    def console_errors(self):
        """Log entries of level error that are not JavaScript's (network errors), for a failure report."""
        return [p['entry'].get('text') for m, p, s in self.browser.events
                if m == 'Log.entryAdded' and p['entry'].get('level') == 'error']

    def screenshot(self, path):
        data = self.call('Page.captureScreenshot', {'format': 'png'}, timeout=60)['data']
        with open(path, 'wb') as f:
            f.write(base64.b64decode(data))


# -------------------------------------------------------------------------------------------------
# The checks
# -------------------------------------------------------------------------------------------------

def series_consistent(s):
    """One polyline; one point pair drawn per point held, up to the page's 2000 (then decimated)."""
    return (s is not None and s['polylines'] == 1 and s['held'] is not None
            and (s['drawn'] == s['held'] if s['held'] <= 2000 else 0 < s['drawn'] <= 2000))


def filled(s):
    return (s['positive_bars'] >= 1 and s['seq'] is not None
            and all(series_consistent(s[k]) and s[k]['held'] >= 2 for k in ('levitated', 'mean_abs')))


def run(args, tmp):
    daemon = browser = None
    passed = False
    try:
        daemon = Daemon(args.daemon, tmp)
        job = daemon.rpc('job.submit', {'scene': SCENE})
        job_id = job['id']
        print(f'grainstormd: JSON-RPC on {daemon.rpc_port}, HTTP on {daemon.http_port}; job {job_id}')

        browser = Browser(tmp)
        url = f'http://127.0.0.1:{daemon.http_port}/?job={job_id}'
        page = Page(browser, url, job_id)
        deadline = time.monotonic() + PAGE_DEADLINE_S
        try:
            first = page.wait_for('a histogram bar of positive height and two points in each series',
                                  filled, deadline)
            print(f'filled: histogram of seq {first["seq"]}, {first["levitated"]["held"]} points')

            def grew(s):
                return (filled(s) and s['seq'] > first['seq']
                        and s['levitated']['held'] > first['levitated']['held']
                        and s['mean_abs']['held'] > first['mean_abs']['held']
                        and s['frames_received'] == str(s['levitated']['held']))
            live = page.wait_for(f'live updates: data-seq past {first["seq"]} and more points than '
                                 f'{first["levitated"]["held"]} (with #frames-received = the points held)',
                                 grew, deadline)
            print(f'live: histogram of seq {live["seq"]}, {live["levitated"]["held"]} points')

            running = page.wait_for(f'one row of table#jobs for job {job_id}, state running, '
                                    f'and #job-state "running"',
                                    lambda s: s['job_rows'] == 1 and s['row_state'] == 'running'
                                    and s['job_state'] == 'running', deadline)
            print(f'queue row: {running["row_text"]}')

            page.screenshot(os.path.join(args.artifacts, 'dashboard.png'))
            print(f'screenshot: {os.path.join(args.artifacts, "dashboard.png")}')

            daemon.rpc('job.cancel', {'id': job_id})
            ended = page.wait_for('#job-state "cancelled", the stream closed by the page '
                                  '(window.dashboard.streamOpen === false) and the row cancelled',
                                  lambda s: s['job_state'] == 'cancelled' and s['stream_open'] is False
                                  and s['row_state'] == 'cancelled', deadline)

            # Every frame the job made reached the page once: none lost, none counted twice.
            stored = daemon.rpc('job.status', {'id': job_id})['progress']['frames']
            gap_frames = (ended['gaps'] or {}).get('frames', 0)
            if int(ended['frames_received']) + gap_frames != stored:
                raise Failure(f'the page counted {ended["frames_received"]} frames (and {gap_frames} in gaps), '
                              f'the job stored {stored}')
            page.check_events()
            print(f'cancelled: {ended["frames_received"]} frames received of {stored} stored, stream closed')
            passed = True
        except Failure:
            try:
                page.screenshot(os.path.join(args.artifacts, 'dashboard-failure.png'))
                print(f'failure screenshot: {os.path.join(args.artifacts, "dashboard-failure.png")}')
            except Failure:
                pass
            errors = page.console_errors()
            if errors:
                print('console errors:\n  ' + '\n  '.join(map(str, errors)))
            raise
    except Failure:
        if daemon:
            print(f'grainstormd stderr (last lines):\n{tail(daemon.stderr_path)}')
        raise
    finally:
        if browser:
            browser.close()
        if daemon:
            status = daemon.stop()
            # Reported only when nothing failed before: it would hide the first failure.
            if status != 0 and passed:
                raise Failure(f'grainstormd exited with {status} after SIGTERM, expected 0; '
                              f'stderr:\n{tail(daemon.stderr_path)}')


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--daemon', required=True, help='the grainstormd binary')
    parser.add_argument('--artifacts', required=True, help='where dashboard.png goes')
    args = parser.parse_args()
    sys.stdout.reconfigure(line_buffering=True)   # progress lines before a failure's, under ctest too
    if not os.access(CHROMIUM, os.X_OK):
        print(f'FAIL: {CHROMIUM} not found (Debian package chromium)', file=sys.stderr)
        return 1
    os.makedirs(args.artifacts, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix='grainstorm-dashboard-')
    try:
        run(args, tmp)
    except (Failure, OSError) as failure:   # OSError: a binary that cannot be started
        print(f'FAIL: {failure}', file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print('PASS')
    return 0


if __name__ == '__main__':
    sys.exit(main())
