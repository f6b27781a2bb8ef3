#!/usr/bin/env python3
"""liqdemd --executor slurm end to end, against the Slurm that slurm_end_to_end.sh started.

Default run: a small sweep of the tiny torsion case (2 CSR x 2 seeds, so 2 specimens packed once
each and 4 shear children chained to them), run first here with `liqdem sweep run` as the
reference, then through the daemon in Slurm mode, with a long job beside it that is cancelled
while it runs in Slurm, the daemon SIGKILLed mid-sweep and started again, and a running child
requeued by Slurm. Checked: the sweep
succeeds, every job has exactly one attempt and exactly one Slurm job (none submitted twice),
the long job's progress, stage and ETA reach the queue while it runs in Slurm, the cancelled
job ends cancelled in the queue and in Slurm, a child requeued by Slurm mid-run
(scontrol requeue) stays one attempt, and the table equals the local one.

--load SWEEP: instead, that sweep (bench/sweep_load.json) through the Slurm executor, all
children accounted for. Both print the per-job overhead the daemon logged (sbatch to start,
end to recorded).
"""
import argparse
import copy
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

# Table columns that come from the run itself; wall_seconds and job ids differ by nature.
COMPARED = ["child", "values", "state", "stage", "cyclic_stress_ratio", "cycles_applied", "liquefied",
            "cycles_to_liquefaction", "max_pore_pressure_ratio", "max_double_amplitude_strain", "error"]


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def wait_for(what, probe, seconds, interval=0.25):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = probe()
        if value:
            return value
        time.sleep(interval)
    raise Failure(f"timed out after {seconds} s waiting for {what}")


class Daemon:
    def __init__(self, args, data, log_name):
        self.log_path = Path(args.work) / log_name
        self.log = open(self.log_path, "w")
        self.process = subprocess.Popen(
            [args.liqdemd, "--listen", "127.0.0.1", "--port", "0", "--data", str(data),
             "--executor", "slurm", "--workers", str(args.slurm_jobs), "--slurm-liqdem", args.liqdem,
             "--slurm-cpus-per-job", "1", "--slurm-poll-seconds", "0.5", "--slurm-time", "30"],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        (Path(args.work) / "liqdemd.pid").write_text(str(self.process.pid))
        line = self.process.stdout.readline()
        check(line.startswith("liqdemd listening on http://"),
              f"liqdemd did not start: {line!r}; its log: {self.log_path.read_text()[-2000:]}")
        self.base = line.split()[-1]

    def api(self, path, body=None):
        request = urllib.request.Request(self.base + path, method="POST" if body is not None else "GET")
        if body is not None:
            request.data = json.dumps(body).encode()
            request.add_header("Content-Type", "application/json")
        with urllib.request.urlopen(request, timeout=10) as response:
            return json.loads(response.read())

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=10)
        self.log.close()

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.log.close()


def slurm_jobs():
    """Every job the test's Slurm knows: {id: (name, state)}."""
    out = subprocess.run(["squeue", "--noheader", "--states=all", "--format=%i|%j|%T"],
                         check=True, capture_output=True, text=True, timeout=30).stdout
    jobs = {}
    for line in out.splitlines():
        slurm_id, name, state = line.split("|")
        jobs[int(slurm_id)] = (name, state)
    return jobs


def slurm_jobs_of(job_id):
    return [(slurm_id, state) for slurm_id, (name, state) in slurm_jobs().items()
            if re.fullmatch(rf"liqdem-[0-9a-f]{{8}}-{job_id}-\d+", name)]


def overheads(*logs):
    """The daemon's per-job figures: (sbatch to start, run, end to recorded) in seconds."""
    figures = []
    pattern = re.compile(r"sbatch to start ([0-9.]+) s, ran ([0-9.]+) s, end to recorded ([0-9.]+) s")
    for log in logs:
        figures += [tuple(map(float, m.groups())) for m in pattern.finditer(Path(log).read_text())]
    return figures


def print_overheads(figures, what):
    check(figures, "the daemon logged no per-job time stamps")
    start = [f[0] for f in figures]
    end = [f[2] for f in figures]
    print(f"{what}: {len(figures)} jobs; sbatch to start median {statistics.median(start):.2f} s "
          f"(min {min(start):.2f}, max {max(start):.2f}); run median {statistics.median(f[1] for f in figures):.2f} s; "
          f"end to recorded median {statistics.median(end):.2f} s (min {min(end):.2f}, max {max(end):.2f})")


