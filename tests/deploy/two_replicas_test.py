#!/usr/bin/env python3
"""Two srblab replicas on one PostgreSQL serve each other's run URLs.

Run through tests/deploy/with_postgres.sh, which sets SRBLAB_TEST_POSTGRES. Starts two
`srblab serve --port 0 --store $SRBLAB_TEST_POSTGRES` processes on loopback (replica-a and
replica-b) and checks that:
  - a run computed on A is served by B: GET /v1/runs/{id}, a plot PNG (rendered by B, then served
    from the shared cache by A byte for byte), a CSV table, the runs list;
  - a job submitted on A is visible on B with its progress, resubmitting it on B does not start
    a second computation, restarting B while it runs leaves it running (A's lease is live), and
    B serves its plot once done;
  - DELETE on B cancels a job that runs on A (the store's cancel flag, polled by A): it ends
    cancelled, not done, and the time from B's answer to the cancelled status is printed;
  - B restarted with --max-runs 1 evicts the oldest runs from the shared store, and A, which
    served them before (and cached their JSON), answers 410 Gone for them;
  - SIGTERM stops both with exit status 0.
Usage: two_replicas_test.py SRBLAB_BINARY
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# Bounds on waits for events (a start, a job's end, a cancel), not timings: far beyond a loaded
# machine. A job is seen running, and restarted around, while replica A holds it at its first
# progress of 10 % or more (its test-only --test-hold-jobs FILE, while FILE exists).
START_TIMEOUT_S = 120
JOB_TIMEOUT_S = 240
# A rotor transient, seen running from the other replica while A holds it.
TRANSIENT = {"speed_rpm": 750, "duration_s": 3.0, "run_in_s": 0.1, "sample_rate_hz": 20000,
             "defects": [{"race": "inner", "position_deg": 280, "semi_axis_a_mm": 30,
                          "semi_axis_b_mm": 15, "depth_mm": 0.1, "rows": [1]}]}
# Held by A until cancelled: it can only end by being cancelled.
LONG_TRANSIENT = dict(TRANSIENT, duration_s=30.0)
CANCEL_TIMEOUT_S = 120


class Replica:
    def __init__(self, binary, store, name, data_dir, extra=()):
        env = {k: v for k, v in os.environ.items() if not k.startswith("SRBLAB_")}
        self.name = name
        self.proc = subprocess.Popen(
            [binary, "serve", "--host", "127.0.0.1", "--port", "0", "--store", store,
             "--instance", name, "--workers", "1", "--data-dir", data_dir, "--quiet",
             "--drain-timeout", "1", *extra],
            stdout=subprocess.PIPE, stderr=sys.stderr, text=True, env=env)
        deadline = time.monotonic() + START_TIMEOUT_S
        line = ""
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if line or self.proc.poll() is not None:
                break
        m = re.search(r"listening on http://127\.0\.0\.1:(\d+) \(store postgresql\)", line)
        if not m:
            self.proc.kill()
            raise RuntimeError(f"{name} did not start: {line!r}")
        self.base = f"http://127.0.0.1:{m.group(1)}"

    def request(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return r.status, dict(r.headers), r.read()
        except urllib.error.HTTPError as e:
            return e.code, dict(e.headers), e.read()

    def json(self, method, path, body=None):
        status, _, raw = self.request(method, path, body)
        return status, json.loads(raw)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok:", what)


def check_cancel_across_replicas(a, b, hold):
    """A job running on A (held there while `hold` exists), cancelled with DELETE on B, which
    does not run it."""
    open(hold, "w").close()
    status, job = a.json("POST", "/v1/transient", LONG_TRANSIENT)
    check(status == 202, f"A queues a long transient job ({status})")
    job_id = job["id"]
    deadline = time.monotonic() + JOB_TIMEOUT_S
    seen = job
    while time.monotonic() < deadline:
        status, seen = b.json("GET", f"/v1/runs/{job_id}")
        if seen["status"] == "running" and seen["progress"] > 0:
            break
        time.sleep(0.05)
    check(seen["status"] == "running", f"B sees A's job running ({seen['status']})")
    status, answer = b.json("DELETE", f"/v1/runs/{job_id}")
    asked = time.monotonic()
    # A polls the flag every 200 ms: it may cancel the job between B setting the flag and B
    # reading the run back, and then B's answer is the cancelled run (200).
    check((status == 202 and answer.get("cancel_requested") is True)
          or (status == 200 and answer.get("status") == "cancelled"),
          f"DELETE on B answers 202 with cancel_requested, or 200 cancelled ({status})")
    deadline = asked + CANCEL_TIMEOUT_S
    while time.monotonic() < deadline:
        status, seen = b.json("GET", f"/v1/runs/{job_id}")
        if seen["status"] != "running":
            break
        time.sleep(0.01)
    latency_ms = (time.monotonic() - asked) * 1e3
    check(seen["status"] == "cancelled" and seen["progress"] < 1,
          f"A's job ends cancelled, seen from B {latency_ms:.0f} ms after the DELETE "
          f"(progress {seen['progress']:.2f})")
    status, on_a = a.json("GET", f"/v1/runs/{job_id}")
    check(on_a["status"] == "cancelled", "A reports it cancelled too")
    os.remove(hold)


def main():
    binary = sys.argv[1]
    store = os.environ.get("SRBLAB_TEST_POSTGRES")
    if not store:
        print("SRBLAB_TEST_POSTGRES is not set: run through tests/deploy/with_postgres.sh")
        return 1
    replicas = []
    with tempfile.TemporaryDirectory(prefix="srblab-replicas-") as tmp:
        try:
            hold = os.path.join(tmp, "hold-jobs")  # while it exists, A holds its jobs
            a = Replica(binary, store, "replica-a", os.path.join(tmp, "a"),
                        ["--test-hold-jobs", hold])
            replicas.append(a)
            b = Replica(binary, store, "replica-b", os.path.join(tmp, "b"))
            replicas.append(b)

            # An instant run computed on A, served by B.
            status, headers, raw = a.request("POST", "/v1/force-profile", {"speed_rpm": 900})
            run_id = headers.get("X-Srblab-Run-Id", "")
            check(status == 200 and re.fullmatch(r"[0-9a-f]{16,}", run_id) is not None,
                  f"A computes a force profile ({status}, run {run_id[:12]})")
            result = json.loads(raw)
            status, on_b = b.json("GET", f"/v1/runs/{run_id}")
            check(status == 200 and on_b["id"] == run_id and on_b["status"] == "done",
                  f"B serves GET /v1/runs/{run_id[:12]} ({status})")
            check(on_b["request"]["speed_rpm"] == 900, "B has the normalized request")
            status, on_a = a.json("GET", f"/v1/runs/{run_id}")
            check(status == 200 and on_a == on_b, "A and B answer the run URL identically")
            check(on_b["result"]["frequencies"] == result["frequencies"],
                  "B's stored result has A's fault frequencies")
            plot = sorted(on_b["plots"])[0]
            status, headers, png_b = b.request("GET", f"/v1/runs/{run_id}/plots/{plot}.png")
            check(status == 200 and png_b.startswith(PNG_SIGNATURE)
                  and headers.get("Content-Type") == "image/png",
                  f"B renders plot {plot} ({len(png_b)} bytes)")
            status, _, png_a = a.request("GET", f"/v1/runs/{run_id}/plots/{plot}.png")
            check(status == 200 and png_a == png_b, "A serves the same PNG from the shared cache")
            table = sorted(on_b["data"])[0]
            status, headers, csv = b.request("GET", f"/v1/runs/{run_id}/data/{table}.csv")
            lines = csv.decode().splitlines()
            check(status == 200 and headers.get("Content-Type", "").startswith("text/csv")
                  and len(lines) > 10 and "," in lines[0],
                  f"B serves table {table}.csv ({len(lines)} lines, header {lines[0][:40]!r})")
            status, listing = b.json("GET", "/v1/runs")
            check(status == 200 and run_id in [r["id"] for r in listing["runs"]],
                  "B lists A's run")

            # A job submitted on A, watched from B (held by A until B has seen it and restarted).
            open(hold, "w").close()
            status, job = a.json("POST", "/v1/transient", TRANSIENT)
            check(status == 202, f"A queues a transient job ({status})")
            job_id = job["id"]
            deadline = time.monotonic() + JOB_TIMEOUT_S
            seen = None
            while time.monotonic() < deadline:
                status, seen = b.json("GET", f"/v1/runs/{job_id}")
                if seen["status"] == "running" and 0 < seen["progress"] < 1:
                    break
                if seen["status"] in ("done", "failed", "cancelled"):
                    break
                time.sleep(0.05)
            check(seen["status"] == "running" and 0 < seen["progress"] < 1,
                  f"B sees the job running with progress {seen['progress']:.2f}")
            status, again = b.json("POST", "/v1/transient", TRANSIENT)
            check(status == 202 and again["id"] == job_id and again["status"] == "running",
                  f"resubmitting on B joins the running job ({status}, {again['status']})")

            # Restarting B (same instance name) must not fail A's live job.
            check(b.stop() == 0, "B stops on SIGTERM with status 0")
            replicas.remove(b)
            b = Replica(binary, store, "replica-b", os.path.join(tmp, "b"))
            replicas.append(b)
            status, after = b.json("GET", f"/v1/runs/{job_id}")
            check(after["status"] == "running",
                  f"after B's restart the job is still {after['status']}")
            os.remove(hold)  # A's job goes on
            last = after["progress"]
            while time.monotonic() < deadline:
                status, after = b.json("GET", f"/v1/runs/{job_id}")
                if after["progress"] < last:
                    raise AssertionError(f"progress went back: {last} -> {after['progress']}")
                last = after["progress"]
                if after["status"] != "running":
                    break
                time.sleep(0.1)
            check(after["status"] == "done" and after["progress"] == 1,
                  f"the job finishes done on A, seen from B ({after['status']})")
            main_plot = sorted(after["plots"])[0]
            status, headers, png = b.request("GET", f"/v1/runs/{job_id}/plots/{main_plot}.png")
            check(status == 200 and png.startswith(PNG_SIGNATURE),
                  f"B serves the job's plot {main_plot} ({len(png)} bytes)")

            check_cancel_across_replicas(a, b, hold)

            # Retention on the shared store: B restarted with --max-runs 1 evicts the two oldest
            # runs (the cancelled job is the newest); A answers 410 for what it served before.
            check(b.stop() == 0, "B stops on SIGTERM with status 0")
            replicas.remove(b)
            b = Replica(binary, store, "replica-b", os.path.join(tmp, "b"), ["--max-runs", "1"])
            replicas.append(b)
            for gone in (run_id, job_id):
                status, body = a.json("GET", f"/v1/runs/{gone}")
                check(status == 410 and body["error"]["code"] == "run_evicted",
                      f"A answers 410 for run {gone[:12]} evicted by B ({status})")
            status, _, _ = a.request("GET", f"/v1/runs/{job_id}/plots/{main_plot}.png")
            check(status == 410, f"A answers 410 for the evicted job's plot ({status})")
            status, listing = a.json("GET", "/v1/runs")
            check(status == 200 and listing["total"] == 1, f"one run left ({listing['total']})")
        finally:
            codes = [r.stop() for r in replicas]
        check(all(c == 0 for c in codes), f"both replicas exit 0 on SIGTERM ({codes})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
