#!/usr/bin/env python3
"""scripts/nginx/quadlab.conf in front of a real quadlab server: REST, errors and event streams.

  tests/proxy/test_nginx.py BINARY [--conf scripts/nginx/quadlab.conf] [--nginx /usr/sbin/nginx] [--token]

Starts BINARY serve on a free loopback port and Debian's nginx as a non-root user (nobody, when
run as root) with a temporary prefix, the config's `listen 80;` and upstream `127.0.0.1:8080`
replaced by free ports; quadlab gets `--allow-host 127.0.0.1`, the name nginx passes on (the
README's setup passes its public name), and with --token a token that every request carries.
Checks, through nginx:
  - access: a foreign Host or Origin is refused (403), the proxy's own origin is served; with
    --token, no token is a 401 and the /?token= link's cookie comes through and works;
  - REST: /api/health, a run (the same JSON as straight from the server), the OpenAPI document;
  - errors pass through as quadlab's JSON: 422 naming the field, 404, 405 with Allow, and a body
    over 1 MiB (413, in the same shape, whether nginx or quadlab refuses it);
  - an event stream: the first frame within 1 s, frames arriving one by one (at least 20 separate
    arrivals in 1.5 s, none more than 0.5 s apart: nothing buffers them), and the stream ending
    when the session is deleted.
Exits 1 on the first failed check, printing what it saw; 0 with a summary line.
"""
import argparse
import http.client
import json
import os
import pwd
import shutil
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fail(msg):
    print(f"proxy test: FAIL: {msg}")
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


TOKEN = None  # with --token: quadlab's token, sent with every request() unless told otherwise


def request(port, method, path, body=None, headers=None, timeout=10, token=True):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    hdrs = dict(headers or {})
    if TOKEN and token:
        hdrs.setdefault("Authorization", f"Bearer {TOKEN}")
    if body is not None and "Content-Type" not in hdrs:
        hdrs["Content-Type"] = "application/json"
    data = body if body is None or isinstance(body, (bytes, str)) else json.dumps(body)
    c.request(method, path, body=data, headers=hdrs)
    r = c.getresponse()
    payload = r.read()
    c.close()
    return r.status, {k.lower(): v for k, v in r.getheaders()}, payload


def error_of(status, headers, payload, want_status, want_code, want_field):
    expect(status == want_status, f"status {status}, want {want_status}: {payload[:300]!r}")
    expect(headers.get("content-type", "").startswith("application/json"), f"content type {headers.get('content-type')}")
    e = json.loads(payload)["error"]
    expect(e["code"] == want_code and e.get("field") == want_field, f"error {e}, want {want_code} on {want_field}")
    return e


def start_server(binary):
    access = ["--allow-host", "127.0.0.1"] + (["--token", TOKEN] if TOKEN else [])
    p = subprocess.Popen([binary, "serve", "--port", "0", "--web-root", "/nonexistent"] + access,
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line = p.stdout.readline()
    if "serving" not in line:
        p.kill()
        fail(f"quadlab did not start: {line!r}")
    return p, int(line.split("?")[0].rsplit(":", 1)[1].strip("/\n"))


def start_nginx(nginx, conf_path, upstream_port, tmp):
    listen_port = free_port()
    conf = open(conf_path).read()
    expect("listen 80;" in conf and "server 127.0.0.1:8080;" in conf,
           f"{conf_path}: no `listen 80;` or `server 127.0.0.1:8080;` to point at the test's ports")
    conf = conf.replace("listen 80;", f"listen 127.0.0.1:{listen_port};")
    conf = conf.replace("server 127.0.0.1:8080;", f"server 127.0.0.1:{upstream_port};")
    with open(os.path.join(tmp, "quadlab.conf"), "w") as f:
        f.write(conf)
    with open(os.path.join(tmp, "nginx.conf"), "w") as f:
        f.write(f"""daemon off;
worker_processes 1;
pid {tmp}/nginx.pid;
error_log {tmp}/error.log info;
events {{ worker_connections 256; }}
http {{
    include /etc/nginx/mime.types;
    access_log {tmp}/access.log;
    client_body_temp_path {tmp}/client_body;
    proxy_temp_path {tmp}/proxy;
    fastcgi_temp_path {tmp}/fastcgi;
    uwsgi_temp_path {tmp}/uwsgi;
    scgi_temp_path {tmp}/scgi;
    include {tmp}/quadlab.conf;
}}
""")
    kwargs = {}
    if os.getuid() == 0:  # never as root: as nobody, who must own the prefix
        nobody = pwd.getpwnam("nobody")
        for dirpath, dirnames, filenames in os.walk(tmp):
            for name in [dirpath] + [os.path.join(dirpath, n) for n in filenames]:
                os.chown(name, nobody.pw_uid, nobody.pw_gid)
        kwargs = {"user": nobody.pw_uid, "group": nobody.pw_gid, "extra_groups": []}
    cmd = [nginx, "-p", tmp, "-c", os.path.join(tmp, "nginx.conf"), "-e", os.path.join(tmp, "error.log")]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, **kwargs)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        if p.poll() is not None:
            fail(f"nginx exited {p.returncode}: {p.stderr.read()} {open(os.path.join(tmp, 'error.log')).read()[-2000:]}")
        try:
            socket.create_connection(("127.0.0.1", listen_port), timeout=0.2).close()
            return p, listen_port
        except OSError:
            time.sleep(0.05)
    p.kill()
    fail("nginx did not listen within 10 s")


