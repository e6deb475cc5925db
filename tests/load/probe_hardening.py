#!/usr/bin/env python3
"""Issue 7's first four defects, probed against a running `quadlab serve` binary on loopback.

  tests/load/probe_hardening.py BINARY [BINARY ...]

Starts each binary on a free port (20 workers, 4 sessions), sends each probe once, prints one line
per probe and binary, and stops the server. Bounded: a few hundred sockets, a few seconds each.
"""
import json
import socket
import subprocess
import sys
import time
import urllib.request


def start(binary):
    p = subprocess.Popen([binary, "serve", "--port", "0", "--threads", "20", "--max-sessions", "4",
                          "--web-root", "/nonexistent", "--allow-host", "x"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = p.stdout.readline()
    return p, int(line.rsplit(":", 1)[1].strip("/\n"))


def raw(port, data, timeout=3.0):
    """Sends data, reads until close or timeout; returns (bytes received, closed by the server)."""
    s = socket.create_connection(("127.0.0.1", port))
    s.settimeout(timeout)
    s.sendall(data)
    got, closed = b"", False
    try:
        while True:
            chunk = s.recv(65536)
            if not chunk:
                closed = True
                break
            got += chunk
    except (socket.timeout, ConnectionResetError):
        pass
    s.close()
    return got, closed


def status_of(got):
    return int(got[9:12]) if got.startswith(b"HTTP/1.1 ") else 0


def http(port, method, path, body=None, timeout=3.0):
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", method=method,
                                 data=None if body is None else json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def probe_deep_json(port, proc):
    body = ('{"model":{"mass":' + "[" * 100000 + "]" * 100000 + "}}").encode()
    got, _ = raw(port, b"POST /api/runs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: "
                 + str(len(body)).encode() + b"\r\nConnection: close\r\n\r\n" + body)
    time.sleep(0.2)
    alive = proc.poll() is None
    return f"status {status_of(got)}, server {'alive' if alive else 'DEAD (exit %s)' % proc.returncode}"


def probe_desync(port, proc):
    _, created = http(port, "POST", "/api/sessions", {"spec": {"scenario": "hover"}})
    sid = json.loads(created)["id"]
    smuggled = f"DELETE /api/sessions/{sid} HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n".encode()
    got, closed = raw(port, b"POST /api/nope HTTP/1.1\r\nHost: x\r\nContent-Length: " + str(len(smuggled)).encode()
                      + b"\r\n\r\n" + smuggled)
    status, _ = http(port, "GET", f"/api/sessions/{sid}")
    return (f"{got.count(b'HTTP/1.1 ')} answer(s), {'closed' if closed else 'kept open'}, "
            f"session afterwards: {status} ({'smuggled DELETE ran' if status == 404 else 'intact'})")


def probe_starvation(port, proc):
    silent = []
    for _ in range(60):
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(b"POST /api/runs HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"hori")
        silent.append(s)
    time.sleep(0.2)
    t0 = time.monotonic()
    try:
        status, _ = http(port, "GET", "/api/health", timeout=2.0)
        result = f"health {status} in {1000 * (time.monotonic() - t0):.0f} ms with 60 silent clients"
    except Exception as e:  # noqa: BLE001 — a timeout is the finding
        result = f"health FAILED ({type(e).__name__}) after {1000 * (time.monotonic() - t0):.0f} ms with 60 silent clients"
    for s in silent:
        s.close()
    return result


def probe_chunked_case(port, proc):
    _, created = http(port, "POST", "/api/sessions", {"spec": {"scenario": "hover"}})
    sid = json.loads(created)["id"]
    body = b'{"action":"pause"}'
    got, _ = raw(port, f"POST /api/sessions/{sid}/commands HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                 "Transfer-Encoding: Chunked\r\nConnection: close\r\n\r\n".encode()
                 + f"{len(body):x}\r\n".encode() + body + b"\r\n0\r\n\r\n")
    http(port, "DELETE", f"/api/sessions/{sid}")
    return f"'Transfer-Encoding: Chunked' → {status_of(got)} (411 expected)"


def main():
    for binary in sys.argv[1:]:
        print(f"== {binary}")
        for probe in (probe_desync, probe_starvation, probe_chunked_case, probe_deep_json):
            proc, port = start(binary)
            try:
                print(f"  {probe.__name__[6:]:>13}: {probe(port, proc)}")
            finally:
                proc.terminate()
                proc.wait(timeout=10)


if __name__ == "__main__":
    main()
