#!/usr/bin/env python3
"""Soak test of liqdemd on loopback: mixed load for a given duration with a SIGKILL and restart
every few minutes, then a report of jobs lost, duplicated or stuck, the p99 latency of health
and of GET /v1/jobs/{id}, and the daemon's memory (VmRSS) over time.

    scripts/soak.py [--duration 1800] [--kill-every 180] [--liqdemd build/server/liqdemd]

Load: a submitter (a cheap case, tests/service/data/packing_tiny.json, with an Idempotency-Key,
retried through restarts), pollers of job status and health, a canceller (every 10th job),
a fetcher of results, 8 slowloris clients trickling headers and 100 idle sockets. Every loop is
bounded by the duration; the daemon binds to 127.0.0.1 only. Exit status 1 when a job is lost,
duplicated or stuck.

Stuck against slow: during the drain every job's (state, attempts, progress, simulated_time) is
compared between polls. A running job whose record has not changed for --stall seconds is stuck
(the daemon writes progress every 250 ms); a queued job is stuck only when no job at all changed
over the last --stall seconds (the workers are idle or hung). Unfinished jobs that are still
advancing, or queued behind ones that are, when the bounded drain ends are reported as slow,
which is not a failure."""
import argparse
import http.client
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def percentile(values, p):
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p / 100.0 * len(ordered)))]


class Daemon:
    def __init__(self, binary, data, port):
        self.binary, self.data, self.port = binary, data, port
        self.process = None
        self.lock = threading.Lock()

    def start(self):
        self.process = subprocess.Popen(
            ["nice", "-n", "10", self.binary, "--data", self.data, "--port", str(self.port),
             "--workers", "2", "--threads-per-job", "1", "--max-attempts", "1000"],
            stdout=subprocess.PIPE, stderr=open(os.path.join(self.data, "daemon.log"), "a"))
        line = self.process.stdout.readline().decode()
        if "listening" not in line:
            raise RuntimeError("liqdemd did not start: " + line)

    def pid(self):
        return self.process.pid

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()

    def stop(self):
        self.process.send_signal(signal.SIGTERM)
        return self.process.wait(timeout=30)


