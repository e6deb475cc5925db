#!/usr/bin/env python3
"""Load test of a quadlab server on 127.0.0.1 (python3 standard library only).

Starts `quadlab serve` on a free loopback port, then measures, each phase bounded in time:
  1. POST /api/runs (hover, flip): latency p50/p99 of a single client, then requests/s, p50/p99
     and errors with 32 concurrent clients;
  2. CPU of the server process with 32 live sessions, first unwatched, then each streaming its
     events to a client (frames ≤ 60/s), and the frame and step rates the clients receive;
  3. the delay from a PATCH to the next `plan` event carrying its revision, for hover (LQR),
     flip (iLQR, warm-started) and a target move on a live MPC hover (the dashboard's drag), and
     how many solves a burst of 20 PATCHes started;
and stops the server. The clients share the machine with the server, so on a small machine the
figures are a floor, not a ceiling.

  python3 tests/load/load.py --binary build/server/quadlab [--seconds 5] [--json out.json]
"""
import argparse
import http.client
import json
import os
import statistics
import subprocess
import sys
import threading
import time

HOST = "127.0.0.1"


def percentile(xs, p):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    k = min(len(xs) - 1, max(0, int(round(p / 100.0 * (len(xs) - 1)))))
    return xs[k]


def start_server(binary, max_sessions, threads):
    proc = subprocess.Popen(
        [binary, "serve", "--host", HOST, "--port", "0", "--max-sessions", str(max_sessions),
         "--threads", str(threads), "--web-root", "/nonexistent"],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    deadline = time.time() + 10
    while time.time() < deadline:
        line = proc.stdout.readline()
        if "serving http://" in line:
            port = int(line.strip().rstrip("/").rsplit(":", 1)[1])
            return proc, port
        if proc.poll() is not None:
            break
    proc.kill()
    raise SystemExit("the server did not start")


def stop_server(proc):
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    ticks = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / ticks  # utime + stime


def request(conn, method, path, body=None):
    headers = {"Content-Type": "application/json"} if body is not None else {}
    for attempt in (0, 1):
        try:
            conn.request(method, path, body=None if body is None else json.dumps(body), headers=headers)
            res = conn.getresponse()
            return res.status, res.read()
        except (http.client.RemoteDisconnected, BrokenPipeError, ConnectionResetError):
            # The server closed an idle keep-alive connection (5 s): reconnect once.
            conn.close()
            if attempt == 1:
                raise


# ---- 1. POST /api/runs ---------------------------------------------------------------------------

def drive_runs(port, spec, clients, seconds):
    """clients threads, each with its own keep-alive connection, POSTing for `seconds`."""
    latencies, errors, lock = [], {}, threading.Lock()
    stop_at = time.time() + seconds

    def client():
        conn = http.client.HTTPConnection(HOST, port, timeout=30)
        mine, bad = [], {}
        while time.time() < stop_at:
            t0 = time.perf_counter()
            try:
                status, _ = request(conn, "POST", "/api/runs", spec)
            except (OSError, http.client.HTTPException) as e:
                bad[type(e).__name__] = bad.get(type(e).__name__, 0) + 1
                conn.close()
                conn = http.client.HTTPConnection(HOST, port, timeout=30)
                continue
            if status == 200:
                mine.append((time.perf_counter() - t0) * 1000)
            else:
                bad[str(status)] = bad.get(str(status), 0) + 1
                if status == 429:
                    time.sleep(0.01)  # the server asked to retry shortly
        conn.close()
        with lock:
            latencies.extend(mine)
            for k, v in bad.items():
                errors[k] = errors.get(k, 0) + v

    t0 = time.time()
    threads = [threading.Thread(target=client) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.time() - t0
    answered = len(latencies) + sum(v for k, v in errors.items() if k.isdigit())
    # Every request the server answered counts, 429s included; ok_per_s is the 200s alone.
    return {"clients": clients, "ok": len(latencies), "errors": errors,
            "requests_per_s": round(answered / wall, 1), "ok_per_s": round(len(latencies) / wall, 1),
            "p50_ms": round(percentile(latencies, 50), 2), "p99_ms": round(percentile(latencies, 99), 2)}


# ---- 2 and 3. Live sessions -----------------------------------------------------------------------

class Stream(threading.Thread):
    """Reads one session's text/event-stream, counting frames and steps, noting plan revisions."""

    def __init__(self, port, sid):
        super().__init__(daemon=True)
        self.port, self.sid = port, sid
        self.frames = self.steps = self.dropped = 0
        self.plans = []  # (time, revision)
        self.stopping = False
        self.lock = threading.Lock()
        self.plan_seen = threading.Condition(self.lock)

    def run(self):
        conn = http.client.HTTPConnection(HOST, self.port, timeout=5)
        conn.request("GET", f"/api/sessions/{self.sid}/events")
        res = conn.getresponse()
        buf = b""
        while not self.stopping:
            try:
                chunk = res.read1(65536)
            except (OSError, http.client.HTTPException):
                break
            if not chunk:
                break
            buf += chunk
            while b"\n\n" in buf:
                block, buf = buf.split(b"\n\n", 1)
                self.handle(block.decode())
        conn.close()

    def handle(self, block):
        event, data = "message", ""
        for line in block.split("\n"):
            if line.startswith("event: "):
                event = line[7:]
            elif line.startswith("data: "):
                data += line[6:]
        if event == "frame":
            d = json.loads(data)
            with self.lock:
                self.frames += 1
                self.steps += len(d["steps"])
                self.dropped += d["dropped"]
        elif event == "plan":
            revision = json.loads(data)["revision"]
            with self.lock:
                self.plans.append((time.perf_counter(), revision))
                self.plan_seen.notify_all()

    def counts(self):
        with self.lock:
            return self.frames, self.steps, self.dropped

    def wait_plan(self, revision, timeout):
        deadline = time.perf_counter() + timeout
        with self.lock:
            while True:
                for t, r in self.plans:
                    if r >= revision:
                        return t
                left = deadline - time.perf_counter()
                if left <= 0:
                    return None
                self.plan_seen.wait(left)


def create_session(conn, spec):
    status, data = request(conn, "POST", "/api/sessions", {"spec": spec, "speed": 1})
    if status != 201:
        raise SystemExit(f"POST /api/sessions: {status} {data[:200]}")
    return json.loads(data)["id"]


def sessions_cpu(port, pid, count, seconds):
    conn = http.client.HTTPConnection(HOST, port, timeout=30)
    ids = [create_session(conn, {"scenario": "hover"}) for _ in range(count)]
    time.sleep(0.5)
    c0, t0 = cpu_seconds(pid), time.time()
    time.sleep(seconds)
    unwatched = (cpu_seconds(pid) - c0) / (time.time() - t0)

    streams = [Stream(port, sid) for sid in ids]
    for s in streams:
        s.start()
    time.sleep(1.0)
    base = [s.counts() for s in streams]
    c0, t0 = cpu_seconds(pid), time.time()
    time.sleep(seconds)
    wall = time.time() - t0
    watched = (cpu_seconds(pid) - c0) / wall
    after = [s.counts() for s in streams]
    for s in streams:
        s.stopping = True
    factors = []
    for sid in ids:
        status, data = request(conn, "GET", f"/api/sessions/{sid}")
        if status == 200:
            factors.append(json.loads(data)["realtime_factor"])
    frames = [(a[0] - b[0]) / wall for a, b in zip(after, base)]
    steps = [(a[1] - b[1]) / wall for a, b in zip(after, base)]
    dropped = sum(a[2] - b[2] for a, b in zip(after, base))
    for sid in ids:
        request(conn, "DELETE", f"/api/sessions/{sid}")
    conn.close()
    return {"sessions": count, "cpu_cores_unwatched": round(unwatched, 3), "cpu_cores_streaming": round(watched, 3),
            "frames_per_s_per_stream": {"min": round(min(frames), 1), "mean": round(statistics.mean(frames), 1),
                                        "max": round(max(frames), 1)},
            "steps_per_s_per_stream": {"min": round(min(steps), 1), "mean": round(statistics.mean(steps), 1)},
            "dropped_steps": dropped,
            "realtime_factor": {"min": round(min(factors), 3), "mean": round(statistics.mean(factors), 3)} if factors else None}


def patch_to_plan(port, scenario, patches, patch_body):
    """scenario: a name, or a whole (partial) spec to create the session with."""
    conn = http.client.HTTPConnection(HOST, port, timeout=30)
    sid = create_session(conn, scenario if isinstance(scenario, dict) else {"scenario": scenario})
    stream = Stream(port, sid)
    stream.start()
    stream.wait_plan(0, 5)
    delays, missed = [], 0
    for i in range(1, patches + 1):
        t0 = time.perf_counter()
        status, data = request(conn, "PATCH", f"/api/sessions/{sid}", {"spec": patch_body(i)})
        if status != 200:
            raise SystemExit(f"PATCH: {status} {data[:200]}")
        revision = json.loads(data)["revision"]
        t = stream.wait_plan(revision, 10)
        if t is None:
            missed += 1
        else:
            delays.append((t - t0) * 1000)
        time.sleep(0.2)
    stream.stopping = True
    request(conn, "DELETE", f"/api/sessions/{sid}")
    conn.close()
    return {"patches": patches, "missed": missed, "p50_ms": round(percentile(delays, 50), 1),
            "p99_ms": round(percentile(delays, 99), 1), "max_ms": round(max(delays), 1) if delays else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default="build/server/quadlab")
    ap.add_argument("--seconds", type=float, default=5.0, help="length of each timed phase")
    ap.add_argument("--clients", type=int, default=32)
    ap.add_argument("--sessions", type=int, default=32)
    ap.add_argument("--json", help="also write the figures here")
    args = ap.parse_args()

    proc, port = start_server(args.binary, max_sessions=args.sessions + 4, threads=args.sessions + args.clients + 32)
    report = {"host": HOST, "cores": os.cpu_count(), "seconds_per_phase": args.seconds}
    try:
        hover = {"scenario": "hover"}
        flip = {"scenario": "flip"}
        report["runs_hover_1_client"] = drive_runs(port, hover, 1, args.seconds)
        report["runs_hover_32_clients"] = drive_runs(port, hover, args.clients, args.seconds)
        report["runs_flip_1_client"] = drive_runs(port, flip, 1, args.seconds)
        report["runs_flip_32_clients"] = drive_runs(port, flip, args.clients, args.seconds)
        report["health_32_clients"] = drive_get(port, args.clients, args.seconds)
        report["live_sessions"] = sessions_cpu(port, proc.pid, args.sessions, args.seconds)
        report["patch_burst_flip"] = patch_burst(port)
        report["patch_to_plan_hover"] = patch_to_plan(
            port, "hover", 20, lambda i: {"controller": {"Q": [100 + 10 * i, 10, 100, 10, 10, 1]}})
        report["patch_to_plan_flip"] = patch_to_plan(
            port, "flip", 10, lambda i: {"controller": {"R": [1 + 0.05 * i, 1]}})
        # The dashboard's target drag on a live MPC session: the first window for the new target.
        report["target_to_window_mpc"] = patch_to_plan(
            port, {"scenario": "hover", "controller": {"type": "mpc"}}, 20,
            lambda i: {"reference": {"target": [0.1 * i, 0, 0.05 * i, 0, 0, 0]}})
    finally:
        stop_server(proc)
    text = json.dumps(report, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")


def patch_burst(port, patches=20):
    """A slider drag: `patches` PATCHes of a flip session back to back, then the server's solve
    counters once the newest plan is in. How many solves coalesced is a property of the timing, so
    it is a figure here rather than an assertion in the API tests."""
    conn = http.client.HTTPConnection(HOST, port, timeout=30)
    sid = create_session(conn, {"scenario": "flip"})
    t0 = time.perf_counter()
    for i in range(1, patches + 1):
        status, data = request(conn, "PATCH", f"/api/sessions/{sid}", {"spec": {"controller": {"R": [1 + 0.01 * i, 1]}}})
        if status != 200:
            raise SystemExit(f"PATCH: {status} {data[:200]}")
    burst_ms = (time.perf_counter() - t0) * 1000
    view = {}
    deadline = time.time() + 20
    while time.time() < deadline:
        view = json.loads(request(conn, "GET", f"/api/sessions/{sid}")[1])
        if view["plan_revision"] == patches:
            break
        time.sleep(0.05)
    newest_ms = (time.perf_counter() - t0) * 1000
    request(conn, "DELETE", f"/api/sessions/{sid}")
    conn.close()
    return {"patches": patches, "burst_ms": round(burst_ms, 1), "newest_plan_after_ms": round(newest_ms, 1),
            "solves": view.get("solves")}


def drive_get(port, clients, seconds):
    """Requests/s of the cheapest route (GET /api/health): the HTTP layer's own ceiling."""
    count, errors, answered, lock = [0], [0], [0], threading.Lock()
    latencies = []
    stop_at = time.time() + seconds

    def client():
        conn = http.client.HTTPConnection(HOST, port, timeout=30)
        n, bad, mine, got = 0, 0, [], 0
        while time.time() < stop_at:
            t0 = time.perf_counter()
            try:
                status, _ = request(conn, "GET", "/api/health")
            except (OSError, http.client.HTTPException):
                bad += 1
                conn.close()
                conn = http.client.HTTPConnection(HOST, port, timeout=30)
                continue
            got += 1
            if status == 200:
                n += 1
                mine.append((time.perf_counter() - t0) * 1000)
            else:
                bad += 1
        conn.close()
        with lock:
            count[0] += n
            errors[0] += bad
            answered[0] += got
            latencies.extend(mine)

    t0 = time.time()
    threads = [threading.Thread(target=client) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.time() - t0
    return {"clients": clients, "ok": count[0], "errors": errors[0], "answered": answered[0],
            "requests_per_s": round(answered[0] / wall, 1), "ok_per_s": round(count[0] / wall, 1),
            "p50_ms": round(percentile(latencies, 50), 2), "p99_ms": round(percentile(latencies, 99), 2)}


if __name__ == "__main__":
    sys.exit(main())
