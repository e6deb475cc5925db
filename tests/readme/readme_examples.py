#!/usr/bin/env python3
"""Runs the README's console examples against a fresh build and compares what they print.

    readme_examples.py QUADLAB README.md [--keep]

Every ```console block is a session: a line "$ cmd" is a command (a line ending in "\\" goes on
to the next), the lines up to the next "$ " are what it prints, standard error included. A block
right after "<!-- readme-examples: skip (why) -->" is not run. The commands run in README order in
one bash (so `ID=$(...)` carries over), in a fresh folder, with the built binary as `quadlab` on
PATH and `quadlab serve --port 0` started here: "localhost:8080" becomes its port. A command
`cat FILE` whose FILE does not exist writes FILE from its expected output first (compare.json,
sweep.json). Trailing blank lines and "\\r" before a newline are not compared.

Output must match exactly but for these fields, which depend on time or on random ids (MASKS):
  id            a session or sweep id, [a-z]+[0-9a-f]+, after "id": or /api/sessions/ or
                /api/sweeps/; an id the README shows is replaced by the real one in later commands
  solve_ms      an MPC run's re-solve wall times
  step, count   how far a live session has flown when asked
  sweep state   "queued" or "running" in the answer to POST /api/sweeps
  progress      `quadlab sweep`'s "X s elapsed, ETA Y s"; only its last line (N/N runs) is
                compared, since one more appears for every second a sweep takes
"""
import os
import queue
import re
import shutil
import subprocess
import sys
import tempfile
import threading

ID = r"[a-z]+[0-9a-f]+"
ID_PLACES = [r'("id":")(%s)(")' % ID, r"(/api/sessions/)(%s)(\b)" % ID, r"(/api/sweeps/)(%s)(\b)" % ID]
MASKS = [  # (name, pattern, replacement), applied to expected and actual output alike
    ("solve_ms", r'"solve_ms":\{[^}]*\}', '"solve_ms":{<ms>}'),
    ("step", r'"step":\d+', '"step":<n>'),
    ("count", r'"count":\d+', '"count":<n>'),
    ("sweep state", r'("runs":\d+,"state":")(queued|running)(")', r"\1<queued|running>\3"),
    ("progress", r"(runs \(100%\)), [0-9.]+ s elapsed, ETA [0-9.]+ s", r"\1, <s> elapsed, ETA <s>"),
] + [("id", p, r"\1<id>\3") for p in ID_PLACES]
SKIP = re.compile(r"<!-- readme-examples: skip \((.+)\) -->")
MARK = "__readme_example_done__"


def examples(readme):
    """(line number, command, expected output) for every command of every console block run."""
    lines = open(readme, encoding="utf-8").read().split("\n")
    found, skipped, i, skip_next = [], [], 0, None
    while i < len(lines):
        line = lines[i]
        if SKIP.search(line):
            skip_next = SKIP.search(line).group(1)
        elif line.strip() == "```console":
            start, i = i + 1, i + 1
            block = []
            while lines[i].strip() != "```":
                block.append((i + 1, lines[i]))
                i += 1
            if skip_next:
                skipped.append((start, skip_next))
            else:
                found.extend(commands(block))
            skip_next = None
        elif line.strip():  # the marker is for the very next block
            skip_next = None
        i += 1
    return found, skipped


def commands(block):
    out, k = [], 0
    while k < len(block):
        number, text = block[k]
        if not text.startswith("$ "):
            raise SystemExit("line %d: output before any command" % number)
        command = text[2:]
        while command.endswith("\\"):
            k += 1
            command += "\n" + block[k][1]  # bash joins it, as a terminal would
        k += 1
        expected = []
        while k < len(block) and not block[k][1].startswith("$ "):
            expected.append(block[k][1])
            k += 1
        out.append((number, command, "\n".join(expected)))
    return out


def normalise(text):
    text = text.replace("\r\n", "\n").rstrip("\n")
    kept = [l for l in text.split("\n") if not re.match(r"sweep: (\d+)/(?!\1 )\d+ runs", l)]
    text = "\n".join(kept)
    for _, pattern, replacement in MASKS:
        text = re.sub(pattern, replacement, text)
    return text