def tiny_sweep(source):
    base = json.loads((Path(source) / "tests/browser/data/torsion_tiny.json").read_text())
    base["name"] = "torsion_tiny_stress"
    shear = base["stages"][1]
    shear["control"] = {"mode": "stress", "cyclic_stress_ratio": 0.3, "frequency": 20, "cycles": 10}
    shear["liquefaction"] = {"pore_pressure_ratio": 0.95, "double_amplitude_strain": 0.05, "stop": True}
    shear["plate_level"] = 0.75
    shear["records"] = {"interval": 0.002, "series": ["pore_pressure_ratio", "shear_strain", "shear_stress"]}
    return base, {"name": "slurm_tiny", "base": base,
                  "axes": [{"name": "csr", "pointer": "/stages/1/control/cyclic_stress_ratio", "values": [0.25, 0.35]},
                           {"name": "seed", "pointer": "/scene/particles/seed", "values": [1, 2]}]}


def long_case(base):
    """The tiny torsion case sheared for many cycles without stopping: still running when cancelled."""
    case = copy.deepcopy(base)
    case["name"] = "torsion_tiny_long"
    case["stages"][1]["control"]["cycles"] = 100
    case["stages"][1]["liquefaction"]["stop"] = False
    return case


def sweep_state(daemon, sweep_id):
    return daemon.api(f"/v1/sweeps/{sweep_id}")


def finished(status):
    return status["state"] not in ("queued", "running")


def end_to_end(args):
    work = Path(args.work)
    base, sweep = tiny_sweep(args.source)
    sweep_file = work / "sweep.json"
    sweep_file.write_text(json.dumps(sweep))
    started = time.monotonic()
    local = subprocess.run([args.liqdem, "sweep", "run", str(sweep_file), "-o", str(work / "local"),
                            "--workers", "2", "--threads", "1"], capture_output=True, text=True, timeout=600)
    check(local.returncode == 0, f"liqdem sweep run failed: {local.stderr[-2000:]}")
    local_rows = json.loads((work / "local" / "table.json").read_text())["rows"]
    print(f"local reference: {len(local_rows)} children in {time.monotonic() - started:.1f} s")

    data = work / "data"
    started = time.monotonic()
    daemon = Daemon(args, data, "liqdemd-1.log")
    long_job = daemon.api("/v1/jobs", long_case(base))["id"]
    created = daemon.api("/v1/sweeps", sweep)
    sweep_id = created["id"]
    jobs = created["jobs"]["preparations"] + created["jobs"]["children"]

    # SIGKILL mid-sweep: once a shear child runs in Slurm while others have not finished.
    def mid_sweep():
        status = sweep_state(daemon, sweep_id)
        return status["children"]["running"] > 0 and status["children"]["succeeded"] < len(created["jobs"]["children"])
    wait_for("a shear child running in Slurm", mid_sweep, 240)
    daemon.kill()
    print(f"SIGKILLed liqdemd mid-sweep: Slurm holds {sum(1 for j in jobs if slurm_jobs_of(j))} of the sweep's jobs")
    daemon = Daemon(args, data, "liqdemd-2.log")

    # The long job runs in Slurm; cancelled through the restarted daemon: scancel, then
    # cancelled in the queue.
    wait_for("the long job to run in Slurm",
             lambda: any(state == "RUNNING" for _, state in slurm_jobs_of(long_job)), 240)
    # Its progress comes from the batch folder (liqdem run --progress-file) while it runs.
    def long_job_progress():
        job = daemon.api(f"/v1/jobs/{long_job}")
        return job if job["progress"] > 0 and job["eta_seconds"] is not None and job["stage"] else None
    running_long = wait_for("the long job's progress and ETA from its batch job", long_job_progress, 120)
    print(f"the long job in Slurm: progress {running_long['progress']:.3f}, stage {running_long['stage']}, "
          f"ETA {running_long['eta_seconds']:.0f} s")
    daemon.api(f"/v1/jobs/{long_job}/cancel", {})
    wait_for("the long job to end cancelled",
             lambda: daemon.api(f"/v1/jobs/{long_job}")["state"] == "cancelled", 60)
    check([state for _, state in slurm_jobs_of(long_job)] == ["CANCELLED"],
          f"the long job's Slurm jobs: {slurm_jobs_of(long_job)}")
    # A Slurm requeue of a running child (as after a node failure with JobRequeue): Slurm runs
    # the same batch job again; for liqdemd it stays one attempt.
    def running_child():
        for job_id in created["jobs"]["children"]:
            for slurm_id, state in slurm_jobs_of(job_id):
                if state == "RUNNING":
                    return slurm_id
        return None
    def requeue_one():  # a child may end between the listing and the requeue: try the next
        slurm_id = running_child()
        if slurm_id and subprocess.run(["scontrol", "requeue", str(slurm_id)], timeout=30).returncode == 0:
            return slurm_id
        return None
    requeued = wait_for("a child running in Slurm to requeue", requeue_one, 240, interval=1)
    print(f"requeued Slurm job {requeued} with scontrol requeue")
    try:
        status = wait_for("the sweep to finish", lambda: (lambda s: s if finished(s) else None)(sweep_state(daemon, sweep_id)), 480)
        check(status["state"] == "succeeded", f"the sweep ended {status['state']}: {json.dumps(status)}")
        for job_id in jobs:
            job = daemon.api(f"/v1/jobs/{job_id}")
            check(job["state"] == "succeeded", f"job {job_id} ended {job['state']}: {job['error']}")
            check(job["attempts"] == 1, f"job {job_id} ran {job['attempts']} times")
            check(job["sweep_id"] == sweep_id, f"job {job_id} has sweep_id {job['sweep_id']}")
            in_slurm = slurm_jobs_of(job_id)
            check([state for _, state in in_slurm] == ["COMPLETED"],
                  f"job {job_id} has these Slurm jobs (exactly one COMPLETED expected): {in_slurm}")
        shown = subprocess.run(["scontrol", "--oneliner", "show", "job", str(requeued)], check=True,
                               capture_output=True, text=True, timeout=30).stdout
        check("Restarts=1" in shown, f"Slurm job {requeued} was not run again after the requeue: {shown}")
        table = daemon.api(f"/v1/sweeps/{sweep_id}/table?format=json")
        rows = table["rows"]
        check(len(rows) == len(local_rows), f"{len(rows)} rows through Slurm, {len(local_rows)} locally")
        for slurm_row, local_row in zip(rows, local_rows):
            for key in COMPARED:
                check(slurm_row.get(key) == local_row.get(key),
                      f"child {local_row['child']}: {key} is {slurm_row.get(key)!r} through Slurm, {local_row.get(key)!r} locally")
    finally:
        daemon.stop()
    log_two = (work / "liqdemd-2.log").read_text()
    check("re-attaching to the jobs left running" in log_two, "the restarted daemon did not re-attach")
    print(f"through Slurm: {len(jobs)} jobs of the sweep and 1 cancelled in {time.monotonic() - started:.1f} s, "
          "every job one attempt and one Slurm job (one of them requeued by Slurm and run twice), "
          "the table equal to the local one")
    print_overheads(overheads(work / "liqdemd-1.log", work / "liqdemd-2.log"), "overhead per job")