def request(port, method, path, body=None, headers=None, timeout=10):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        all_headers = {"Content-Type": "application/json"} if body is not None else {}
        all_headers.update(headers or {})
        connection.request(method, path, body=body, headers=all_headers)
        response = connection.getresponse()
        return response.status, response.read()
    finally:
        connection.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=1800)
    parser.add_argument("--kill-every", type=float, default=180)
    parser.add_argument("--liqdemd", default=os.path.join(ROOT, "build/server/liqdemd"))
    parser.add_argument("--case", default=os.path.join(ROOT, "tests/service/data/packing_tiny.json"))
    parser.add_argument("--submit-every", type=float, default=1.0)
    parser.add_argument("--drain", type=float, default=600, help="longest wait for the queue to empty (s)")
    parser.add_argument("--stall", type=float, default=60,
                        help="a running job unchanged this long is stuck (s)")
    args = parser.parse_args()

    case_text = json.dumps(json.load(open(args.case)))
    data = tempfile.mkdtemp(prefix="liqdem-soak-")
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    daemon = Daemon(args.liqdemd, data, port)
    daemon.start()

    end = time.monotonic() + args.duration
    submitted = {}  # Idempotency-Key -> job id
    cancelled_asked = set()
    latencies = {"health": [], "get": []}
    errors = {"health": 0, "get": 0}
    rss = []
    kills = 0
    lock = threading.Lock()

    def running():
        return time.monotonic() < end

    def submitter():
        while running():
            key = uuid.uuid4().hex
            for _ in range(60):  # retried with the same key through a restart
                try:
                    status, body = request(port, "POST", "/v1/jobs", case_text, {"Idempotency-Key": key})
                    if status in (200, 201):
                        with lock:
                            submitted[key] = json.loads(body)["id"]
                        break
                except OSError:
                    pass
                time.sleep(0.5)
            time.sleep(args.submit_every)

    def poller():
        while running():
            with lock:
                ids = list(submitted.values())
            for kind, path in (("health", "/v1/health"),
                               ("get", "/v1/jobs/%d" % random.choice(ids) if ids else "/v1/jobs/1")):
                started = time.monotonic()
                try:
                    status, _ = request(port, "GET", path, timeout=5)
                    if status in (200, 404):
                        latencies[kind].append(time.monotonic() - started)
                    else:
                        errors[kind] += 1
                except OSError:
                    errors[kind] += 1  # counted, but a restart makes some expected
            time.sleep(0.05)

    def canceller():
        while running():
            time.sleep(5)
            with lock:
                ids = [i for i in submitted.values() if i % 10 == 0 and i not in cancelled_asked]
            for job in ids:
                try:
                    request(port, "POST", "/v1/jobs/%d/cancel" % job)
                    cancelled_asked.add(job)
                except OSError:
                    pass

    def fetcher():
        while running():
            time.sleep(3)
            try:
                status, body = request(port, "GET", "/v1/jobs?state=succeeded&limit=5")
                if status == 200:
                    for job in json.loads(body)["jobs"]:
                        request(port, "GET", job["result_url"])
            except OSError:
                pass

    def slow_clients():
        sockets = []
        while running():
            try:
                while len(sockets) < 8:
                    s = socket.create_connection(("127.0.0.1", port), timeout=2)
                    s.sendall(b"GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n")
                    sockets.append(s)
                while len(sockets) < 108:
                    sockets.append(socket.create_connection(("127.0.0.1", port), timeout=2))
                for s in sockets[:8]:
                    s.sendall(b"X")
            except OSError:
                for s in sockets:
                    s.close()
                sockets = []
            time.sleep(1)
        for s in sockets:
            s.close()

    def memory():
        while running():
            try:
                with open("/proc/%d/status" % daemon.pid()) as status:
                    for line in status:
                        if line.startswith("VmRSS:"):
                            rss.append((args.duration - (end - time.monotonic()), int(line.split()[1])))
            except OSError:
                pass
            time.sleep(10)

    threads = [threading.Thread(target=f, daemon=True)
               for f in (submitter, poller, poller, canceller, fetcher, slow_clients, memory)]
    for thread in threads:
        thread.start()
    next_kill = time.monotonic() + args.kill_every
    while running():
        time.sleep(1)
        if time.monotonic() >= next_kill and time.monotonic() < end - 30:
            daemon.kill()
            kills += 1
            daemon.start()
            next_kill = time.monotonic() + args.kill_every
    for thread in threads:
        thread.join(timeout=60)

    # Drain: every job must finish (bounded), then the daemon stops cleanly. Each poll records
    # when a job's record last changed, which tells a slow job from a stuck one.
    finished = ("succeeded", "failed", "cancelled")
    drain_end = time.monotonic() + args.drain
    jobs = []
    seen = {}  # job id -> (record signature, when it last changed)
    last_change = time.monotonic()
    while time.monotonic() < drain_end:
        status, body = request(port, "GET", "/v1/jobs?limit=1000")
        page = json.loads(body)
        jobs = page["jobs"]
        total = page["total"]
        now = time.monotonic()
        for j in jobs:
            signature = (j["state"], j["attempts"], j["progress"], j["simulated_time"])
            if j["id"] not in seen or seen[j["id"]][0] != signature:
                seen[j["id"]] = (signature, now)
                last_change = now
        if all(j["state"] in finished for j in jobs) and total == len(jobs):
            break
        time.sleep(2)
    drain_seconds = args.drain - (drain_end - time.monotonic())
    exit_code = daemon.stop()

    ids = set(submitted.values())
    listed = [j["id"] for j in jobs]
    lost = sorted(ids - set(listed))
    duplicated = len(listed) - len(set(listed)) + len(set(listed) - ids)
    now = time.monotonic()
    unchanged = {j["id"]: now - seen[j["id"]][1] for j in jobs}
    queue_moving = now - last_change < args.stall
    unfinished = [j for j in jobs if j["state"] not in finished]
    stuck = [j["id"] for j in unfinished
             if (j["state"] == "running" and unchanged[j["id"]] >= args.stall)
             or (j["state"] != "running" and not queue_moving)]
    slow = [j["id"] for j in unfinished if j["id"] not in stuck]
    states = {}
    for j in jobs:
        states[j["state"]] = states.get(j["state"], 0) + 1
    report = {
        "duration_s": args.duration, "sigkills": kills, "submitted": len(ids), "states": states,
        "lost": len(lost), "duplicated": duplicated, "stuck": len(stuck), "stuck_ids": stuck,
        "slow": len(slow), "drain_s": round(drain_seconds, 1),
        "longest_unchanged_running_s": round(max([unchanged[j["id"]] for j in unfinished
                                                   if j["state"] == "running"], default=0), 1),
        "failed_errors": sorted({j["error"] for j in jobs if j["state"] == "failed"}),
        "health_p99_ms": round(1000 * percentile(latencies["health"], 99), 1),
        "get_p99_ms": round(1000 * percentile(latencies["get"], 99), 1),
        "health_requests": len(latencies["health"]), "get_requests": len(latencies["get"]),
        "request_errors": errors, "sigterm_exit": exit_code,
        "rss_kib_over_time": rss,
    }
    print(json.dumps(report, indent=1))
    return 1 if lost or duplicated or stuck else 0


if __name__ == "__main__":
    sys.exit(main())