class Shell:
    """One bash; each command's output (stderr merged) is read up to a marker line."""

    def __init__(self, cwd, env):
        self.proc = subprocess.Popen(["bash", "--norc", "--noprofile"], cwd=cwd, env=env, text=True,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self.lines = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)

    def run(self, command, timeout=120):
        # The exit status is kept across the marker, so an example's `echo $?` sees its command's.
        self.proc.stdin.write(command + "\n__rc=$?; printf '\\n%s\\n'; (exit $__rc)\n" % MARK)
        self.proc.stdin.flush()
        out = []
        while True:
            try:
                line = self.lines.get(timeout=timeout)
            except queue.Empty:
                raise SystemExit("no end after %d s of: $ %s\n%s" % (timeout, command, "".join(out)))
            if line is None or line.rstrip("\n") == MARK:
                return "".join(out)
            out.append(line)

    def close(self):
        try:
            self.proc.stdin.close()
            self.proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()


# The README's `quadlab serve`, on a free port: the options the examples assume of their server.
SERVE = ["serve", "--port", "0"]


def start_server(quadlab, cwd):
    server = subprocess.Popen([quadlab] + SERVE, cwd=cwd, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    first = server.stdout.readline()
    match = re.match(r"quadlab serving http://127\.0\.0\.1:(\d+)/", first)
    if not match:
        server.kill()
        raise SystemExit("quadlab serve did not announce itself: %r" % first)
    return server, match.group(1)


def sandbox(quadlab):
    """A fresh folder with `quadlab` on PATH: (the folder, where the examples run, their env)."""
    work = tempfile.mkdtemp(prefix="quadlab-readme-")
    bin_dir, run_dir = os.path.join(work, "bin"), os.path.join(work, "run")
    os.makedirs(bin_dir)
    os.makedirs(run_dir)
    os.symlink(quadlab, os.path.join(bin_dir, "quadlab"))
    return work, run_dir, dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"], LC_ALL="C.UTF-8")


def run_all(found, shell, run_dir, port):
    """Runs every example in order; the (line, command, expected, actual) of each that differs."""
    failures, ids = [], {}
    for number, command, expected in found:
        for shown, real in ids.items():
            command = command.replace(shown, real)
        command = command.replace("localhost:8080", "localhost:" + port)
        cat = re.fullmatch(r"cat (\S+)", command)
        if cat and not os.path.exists(os.path.join(run_dir, cat.group(1))):
            with open(os.path.join(run_dir, cat.group(1)), "w", encoding="utf-8") as f:
                f.write(expected + "\n")
        actual = shell.run(command)
        for place in ID_PLACES:  # the ids this output shows, for the commands after it
            for shown, real in zip(re.findall(place, expected), re.findall(place, actual)):
                if shown[1] != real[1]:
                    ids[shown[1]] = real[1]
        if normalise(actual) != normalise(expected):
            failures.append((number, command, expected, actual))
    return failures


def main():
    quadlab, readme = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    found, skipped = examples(readme)
    if len(found) < 30:  # a parser that finds nothing must not pass
        raise SystemExit("only %d examples found in %s" % (len(found), readme))
    work, run_dir, env = sandbox(quadlab)
    server, port = start_server(quadlab, run_dir)
    shell = Shell(run_dir, env)
    try:
        failures = run_all(found, shell, run_dir, port)
    finally:
        shell.close()
        server.terminate()
        server.wait(timeout=10)
    name = os.path.basename(readme)
    for number, command, expected, actual in failures:
        print("%s:%d: $ %s\n--- expected\n%s\n--- got\n%s\n" % (name, number, command, expected, actual.rstrip("\n")))
    for number, why in skipped:
        print("%s:%d: skipped (%s)" % (name, number, why))
    print("%d of %d examples in %s match (masked: %s)" %
          (len(found) - len(failures), len(found), name, ", ".join(sorted({m[0] for m in MASKS}))))
    if "--keep" in sys.argv:
        print("work folder kept:", work)
    else:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