def load(args):
    work = Path(args.work)
    sweep = json.loads(Path(args.load).read_text())
    started = time.monotonic()
    daemon = Daemon(args, work / "data", "liqdemd-load.log")
    try:
        created = daemon.api("/v1/sweeps", sweep)
        children = created["jobs"]["children"]
        status = wait_for("the load sweep to finish",
                          lambda: (lambda s: s if finished(s) else None)(sweep_state(daemon, created["id"])),
                          args.load_seconds, interval=1)
        elapsed = time.monotonic() - started
        counts = status["children"]
        check(counts["succeeded"] == len(children), f"children by state: {counts}")
        once = sum(1 for j in children if len(slurm_jobs_of(j)) == 1)
        check(once == len(children), f"{len(children) - once} children had other than one Slurm job")
    finally:
        daemon.stop()
    figures = overheads(work / "liqdemd-load.log")
    cpus = os.cpu_count()
    run = statistics.median(f[1] for f in figures)
    print(f"load: {len(children)} children through Slurm in {elapsed:.1f} s "
          f"({elapsed / len(children):.2f} s per child), all succeeded, each one Slurm job")
    print(f"a CPU of the {cpus}-CPU node per child: {elapsed * cpus / len(children):.2f} s, of which the run "
          f"(liqdem run in its batch script) median {run:.2f} s; the rest is Slurm's and liqdemd's overhead")
    print_overheads(figures, "overhead per job (sbatch to start includes the wait for a free CPU)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--liqdemd", required=True)
    parser.add_argument("--liqdem", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--slurm-jobs", type=int, default=4, help="liqdemd --workers: jobs in Slurm at once")
    parser.add_argument("--load", help="run this sweep through Slurm instead (bench/sweep_load.json)")
    parser.add_argument("--load-seconds", type=float, default=1800)
    args = parser.parse_args()
    try:
        load(args) if args.load else end_to_end(args)
    except Failure as failure:
        print(f"FAILED: {failure}", file=sys.stderr)
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
