#!/usr/bin/env python3
"""Soak test of `quadlab serve` (issue 7): many clients for a while, then the server must be as it was.

  tests/load/soak.py BINARY [--seconds 60] [--clients 64]       starts BINARY serve on a free port
  tests/load/soak.py --url http://127.0.0.1:8080 --pid PID      a server already running (same host)

The clients (python3 stdlib; spread over a few processes so that the GIL is not the bottleneck):
  - 1 prober: GET /api/health every 20 ms on its own process; its latency is the figure;
  - 40% REST: health, scenarios, POST /api/runs (hover, circle, sometimes flip), /api/lqr,
    /api/linearize, a bad spec (422);
  - 25% sessions: create, PATCH (Q, R, speed), commands (push, pause, resume, step), GET, delete;
  - 25% streams: a session each, its event stream read for 1-4 s (frames counted), then either
    closed cleanly or dropped mid-stream, sometimes resumed with Last-Event-ID; then delete;
  - the rest misbehave: slowloris heads (one header line every 2 s), bodies cut short, runs
    aborted before their answer.
Errors are answers other than the expected ones; the documented 429 (solve gate) and 503
(session / stream limit) are counted apart, not as errors.

Bounds (exit status 1 if one fails): 0 errors, /api/health p99 <= 50 ms (--p99-ms), RSS growth
<= 10% (--rss-growth) from the 10 s after the warm-up (--warmup, 20 s) to the last 10 s (medians
of samples every 0.5 s), and the server's
threads and open fds back to their baseline within --settle seconds after the clients leave.
It prints `uptime` before and after: latency figures depend on what else the machine runs.
"""
import argparse
import http.client
import json
import multiprocessing as mp
import os
import random
import socket
import statistics
import subprocess
import sys
import threading
import time


# ---------------------------------------------------------------- the server's side, from /proc

def proc_sample(pid):
    status = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            k, _, v = line.partition(":")
            status[k] = v.strip()
    fds = len(os.listdir(f"/proc/{pid}/fd"))
    return {"rss_kb": int(status["VmRSS"].split()[0]), "threads": int(status["Threads"]), "fds": fds}


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


# ---------------------------------------------------------------- clients

class Client:
    """One keep-alive HTTP/1.1 connection, reopened when the server closes it."""

    def __init__(self, host, port, timeout=15.0):
        self.host, self.port, self.timeout = host, port, timeout
        self.conn = None

    def request(self, method, path, body=None, headers=None):
        data = None if body is None else (body if isinstance(body, (bytes, str)) else json.dumps(body))
        hdrs = {"Content-Type": "application/json"} if data is not None else {}
        hdrs.update(headers or {})
        for attempt in range(2):
            if self.conn is None:
                self.conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
            try:
                self.conn.request(method, path, body=data, headers=hdrs)
                r = self.conn.getresponse()
                payload = r.read()
                if r.getheader("Connection", "").lower() == "close":
                    self.close()
                return r.status, payload
            except (http.client.RemoteDisconnected, BrokenPipeError, ConnectionResetError) as e:
                # The server may close a keep-alive connection between two requests (idle limit,
                # 100 requests per connection): a request that found it closed is sent again once.
                self.close()
                if attempt == 1:
                    raise e
        raise AssertionError("unreachable")

    def close(self):
        if self.conn is not None:
            self.conn.close()
            self.conn = None


class Stats:
    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {}     # "kind status" -> n
        self.errors = []     # descriptions (the first few are printed)
        self.error_count = 0
        self.limited = 0     # documented 429 / 503
        self.frames = 0
        self.health_ms = []  # every client's health latencies (the prober's are apart)

    def count(self, key, n=1):
        with self.lock:
            self.counts[key] = self.counts.get(key, 0) + n

    def error(self, what):
        with self.lock:
            self.error_count += 1
            if len(self.errors) < 20:
                self.errors.append(what)

    def snapshot(self):
        with self.lock:
            return {"counts": dict(self.counts), "errors": list(self.errors), "error_count": self.error_count,
                    "limited": self.limited, "frames": self.frames, "health_ms": list(self.health_ms)}


def check(stats, kind, status, body, ok=(200,), limited=(429, 503)):
    stats.count(f"{kind} {status}")
    if status in ok:
        return True
    if status in limited:
        with stats.lock:
            stats.limited += 1
        return False
    stats.error(f"{kind}: {status} {body[:200]!r}")
    return False


