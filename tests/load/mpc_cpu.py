#!/usr/bin/env python3
"""CPU cost of live MPC sessions (issue 9): K sessions re-planning continuously, no streams.

  tests/load/mpc_cpu.py BINARY [--sessions 1 8 32] [--seconds 5] [--scenario circle]

For each K it starts BINARY serve on a free port, creates K `mpc` sessions of the scenario, lets
them fly for a second, then measures over --seconds: the server's CPU time (utime + stime from
/proc), the sim steps and the re-solves (the views' `step` and `solves.completed`). It prints
per-session CPU in % of one core and re-plans per second, and `uptime` first: the figures depend
on what else the machine runs.
"""
import argparse
import http.client
import json
import os
import socket
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(port, method, path, body=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request(method, path, json.dumps(body) if body is not None else None,
              {"Content-Type": "application/json"} if body is not None else {})
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, json.loads(data) if data else None


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def measure(binary, sessions, seconds, scenario):
    port = free_port()
    server = subprocess.Popen([binary, "serve", "--port", str(port), "--max-sessions", str(max(sessions, 1))],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            try:
                if request(port, "GET", "/api/health")[0] == 200:
                    break
            except OSError:
                time.sleep(0.05)
        ids = []
        for _ in range(sessions):
            status, view = request(port, "POST", "/api/sessions",
                                   {"spec": {"scenario": scenario, "controller": {"type": "mpc"}}})
            if status != 201:
                sys.exit(f"create: {status} {view}")
            ids.append(view["id"])
        time.sleep(1.0)
        views0 = [request(port, "GET", f"/api/sessions/{i}")[1] for i in ids]
        cpu0, t0 = cpu_seconds(server.pid), time.monotonic()
        time.sleep(seconds)
        cpu1, t1 = cpu_seconds(server.pid), time.monotonic()
        views1 = [request(port, "GET", f"/api/sessions/{i}")[1] for i in ids]
        wall = t1 - t0
        steps = sum(b["step"] - a["step"] for a, b in zip(views0, views1))
        solves = sum(b["solves"]["completed"] - a["solves"]["completed"] for a, b in zip(views0, views1))
        lost = sum(1 for v in views1 if v.get("tracking") != "on_plan")
        return {
            "sessions": sessions,
            "cpu_percent_per_session": 100.0 * (cpu1 - cpu0) / wall / sessions,
            "replans_per_second_per_session": solves / wall / sessions,
            "steps_per_second_per_session": steps / wall / sessions,
            "not_on_plan": lost,
        }
    finally:
        server.terminate()
        server.wait(timeout=10)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--sessions", type=int, nargs="+", default=[1, 8, 32])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--scenario", default="circle")
    a = ap.parse_args()
    print("uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    for k in a.sessions:
        r = measure(a.binary, k, a.seconds, a.scenario)
        print(f"{r['sessions']:3d} sessions: {r['cpu_percent_per_session']:5.2f} % of a core each, "
              f"{r['replans_per_second_per_session']:6.1f} re-plans/s, {r['steps_per_second_per_session']:6.1f} steps/s, "
              f"{r['not_on_plan']} not on_plan")


if __name__ == "__main__":
    main()