def check_rest(port, direct):
    s, h, b = request(port, "GET", "/api/health")
    expect(s == 200 and json.loads(b)["status"] == "ok", f"health: {s} {b[:200]!r}")
    body = {"scenario": "hover", "horizon": 20, "disturbance": {"enabled": True, "seed": 7}}
    s, h, b = request(port, "POST", "/api/runs", body)
    expect(s == 200, f"run: {s} {b[:300]!r}")
    s2, _, b2 = request(direct, "POST", "/api/runs", body)
    via, straight = json.loads(b), json.loads(b2)
    for k in ("z", "u", "t", "metrics", "spec"):  # not solver: it has the solve's time
        expect(via.get(k) == straight.get(k) and via.get(k) is not None,
               f"a run through nginx differs from the same run straight from quadlab in {k!r}")
    s, h, b = request(port, "POST", "/api/runs?format=csv", {"scenario": "hover", "horizon": 3})
    expect(s == 200 and h.get("content-type", "").startswith("text/csv") and len(b.decode().strip().splitlines()) == 5,
           f"csv run: {s} {h.get('content-type')} {b[:200]!r}")
    s, h, b = request(port, "GET", "/api/openapi.json")
    expect(s == 200 and "openapi" in json.loads(b), f"openapi: {s}")


def check_access(port):
    error_of(*request(port, "GET", "/api/scenarios", headers={"Host": "evil.example"}), 403, "forbidden", "Host")
    evil = {"Origin": "https://evil.example"}
    error_of(*request(port, "POST", "/api/runs", {"horizon": 3}, headers=evil), 403, "forbidden", "Origin")
    s, _, b = request(port, "POST", "/api/runs", {"horizon": 3}, headers={"Origin": f"http://127.0.0.1:{port}"})
    expect(s == 200, f"a POST from the proxy's own origin: {s} {b[:200]!r}")
    if not TOKEN:
        return
    error_of(*request(port, "GET", "/api/scenarios", token=False), 401, "unauthorized", "Authorization")
    s, h, _ = request(port, "GET", f"/?token={TOKEN}", token=False)
    cookie = h.get("set-cookie", "")
    expect(s == 303 and h.get("location") == "/" and "HttpOnly" in cookie, f"login: {s} {h}")
    s, _, b = request(port, "GET", "/api/scenarios", headers={"Cookie": cookie.split(";")[0]}, token=False)
    expect(s == 200, f"with the login's cookie: {s} {b[:200]!r}")


def check_errors(port):
    error_of(*request(port, "POST", "/api/runs", {"controller": {"R": [1, 0]}}), 422, "invalid_field", "controller.R[1]")
    error_of(*request(port, "POST", "/api/runs", '{"horizon": 3,'), 400, "bad_json", None)
    error_of(*request(port, "GET", "/api/nope"), 404, "not_found", None)
    s, h, b = request(port, "PUT", "/api/runs")
    error_of(s, h, b, 405, "method_not_allowed", None)
    expect(h.get("allow") == "POST", f"405 Allow: {h.get('allow')}")
    # Just over quadlab's 1 MiB: refused by nginx (client_max_body_size), in quadlab's shape.
    big = '{"pad": "' + "x" * (1 << 20) + '"}'
    error_of(*request(port, "POST", "/api/runs", big), 413, "payload_too_large", None)
    error_of(*request(port, "POST", "/api/sessions", {"spec": {"model": {"dt": 1e-9}}}), 422, "invalid_field", "spec.model.dt")


