#!/usr/bin/env python3
"""The memory of big responses goes back (issue 7, item 10).

  tests/load/response_memory.py BINARY [--rounds 4] [--limit-mb 150]

Starts BINARY serve on a free port, then in each round 8 clients at once POST the largest run the
API accepts (hover, horizon 100000: a 7.4 MB answer; the solve gate answers some with 429). After
the last round the server's resident memory must be under --limit-mb. Before the server trimmed
the heap after such answers it held 361, 569, 667 and 812 MB after rounds 1 to 4.
Exit 1 when the bound fails, 2 when the server does not start.
"""
import argparse
import json
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def post_run(url, body, answers):
    req = urllib.request.Request(url + "/api/runs", data=body, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            answers.append((r.status, len(r.read())))
    except urllib.error.HTTPError as e:
        answers.append((e.code, 0))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--limit-mb", type=float, default=150.0)
    args = ap.parse_args()
    server = subprocess.Popen([args.binary, "serve", "--port", "0", "--web-root", "/nonexistent"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        m = re.search(r"http://\S+", server.stdout.readline())
        if not m:
            print("response_memory: the server did not start")
            return 2
        url = m.group(0).rstrip("/")
        body = json.dumps({"scenario": "hover", "horizon": 100000}).encode()
        print(f"baseline {rss_mb(server.pid):.0f} MB")
        for r in range(args.rounds):
            answers = []
            clients = [threading.Thread(target=post_run, args=(url, body, answers)) for _ in range(args.clients)]
            for c in clients:
                c.start()
            for c in clients:
                c.join()
            ok = [n for status, n in answers if status == 200]
            bad = [status for status, _ in answers if status not in (200, 429)]
            if bad or not ok:
                print(f"round {r}: unexpected answers {answers}")
                return 1
            time.sleep(0.3)
            print(f"round {r}: {len(ok)} runs of {max(ok) / 1e6:.1f} MB, RSS {rss_mb(server.pid):.0f} MB")
        final = rss_mb(server.pid)
        if not final < args.limit_mb:
            print(f"response_memory: FAIL: {final:.0f} MB resident after {args.rounds} rounds (limit {args.limit_mb:.0f})")
            return 1
        print(f"response_memory: ok, {final:.0f} MB resident (limit {args.limit_mb:.0f})")
        return 0
    finally:
        server.terminate()
        server.wait(timeout=30)


if __name__ == "__main__":
    sys.exit(main())