RUN_BODIES = [
    {"scenario": "hover", "horizon": 200},
    {"scenario": "hover", "horizon": 400, "disturbance": {"enabled": True, "seed": 3}},
    {"scenario": "circle", "horizon": 300},
]


def rest_client(host, port, stop, stats, rng, think):
    c = Client(host, port)
    while not stop.is_set():
        x = rng.random()
        if x < 0.25:
            t0 = time.monotonic()
            s, b = c.request("GET", "/api/health")
            with stats.lock:
                stats.health_ms.append((time.monotonic() - t0) * 1000)
            check(stats, "health", s, b)
        elif x < 0.35:
            check(stats, "scenarios", *c.request("GET", "/api/scenarios"))
        elif x < 0.65:
            check(stats, "runs", *c.request("POST", "/api/runs", rng.choice(RUN_BODIES)))
        elif x < 0.68:
            check(stats, "runs flip", *c.request("POST", "/api/runs", {"scenario": "flip"}))
        elif x < 0.80:
            check(stats, "lqr", *c.request("POST", "/api/lqr", {"Q": [rng.uniform(1, 100) for _ in range(6)], "R": [1, 1]}))
        elif x < 0.92:
            check(stats, "linearize", *c.request("POST", "/api/linearize", {"z": [0, 0, 0, 0, rng.uniform(-1, 1), 0]}))
        else:
            check(stats, "bad spec", *c.request("POST", "/api/runs", {"controller": {"R": [1, 0]}}), ok=(422,))
        time.sleep(rng.uniform(0, think))
    c.close()


def create_session(c, stats, rng, stop):
    """A session id, or None when stopping; 503/429 (limits) wait and try again."""
    while not stop.is_set():
        spec = {"scenario": rng.choice(["hover", "hover", "circle"]), "horizon": 600}
        s, b = c.request("POST", "/api/sessions", {"spec": spec, "speed": rng.choice([1, 2])})
        if check(stats, "session create", s, b, ok=(201,)):
            return json.loads(b)["id"]
        time.sleep(rng.uniform(0.2, 0.6))
    return None


def session_client(host, port, stop, stats, rng, think):
    c = Client(host, port)
    while not stop.is_set():
        sid = create_session(c, stats, rng, stop)
        if sid is None:
            break
        path = f"/api/sessions/{sid}"
        end = time.monotonic() + rng.uniform(2, 6)
        while time.monotonic() < end and not stop.is_set():
            x = rng.random()
            if x < 0.35:
                body = {"spec": {"controller": {"R": [rng.uniform(0.1, 10), rng.uniform(0.1, 10)]}}}
                if rng.random() < 0.2:
                    body["speed"] = rng.choice([0.5, 1, 2])
                check(stats, "session patch", *c.request("PATCH", path, body))
            elif x < 0.6:
                action = rng.choice(["push", "push", "pause", "resume", "step"])
                cmd = {"action": action}
                if action == "push":
                    cmd["impulse"] = [rng.uniform(-1, 1) for _ in range(3)]
                check(stats, "session command", *c.request("POST", path + "/commands", cmd))
            else:
                check(stats, "session get", *c.request("GET", path))
            time.sleep(rng.uniform(0, think * 3))
        check(stats, "session delete", *c.request("DELETE", path), ok=(204,))
    c.close()


def read_stream(host, port, sid, stats, rng, seconds, last_id=None):
    """Reads the session's event stream for `seconds`; returns the last event id seen."""
    s = socket.create_connection((host, port), timeout=10)
    head = f"GET /api/sessions/{sid}/events HTTP/1.1\r\nHost: soak\r\nAccept: text/event-stream\r\n"
    if last_id is not None:
        head += f"Last-Event-ID: {last_id}\r\n"
    s.sendall((head + "\r\n").encode())
    buf = b""
    status = None
    end = time.monotonic() + seconds
    frames = 0
    try:
        while time.monotonic() < end:
            chunk = s.recv(65536)
            if not chunk:
                break
            buf += chunk
            if status is None and b"\r\n\r\n" in buf:
                line = buf.split(b"\r\n", 1)[0]
                status = int(line.split()[1])
                if status != 200:
                    break
                buf = buf.split(b"\r\n\r\n", 1)[1]
            if status == 200:
                frames += buf.count(b"event: frame")
                for line in buf.split(b"\n"):
                    if line.startswith(b"id: "):
                        last_id = line[4:].strip().decode()
                buf = buf[buf.rfind(b"\n") + 1:] if b"\n" in buf else buf
    except socket.timeout:
        stats.error(f"stream {sid}: no data for 10 s")
    finally:
        if rng.random() < 0.5:
            s.shutdown(socket.SHUT_RDWR)  # a clean close ...
        s.close()                          # ... or just dropped, mid-frame
    if status is None:
        stats.error(f"stream {sid}: no response head")
    elif status == 200:
        stats.count("stream 200")
        with stats.lock:
            stats.frames += frames
        if frames == 0 and seconds >= 1:
            stats.error(f"stream {sid}: no frame in {seconds:.1f} s")
    else:
        check(stats, "stream", status, buf, ok=())
    return last_id


