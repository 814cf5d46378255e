#!/usr/bin/env python3
"""N shard processes on one PostgreSQL make the archive one process makes, byte for byte.

Run through tests/deploy/with_postgres.sh, which sets SRBLAB_TEST_POSTGRES. For one datasets
request and seed:
  - `srblab run --dataset SPEC --out DIR` makes the whole archive in one process;
  - SHARDS processes `srblab run --dataset SPEC --shard I/SHARDS --store $SRBLAB_TEST_POSTGRES`
    run at once (as an Indexed Job's pods do), each writing its parts into the shared store;
  - `srblab serve --store $SRBLAB_TEST_POSTGRES` streams GET /v1/runs/{id}/archive.tar from the
    stored parts: the run is done, every part is in the store (the shards made them, the server
    made none), and the archive equals the single-process one byte for byte;
  - Python's tarfile (an independent reader) lists the signals and manifest.csv in order.
Usage: dataset_shards_test.py SRBLAB_BINARY
"""
import io
import json
import os
import re
import subprocess
import sys
import tarfile
import tempfile
import urllib.request

SHARDS = 3
START_TIMEOUT_S = 120  # a bound on waiting for a start or a reply, not a timing
RUN_TIMEOUT_S = 120
# 100 short records: 4 parts of 32 signals and the manifest's part, spread over 3 shards.
SPEC = {"draw": "random", "count": 100, "seed": 17, "duration_s": 0.1, "sample_rate_hz": 10000,
        "axes": {"speed_rpm": {"min": 600, "max": 900}, "snr_db": {"min": 0, "max": 20},
                 "slip": [0, 0.01]}}
EXPECTED_PARTS = 5


def main(binary):
    store = os.environ["SRBLAB_TEST_POSTGRES"]
    env = {k: v for k, v in os.environ.items() if not k.startswith("SRBLAB_")}
    with tempfile.TemporaryDirectory() as tmp:
        spec = os.path.join(tmp, "spec.json")
        with open(spec, "w") as f:
            json.dump(SPEC, f)
        single = os.path.join(tmp, "single")
        subprocess.run([binary, "run", "--dataset", spec, "--out", single], check=True,
                       env=env, timeout=RUN_TIMEOUT_S, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        with open(os.path.join(single, "archive.tar"), "rb") as f:
            expected = f.read()
        with open(os.path.join(single, "result.json")) as f:
            run_id = json.load(f)["run_id"]

        shards = [subprocess.Popen([binary, "run", "--dataset", spec, "--shard", f"{i}/{SHARDS}",
                                    "--store", store], env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.DEVNULL, text=True)
                  for i in range(SHARDS)]
        for i, p in enumerate(shards):
            out, _ = p.communicate(timeout=RUN_TIMEOUT_S)
            assert p.returncode == 0, f"shard {i} exited {p.returncode}"
            assert out.strip() == run_id, f"shard {i} printed {out!r}, not the run id {run_id}"

        # Every part is in the store: counted there, not inferred from the archive.
        parts = subprocess.run(
            ["psql", store, "-At", "-c",
             f"SELECT count(*) FROM plots WHERE run_id = '{run_id}' AND name LIKE 'archive-%'"],
            check=True, capture_output=True, text=True).stdout.strip()
        assert parts == str(EXPECTED_PARTS), f"{parts} parts in the store, not {EXPECTED_PARTS}"

        server = subprocess.Popen([binary, "serve", "--host", "127.0.0.1", "--port", "0",
                                   "--store", store, "--instance", "archive-server",
                                   "--data-dir", os.path.join(tmp, "data"), "--quiet",
                                   "--drain-timeout", "1"],
                                  env=env, stdout=subprocess.PIPE, text=True)
        try:
            line = server.stdout.readline()
            m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", line)
            assert m, f"the server did not start: {line!r}"
            base = m.group(1)
            with urllib.request.urlopen(f"{base}/v1/runs/{run_id}", timeout=START_TIMEOUT_S) as r:
                run = json.load(r)
            assert run["status"] == "done", run["status"]
            assert run["result"]["count"] == SPEC["count"]
            with urllib.request.urlopen(f"{base}/v1/runs/{run_id}/archive.tar",
                                        timeout=RUN_TIMEOUT_S) as r:
                merged = r.read()
        finally:
            server.terminate()
            server.wait(timeout=START_TIMEOUT_S)
        assert merged == expected, (f"merged archive ({len(merged)} bytes) differs from the "
                                    f"single-process one ({len(expected)} bytes)")
        names = tarfile.open(fileobj=io.BytesIO(merged)).getnames()
        assert names == [f"signals/{i:06d}.wav" for i in range(SPEC["count"])] + ["manifest.csv"]
        print(f"dataset_shards: {SHARDS} shards, {EXPECTED_PARTS} parts, {len(merged)} bytes, "
              "identical to one process")


if __name__ == "__main__":
    main(sys.argv[1])