def check_stream(port):
    s, h, b = request(port, "POST", "/api/sessions", {"spec": {"scenario": "hover", "horizon": 3000}, "speed": 1})
    expect(s == 201, f"session create: {s} {b[:300]!r}")
    sid = json.loads(b)["id"]
    sock = socket.create_connection(("127.0.0.1", port), timeout=5)
    t0 = time.monotonic()
    auth = f"Authorization: Bearer {TOKEN}\r\n" if TOKEN else ""
    sock.sendall(f"GET /api/sessions/{sid}/events HTTP/1.1\r\nHost: 127.0.0.1\r\n{auth}Accept: text/event-stream\r\n\r\n".encode())
    buf = b""
    arrivals = []  # times of the reads that brought at least one new frame
    frames = 0
    first_frame = None
    while time.monotonic() - t0 < 1.5:
        sock.settimeout(max(0.05, 1.5 - (time.monotonic() - t0)))
        try:
            chunk = sock.recv(65536)
        except socket.timeout:
            break
        if not chunk:
            fail(f"the stream closed early: {buf[:300]!r}")
        buf += chunk
        n = buf.count(b"event: frame")
        if n > frames:
            now = time.monotonic() - t0
            arrivals.append(now)
            first_frame = first_frame if first_frame is not None else now
            frames = n
    head = buf.split(b"\r\n\r\n", 1)[0].decode(errors="replace")
    expect(head.startswith("HTTP/1.1 200"), f"stream head: {head}")
    expect("text/event-stream" in head.lower(), f"stream content type: {head}")
    expect(first_frame is not None and first_frame < 1.0, f"first frame after {first_frame} s (buffered?)")
    gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
    expect(len(arrivals) >= 20, f"frames arrived in only {len(arrivals)} reads in 1.5 s ({frames} frames): buffered?")
    expect(max(gaps) < 0.5, f"a gap of {max(gaps):.2f} s between frames: buffered?")
    # Deleting the session ends its stream, through nginx too: the last chunk (nginx may keep the
    # connection itself open for the next request), or the connection closed.
    s, _, _ = request(port, "DELETE", f"/api/sessions/{sid}")
    expect(s == 204, f"delete: {s}")
    t1 = time.monotonic()
    sock.settimeout(5)
    tail = buf[-16:]
    try:
        while not tail.endswith(b"\r\n0\r\n\r\n"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            tail = (tail + chunk)[-16:]
    except socket.timeout:
        fail("the stream did not end within 5 s of its session's deletion")
    sock.close()
    return frames, first_frame, len(arrivals), max(gaps), time.monotonic() - t1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    ap.add_argument("--conf", default=os.path.join(ROOT, "scripts", "nginx", "quadlab.conf"))
    ap.add_argument("--nginx", default=shutil.which("nginx") or "/usr/sbin/nginx")
    ap.add_argument("--token", action="store_true", help="serve with a token; every request carries it")
    args = ap.parse_args()
    global TOKEN
    TOKEN = "nginx-test-token-5f3a" if args.token else None
    expect(os.path.exists(args.nginx), f"no nginx at {args.nginx} (apt-get install nginx; scripts/setup.sh does)")

    server, upstream = start_server(args.binary)
    tmp = tempfile.mkdtemp(prefix="quadlab-nginx-")
    nginx = None
    try:
        nginx, port = start_nginx(args.nginx, args.conf, upstream, tmp)
        check_access(port)
        check_rest(port, upstream)
        check_errors(port)
        frames, first, reads, gap, close_s = check_stream(port)
        expect(server.poll() is None, "quadlab exited")
        print(f"proxy test: ok{' (with a token)' if TOKEN else ''}: nginx on :{port} -> quadlab on :{upstream}; REST and errors pass through; "
              f"stream: first frame after {first * 1000:.0f} ms, {frames} frames in {reads} reads over 1.5 s "
              f"(largest gap {gap * 1000:.0f} ms), closed {close_s * 1000:.0f} ms after DELETE")
        return 0
    finally:
        if nginx is not None:
            nginx.terminate()
            try:
                nginx.wait(5)
            except subprocess.TimeoutExpired:
                nginx.kill()
        server.terminate()
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