def stream_client(host, port, stop, stats, rng, think):
    c = Client(host, port)
    while not stop.is_set():
        sid = create_session(c, stats, rng, stop)
        if sid is None:
            break
        last = read_stream(host, port, sid, stats, rng, rng.uniform(1, 4))
        if rng.random() < 0.4 and not stop.is_set():
            read_stream(host, port, sid, stats, rng, rng.uniform(0.5, 2), last_id=last)
        check(stats, "session delete", *c.request("DELETE", f"/api/sessions/{sid}"), ok=(204,))
    c.close()


def rude_client(host, port, stop, stats, rng, think):
    while not stop.is_set():
        x = rng.random()
        try:
            s = socket.create_connection((host, port), timeout=15)
            if x < 0.4:
                # Slowloris: a header line every 2 s; the server gives up 10 s after the first byte.
                s.sendall(b"GET /api/health HTTP/1.1\r\n")
                t0 = time.monotonic()
                got = b""
                while not stop.is_set():
                    try:
                        s.sendall(b"X-Slow: 1\r\n")
                    except (BrokenPipeError, ConnectionResetError):
                        break
                    s.settimeout(2)
                    try:
                        got = s.recv(4096)
                        break  # 408 (or a close): the server did not wait for ever
                    except socket.timeout:
                        pass
                    if time.monotonic() - t0 > 20:
                        stats.error("slowloris: held for more than 20 s")
                        break
                stats.count("slowloris " + (got[9:12].decode() if got.startswith(b"HTTP/1.1 ") else "closed"))
            elif x < 0.7:
                # A body cut short: the head promises 1000 bytes, 10 arrive, then the client leaves.
                s.sendall(b"POST /api/runs HTTP/1.1\r\nHost: soak\r\nContent-Type: application/json\r\n"
                          b"Content-Length: 1000\r\n\r\n{\"horizon\"")
                time.sleep(rng.uniform(0, 0.5))
                stats.count("cut body")
            else:
                # A run abandoned before its answer.
                body = json.dumps({"scenario": "flip"}).encode()
                s.sendall(b"POST /api/runs HTTP/1.1\r\nHost: soak\r\nContent-Type: application/json\r\n"
                          b"Content-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body)
                time.sleep(rng.uniform(0, 0.01))
                stats.count("aborted run")
            s.close()
        except OSError as e:
            stats.error(f"rude client: {e!r}")
        time.sleep(rng.uniform(0, 0.2))


ROLES = {"rest": rest_client, "session": session_client, "stream": stream_client, "rude": rude_client}


def roles_for(n_clients):
    """The mix for n clients besides the prober: 40% REST, 25% sessions, 25% streams, 10% rude."""
    n = n_clients - 1
    rude = max(1, n // 10)
    stream = n // 4
    session = n // 4
    rest = n - rude - stream - session
    return ["rest"] * rest + ["session"] * session + ["stream"] * stream + ["rude"] * rude


def worker_process(host, port, roles, seed, seconds, think, out):
    stop = threading.Event()
    stats = Stats()
    threads = []
    for i, role in enumerate(roles):
        rng = random.Random(seed * 1000 + i)

        def run(role=role, rng=rng):
            try:
                ROLES[role](host, port, stop, stats, rng, think)
            except Exception as e:  # noqa: BLE001 - any failure of a client is an error of the run
                stats.error(f"{role} client died: {e!r}")
        t = threading.Thread(target=run, daemon=True)
        t.start()
        threads.append(t)
    time.sleep(seconds)
    stop.set()
    for t in threads:
        t.join(30)
    alive = sum(t.is_alive() for t in threads)
    if alive:
        stats.error(f"{alive} client threads still busy 30 s after the end")
    out.put(stats.snapshot())


def prober_process(host, port, seconds, interval, out):
    c = Client(host, port, timeout=10)
    samples = []  # (seconds since start, ms)
    errors = []
    start = time.monotonic()
    while time.monotonic() - start < seconds:
        t0 = time.monotonic()
        try:
            s, b = c.request("GET", "/api/health")
            if s != 200:
                errors.append(f"health {s}")
        except OSError as e:
            errors.append(f"health: {e!r}")
            c.close()
        samples.append((t0 - start, (time.monotonic() - t0) * 1000))
        time.sleep(max(0.0, interval - (time.monotonic() - t0)))
    out.put({"samples": samples, "errors": errors})


# ---------------------------------------------------------------- the run

def percentile(xs, p):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(p / 100 * (len(xs) - 1))))]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary", nargs="?", help="a quadlab binary to start (serve --port 0)")
    ap.add_argument("--url", help="a running server, e.g. http://127.0.0.1:8080 (with --pid)")
    ap.add_argument("--pid", type=int, help="the running server's pid, for /proc")
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--clients", type=int, default=64)
    ap.add_argument("--warmup", type=float, default=20,
                    help="seconds of load before the RSS reference (the allocator's arenas fill up in about 20 s)")
    ap.add_argument("--processes", type=int, default=4, help="client processes (the prober has its own)")
    ap.add_argument("--think-ms", type=float, default=20, help="a client's pause between requests, at most")
    ap.add_argument("--p99-ms", type=float, default=50)
    ap.add_argument("--rss-growth", type=float, default=0.10)
    ap.add_argument("--settle", type=float, default=20, help="seconds for threads and fds to return")
    args = ap.parse_args()

    server = None
    if args.binary:
        server = subprocess.Popen([args.binary, "serve", "--port", "0", "--web-root", "/nonexistent",
                                   "--allow-host", "soak"],  # the raw clients' Host
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = server.stdout.readline()
        if "serving" not in line:
            sys.exit(f"soak: the server did not start: {line!r}")
        host, port, pid = "127.0.0.1", int(line.rsplit(":", 1)[1].strip("/\n")), server.pid
    elif args.url and args.pid:
        hostport = args.url.split("//", 1)[-1].rstrip("/")
        host, port, pid = hostport.rsplit(":", 1)[0], int(hostport.rsplit(":", 1)[1]), args.pid
    else:
        ap.error("give a BINARY, or --url and --pid")

    try:
        return run(args, host, port, pid, server)
    finally:
        if server is not None:
            server.terminate()
            try:
                server.wait(10)
            except subprocess.TimeoutExpired:
                server.kill()


def run(args, host, port, pid, server):
    print(f"soak: {args.clients} clients for {args.seconds:.0f} s against {host}:{port} (pid {pid})")
    print(f"soak: before: {uptime()}")
    # Warm the code paths that allocate once (scenario tables, the first plans), then the baseline.
    c = Client(host, port)
    for method, path, body in [("GET", "/api/health", None), ("GET", "/api/scenarios", None),
                               ("POST", "/api/runs", {"scenario": "hover", "horizon": 50})]:
        c.request(method, path, body)
    c.close()
    time.sleep(0.5)
    base = proc_sample(pid)
    print(f"soak: baseline: RSS {base['rss_kb'] / 1024:.1f} MiB, {base['threads']} threads, {base['fds']} fds")

    roles = roles_for(args.clients)
    out = mp.Queue()
    procs = [mp.Process(target=prober_process, args=(host, port, args.seconds, 0.02, out))]
    for k in range(args.processes):
        mine = roles[k::args.processes]
        if mine:
            procs.append(mp.Process(target=worker_process,
                                    args=(host, port, mine, k + 1, args.seconds, args.think_ms / 1000, out)))
    t_start = time.monotonic()
    for p in procs:
        p.start()

    samples = []  # (t, sample)
    while time.monotonic() - t_start < args.seconds:
        samples.append((time.monotonic() - t_start, proc_sample(pid)))
        time.sleep(0.5)
    results = [out.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(10)
    t_end = time.monotonic() - t_start

    # After the clients: wait for threads and fds to return to the baseline.
    settled_at, after = None, None
    t0 = time.monotonic()
    while time.monotonic() - t0 < args.settle:
        after = proc_sample(pid)
        if after["threads"] <= base["threads"] and after["fds"] <= base["fds"]:
            settled_at = time.monotonic() - t0
            break
        time.sleep(0.25)
    c = Client(host, port)
    _, health = c.request("GET", "/api/health")
    c.close()
    sessions_left = json.loads(health).get("sessions")

    # Figures.
    probe = next(r for r in results if "samples" in r)
    loads = [r for r in results if "counts" in r]
    counts, errors = {}, list(probe["errors"])
    error_count = len(probe["errors"])
    limited = frames = 0
    client_health = []
    for r in loads:
        for k, v in r["counts"].items():
            counts[k] = counts.get(k, 0) + v
        errors += r["errors"]
        error_count += r["error_count"]
        limited += r["limited"]
        frames += r["frames"]
        client_health += r["health_ms"]
    lat = [ms for _, ms in probe["samples"]]
    windows = []
    for w0 in range(0, int(args.seconds), 10):
        w = [ms for t, ms in probe["samples"] if w0 <= t < w0 + 10]
        if w:
            windows.append((w0, percentile(w, 99)))
    # Medians over 10 s, so that what is in flight at one instant (responses, frame buffers of the
    # live sessions, session threads' stacks) does not decide: right after the warm-up, and at the end.
    warm = [s["rss_kb"] for t, s in samples if args.warmup <= t < args.warmup + 10]
    tail = [s["rss_kb"] for t, s in samples if t >= args.seconds - 10]
    rss_warm = statistics.median(warm) if warm else samples[0][1]["rss_kb"]
    rss_end = statistics.median(tail) if tail else samples[-1][1]["rss_kb"]
    rss_peak = max(s["rss_kb"] for _, s in samples)
    growth = (rss_end - rss_warm) / rss_warm
    peak_threads = max(s["threads"] for _, s in samples)
    peak_fds = max(s["fds"] for _, s in samples)
    total = sum(counts.values())

    print(f"soak: after: {uptime()}")
    print(f"soak: {total} client operations in {t_end:.1f} s ({total / t_end:.0f}/s), {frames} frames streamed, "
          f"{limited} documented 429/503, {error_count} errors")
    for k in sorted(counts):
        print(f"  {k}: {counts[k]}")
    print(f"soak: /api/health (prober, every 20 ms, {len(lat)} requests): p50 {percentile(lat, 50):.1f} ms, "
          f"p99 {percentile(lat, 99):.1f} ms, max {max(lat):.1f} ms; per 10 s p99: "
          + ", ".join(f"{p:.1f}" for _, p in windows))
    if client_health:
        print(f"soak: /api/health (load clients, {len(client_health)} requests): p50 {percentile(client_health, 50):.1f} ms, "
              f"p99 {percentile(client_health, 99):.1f} ms")
    series = [f"{s['rss_kb'] / 1024:.0f}" for t, s in samples if int(t * 2) % 20 == 0]  # every 10 s
    print(f"soak: RSS every 10 s (MiB): {' '.join(series)}")
    print(f"soak: RSS {rss_warm / 1024:.1f} MiB after warm-up, {rss_end / 1024:.1f} MiB at the end "
          f"({growth * 100:+.1f}%), peak {rss_peak / 1024:.1f} MiB")
    print(f"soak: threads {base['threads']} before, peak {peak_threads}, {after['threads']} after; "
          f"fds {base['fds']} before, peak {peak_fds}, {after['fds']} after"
          + (f" (back in {settled_at:.1f} s)" if settled_at is not None else f" (not back within {args.settle:.0f} s)")
          + f"; sessions left: {sessions_left}")

    failures = []
    if error_count:
        failures.append(f"{error_count} errors, e.g. " + "; ".join(errors[:5]))
    if percentile(lat, 99) > args.p99_ms:
        failures.append(f"health p99 {percentile(lat, 99):.1f} ms > {args.p99_ms:.0f} ms")
    if growth > args.rss_growth:
        failures.append(f"RSS grew {growth * 100:.1f}% > {args.rss_growth * 100:.0f}%")
    if settled_at is None:
        failures.append("threads or fds did not return to the baseline")
    if sessions_left:
        failures.append(f"{sessions_left} sessions left")
    if server is not None and server.poll() is not None:
        failures.append(f"the server exited ({server.returncode})")
    for f in failures:
        print(f"soak: FAIL: {f}")
    if not failures:
        print("soak: PASS")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
