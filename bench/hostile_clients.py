#!/usr/bin/env python3
"""Hostile and idle clients against a srblab server, on loopback only, bounded in time.

While one of three kinds of connections is held open, a normal client on 127.0.0.1 measures
GET /healthz and POST /v1/force-profile (a new 0.1 s run each time) from its own process (so
that the hostile clients' event loop never delays it); the script prints their p50/p99
latency, how many requests failed, what happened to the hostile connections and the server's
resident memory. The hostile connections come from other loopback addresses (127.0.0.2,
127.0.0.3, ...: all of 127.0.0.0/8 is loopback on Linux), so a per-address limit of the server
never applies to the normal client.

  silent     N connections that connect and send nothing, re-opened when the server closes them
  trickle    N connections that send a request one byte per second, re-opened when cut off
  keepalive  N connections that each make one request, then stay open and idle, as a browser
             keeps its connections (re-opened with a new request when the server closes one)

A refused or cut connection is re-opened after --reopen-delay-s (0.5 s), so that a capped
server is retried all along without a reconnect storm that would load this script more than
the server.

  python3 bench/hostile_clients.py --binary build/rel/server/srblab --scenario silent --count 500
  python3 bench/hostile_clients.py --url http://127.0.0.1:8080 --scenario trickle --count 200 \
      --addresses 4 --seconds 20
  python3 bench/hostile_clients.py --binary build/rel/server/srblab --scenario keepalive \
      --count 50 --front-template deploy/nginx/srblab.conf.template --compose deploy/compose.yaml

With --front-template the script also starts Debian's nginx on a free loopback port with that
template (the file deploy/compose.yaml mounts into its nginx service) in front of the server,
started with the environment compose gives the srblab service, and the clients talk to nginx.

With --check (the ctest Hostile.* and Front.*) the exit status is 1 when what holds at any
speed of the machine does not: a normal request failed or no request of a kind was made, the
server's memory grew by more than --max-rss-growth-mib, or (trickle) a trickling client was
never cut off; for that the hostile clients are held past the measuring time until every one
was cut at least once (or --cut-wait-s passed: a client that was never cut, whatever the speed,
sends its whole request in TRICKLE_REQUEST's length in seconds, beyond that wait). Latencies are
not checked there: a loaded machine is slower, not wrong. With --check-latency (a benchmark, run
by hand: bench/README.md "Hostile clients") the exit status is also 1 when a p99 exceeds
--max-healthz-p99-ms or --max-force-p99-ms or (trickle) the first cut came more than 2 s after
--header-deadline-s. Exit status 2: the setup failed (no server, no nginx, no file descriptors).
"""

import argparse
import asyncio
import json
import multiprocessing
import os
import resource
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse

TRICKLE_REQUEST = (b"POST /v1/frequencies HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   b"Content-Length: 19\r\n\r\n{\"speed_rpm\": 750}\n")
# A normal request slower than this counts as failed, at this latency: far above any loaded
# machine's latency, so that --check fails only for a request that is never answered.
NORMAL_TIMEOUT_S = 60.0


def percentile(values, q):
    if not values:
        return float("nan")
    ordered = sorted(values)
    index = min(len(ordered) - 1, max(0, round(q / 100 * (len(ordered) - 1))))
    return ordered[index]


def rss_mib(pids):
    """Resident memory of these processes together, MiB (None if none is readable)."""
    total, seen = 0.0, False
    for pid in pids:
        try:
            with open(f"/proc/{pid}/status") as status:
                for line in status:
                    if line.startswith("VmRSS:"):
                        total += int(line.split()[1]) / 1024
                        seen = True
        except OSError:
            pass
    return round(total, 1) if seen else None


def threads_of(pid):
    if pid is None:
        return None
    try:
        return len(os.listdir(f"/proc/{pid}/task"))
    except OSError:
        return None


def children_of(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(p) for p in f.read().split()]
    except OSError:
        return []


async def open_from(host, port, source, timeout=5.0):
    return await asyncio.wait_for(
        asyncio.open_connection(host, port, local_addr=(source, 0)), timeout)


class Tally:
    def __init__(self):
        self.opened = 0
        self.closed_by_server = 0
        self.status_408 = 0
        self.status_503 = 0
        self.refused = 0
        self.clients_cut = set()
        self.first_cut_s = None
        self.start = time.monotonic()

    def cut(self, client):
        self.closed_by_server += 1
        self.clients_cut.add(client)
        if self.first_cut_s is None:
            self.first_cut_s = round(time.monotonic() - self.start, 3)

    def as_dict(self):
        out = {k: v for k, v in self.__dict__.items() if k not in ("start", "clients_cut")}
        out["clients_cut"] = len(self.clients_cut)
        return out


def note_response(data, tally):
    if data[:12].endswith(b"408"):
        tally.status_408 += 1
    elif data[:12].endswith(b"503"):
        tally.status_503 += 1


async def wait_or_stop(coro, stop):
    """The coroutine's result, or None once stop is set first."""
    task = asyncio.ensure_future(coro)
    stopper = asyncio.ensure_future(stop.wait())
    done, _ = await asyncio.wait([task, stopper], return_when=asyncio.FIRST_COMPLETED)
    stopper.cancel()
    if task in done:
        return task.result()
    task.cancel()
    return None


async def pause(stop, seconds):
    await wait_or_stop(asyncio.sleep(seconds), stop)


async def silent_client(ident, host, port, source, stop, tally, args):
    while not stop.is_set():
        try:
            reader, writer = await open_from(host, port, source)
        except (OSError, asyncio.TimeoutError):
            tally.refused += 1
            await pause(stop, args.reopen_delay_s)
            continue
        tally.opened += 1
        try:
            data = await wait_or_stop(reader.read(4096), stop)
            if data is not None:
                note_response(data, tally)
                tally.cut(ident)
        except OSError:
            tally.cut(ident)
        finally:
            writer.close()
        await pause(stop, args.reopen_delay_s)


async def trickle_client(ident, host, port, source, stop, tally, args):
    while not stop.is_set():
        try:
            reader, writer = await open_from(host, port, source)
        except (OSError, asyncio.TimeoutError):
            tally.refused += 1
            await pause(stop, args.reopen_delay_s)
            continue
        tally.opened += 1
        read = asyncio.ensure_future(reader.read(4096))
        try:
            for byte in TRICKLE_REQUEST:
                if stop.is_set() or read.done():
                    break
                writer.write(bytes([byte]))
                try:
                    await writer.drain()
                except OSError:
                    break
                await asyncio.wait([read], timeout=args.interval_s)
            if not stop.is_set():
                await asyncio.wait([read], timeout=args.interval_s)
            if read.done() and not read.cancelled():
                note_response(read.result() if read.exception() is None else b"", tally)
                tally.cut(ident)
        finally:
            read.cancel()
            writer.close()
        await pause(stop, args.reopen_delay_s)


async def keepalive_client(ident, host, port, source, stop, tally, args):
    """Keeps one connection open the way a browser does: a request, then idle; when the server
    closes it, a new connection and a new request."""
    while not stop.is_set():
        try:
            reader, writer = await open_from(host, port, source)
        except (OSError, asyncio.TimeoutError):
            tally.refused += 1
            await pause(stop, args.reopen_delay_s)
            continue
        tally.opened += 1
        try:
            writer.write(f"GET /healthz HTTP/1.1\r\nHost: {host}:{port}\r\n\r\n".encode())
            await writer.drain()
            head = await wait_or_stop(asyncio.wait_for(reader.readuntil(b"}"), 10), stop)
            if head is not None:
                note_response(head, tally)
            data = await wait_or_stop(reader.read(4096), stop)
            if data is not None:
                tally.cut(ident)
        except (OSError, asyncio.TimeoutError, asyncio.IncompleteReadError):
            tally.cut(ident)
        finally:
            writer.close()
        await pause(stop, args.reopen_delay_s)


def http_request(host, port, method, path, body=None):
    """One request on a new connection from 127.0.0.1; returns (status, seconds)."""
    start = time.monotonic()
    with socket.create_connection((host, port), timeout=NORMAL_TIMEOUT_S,
                                  source_address=("127.0.0.1", 0)) as sock:
        payload = body.encode() if body is not None else b""
        head = f"{method} {path} HTTP/1.1\r\nHost: {host}:{port}\r\nConnection: close\r\n"
        if body is not None:
            head += f"Content-Type: application/json\r\nContent-Length: {len(payload)}\r\n"
        sock.sendall(head.encode() + b"\r\n" + payload)
        data = b""
        while True:
            sock.settimeout(max(0.01, NORMAL_TIMEOUT_S - (time.monotonic() - start)))
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    status = int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/") else 0
    return status, time.monotonic() - start


def normal_client(host, port, seconds, start_event, conn):
    """The measured client, in its own process; sends its results through `conn`."""
    start_event.wait(60)
    results = {"healthz": [], "force": [], "errors": []}
    deadline = time.monotonic() + seconds
    speed = 600.0
    while time.monotonic() < deadline:
        for kind, method, path, body in (
                ("healthz", "GET", "/healthz", None),
                ("force", "POST", "/v1/force-profile",
                 json.dumps({"speed_rpm": speed, "duration_s": 0.1, "include": []}))):
            try:
                status, elapsed = http_request(host, port, method, path, body)
                results[kind].append(elapsed)
                if status != 200:
                    results["errors"].append(f"{kind}: HTTP {status}")
            except OSError as error:
                results["errors"].append(f"{kind}: {type(error).__name__} {error}")
                results[kind].append(NORMAL_TIMEOUT_S)
        speed += 0.37  # a new run id each time: computed, not served from the store
        time.sleep(0.05)
    conn.send(results)


async def run(args, host, port, pids):
    stop = asyncio.Event()
    tally = Tally()
    sources = [f"127.0.0.{2 + i}" for i in range(args.addresses)]
    kind = {"silent": silent_client, "trickle": trickle_client,
            "keepalive": keepalive_client}[args.scenario]
    tasks = [asyncio.ensure_future(kind(i, host, port, sources[i % len(sources)], stop, tally,
                                        args))
             for i in range(args.count)]
    # The measured client runs in a process of its own, forked before it is needed.
    context = multiprocessing.get_context("fork")
    start_event = context.Event()
    receiver, sender = context.Pipe(duplex=False)
    measurer = context.Process(target=normal_client,
                               args=(host, port, args.seconds, start_event, sender))
    measurer.start()
    await asyncio.sleep(args.warmup_s)
    rss_before = rss_mib(pids)
    start_event.set()
    loop = asyncio.get_running_loop()
    results = await loop.run_in_executor(None, receiver.recv)
    rss_during, threads_during = rss_mib(pids), threads_of(pids[0] if pids else None)
    measurer.join(5)
    if args.check and args.scenario == "trickle":
        # Every trickling client cut off is an event to wait for, not a race with the clock.
        give_up = time.monotonic() + args.cut_wait_s
        while len(tally.clients_cut) < args.count and time.monotonic() < give_up:
            await asyncio.sleep(0.1)
    stop.set()
    await asyncio.wait(tasks, timeout=5)
    for t in tasks:
        t.cancel()
    return results, tally, rss_before, rss_during, threads_during


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def compose_environment(compose_path):
    """The SRBLAB_* settings deploy/compose.yaml gives the srblab service behind the front
    (not where it stores runs or listens: the test chooses those)."""
    import yaml
    with open(compose_path, encoding="utf-8") as f:
        service = yaml.safe_load(f)["services"]["srblab"]
    local = ("SRBLAB_STORE", "SRBLAB_HOST", "SRBLAB_PORT", "SRBLAB_DATA_DIR")
    return {k: str(v) for k, v in service.get("environment", {}).items()
            if k.startswith("SRBLAB_") and k not in local}


def start_server(binary, extra, env_extra):
    work = tempfile.mkdtemp(prefix="srblab-hostile-")
    env = dict(os.environ, **env_extra)
    proc = subprocess.Popen([binary, "serve", "--host", "127.0.0.1", "--port", "0", "--data-dir",
                             os.path.join(work, "data"), "--quiet", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if "listening on http://" in line:
            url = line.strip().split("listening on ", 1)[1].split()[0]
            return proc, url, work
        if proc.poll() is not None:
            break
    proc.kill()
    print("hostile_clients: the server did not start", file=sys.stderr)
    sys.exit(2)


def start_front(nginx, template, upstream, work):
    """Debian's nginx with the front template on a free loopback port; returns (proc, url)."""
    front = os.path.join(work, "front")
    for sub in ("", "body", "proxy", "fastcgi", "uwsgi", "scgi"):
        os.makedirs(os.path.join(front, sub), exist_ok=True)
        os.chmod(os.path.join(front, sub), 0o777)
    os.chmod(work, 0o755)
    port = free_port()
    with open(template, encoding="utf-8") as f:
        text = f.read()
    # What the nginx image's entrypoint does with its environment: only these two variables.
    text = text.replace("${SRBLAB_UPSTREAM}", upstream).replace("${SRBLAB_FRONT_PORT}",
                                                                f"127.0.0.1:{port}")
    with open(os.path.join(front, "srblab.conf"), "w", encoding="utf-8") as f:
        f.write(text)
    main_conf = os.path.join(front, "nginx.conf")
    with open(main_conf, "w", encoding="utf-8") as f:
        f.write(f"""worker_processes 1;
pid {front}/nginx.pid;
error_log {front}/error.log warn;
events {{ worker_connections 4096; }}
worker_rlimit_nofile 8192;
http {{
    access_log off;
    client_body_temp_path {front}/body;
    proxy_temp_path {front}/proxy;
    fastcgi_temp_path {front}/fastcgi;
    uwsgi_temp_path {front}/uwsgi;
    scgi_temp_path {front}/scgi;
    include {front}/srblab.conf;
}}
""")
    proc = subprocess.Popen([nginx, "-p", front, "-c", main_conf, "-g", "daemon off;"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            print(f"hostile_clients: nginx did not start: {proc.stderr.read()[-2000:]}",
                  file=sys.stderr)
            sys.exit(2)
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                return proc, f"http://127.0.0.1:{port}"
        except OSError:
            time.sleep(0.05)
    proc.kill()
    print("hostile_clients: nginx did not listen", file=sys.stderr)
    sys.exit(2)


def stop_process(proc, timeout=20):
    if proc is None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument("--binary", help="start this srblab binary on a free port")
    target.add_argument("--url", help="an already running server (or a front such as nginx)")
    parser.add_argument("--server-arg", action="append", default=[],
                        help="extra `srblab serve` argument (repeatable), with --binary")
    parser.add_argument("--pid", type=int, help="server pid for memory figures, with --url")
    parser.add_argument("--front-template", help="with --binary: nginx in front, this template")
    parser.add_argument("--compose", help="with --front-template: take the srblab service's "
                        "SRBLAB_* settings from this compose file")
    parser.add_argument("--nginx", default=shutil.which("nginx") or "/usr/sbin/nginx")
    parser.add_argument("--scenario", choices=("silent", "trickle", "keepalive"), required=True)
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--addresses", type=int, default=1, help="hostile source addresses")
    parser.add_argument("--seconds", type=float, default=15, help="measuring time, at most 120")
    parser.add_argument("--warmup-s", type=float, default=2.0)
    parser.add_argument("--interval-s", type=float, default=1.0, help="trickle: seconds per byte")
    parser.add_argument("--reopen-delay-s", type=float, default=0.5)
    parser.add_argument("--check", action="store_true",
                        help="fail on what holds at any speed (the ctest)")
    parser.add_argument("--check-latency", action="store_true",
                        help="also fail on the p99 bounds and the first cut's time (benchmark)")
    parser.add_argument("--cut-wait-s", type=float, default=60,
                        help="--check, trickle: how long to wait for every client to be cut")
    parser.add_argument("--max-healthz-p99-ms", type=float, default=100)
    parser.add_argument("--max-force-p99-ms", type=float, default=1000)
    parser.add_argument("--max-rss-growth-mib", type=float, default=64)
    parser.add_argument("--header-deadline-s", type=float, default=10)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    if not (1 <= args.count <= 2000 and 1 <= args.addresses <= 200 and 0 < args.seconds <= 120):
        sys.exit("hostile_clients: count 1..2000, addresses 1..200, seconds (0, 120]")
    if args.front_template and not args.binary:
        sys.exit("hostile_clients: --front-template needs --binary")
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    want = min(hard, args.count * 2 + 256)
    if soft < want:
        resource.setrlimit(resource.RLIMIT_NOFILE, (want, hard))
    server = front = None
    try:
        if args.binary:
            env = compose_environment(args.compose) if args.compose else {}
            server, url, work = start_server(args.binary, args.server_arg, env)
            pids = [server.pid]
            if args.front_template:
                upstream = urllib.parse.urlparse(url).netloc
                front, url = start_front(args.nginx, args.front_template, upstream, work)
                pids += [front.pid] + children_of(front.pid)
        else:
            url, pids = args.url, [args.pid] if args.pid else []
        parsed = urllib.parse.urlparse(url)
        results, tally, rss_before, rss_during, threads = asyncio.run(
            run(args, parsed.hostname, parsed.port, pids))
    finally:
        stop_process(front)
        stop_process(server)
    ms = lambda v: round(v * 1e3, 2)
    report = {
        "scenario": args.scenario, "count": args.count, "addresses": args.addresses,
        "seconds": args.seconds, "front": "nginx" if args.front_template else None,
        "healthz": {"n": len(results["healthz"]), "p50_ms": ms(percentile(results["healthz"], 50)),
                    "p99_ms": ms(percentile(results["healthz"], 99))},
        "force_profile": {"n": len(results["force"]),
                          "p50_ms": ms(percentile(results["force"], 50)),
                          "p99_ms": ms(percentile(results["force"], 99))},
        "errors": results["errors"][:10], "error_count": len(results["errors"]),
        "hostile": tally.as_dict(),
        # srblab's, plus nginx's master and workers with a front.
        "rss_mib": {"before": rss_before, "during": rss_during}, "server_threads": threads,
    }
    print(json.dumps(report) if args.json else json.dumps(report, indent=2))
    if not (args.check or args.check_latency):
        return 0
    failures = []
    if args.check_latency:
        if not report["healthz"]["p99_ms"] <= args.max_healthz_p99_ms:
            failures.append(
                f"/healthz p99 {report['healthz']['p99_ms']} ms > {args.max_healthz_p99_ms}")
        if not report["force_profile"]["p99_ms"] <= args.max_force_p99_ms:
            failures.append(f"force-profile p99 {report['force_profile']['p99_ms']} ms > "
                            f"{args.max_force_p99_ms}")
        if args.scenario == "trickle" and tally.first_cut_s is not None and \
                tally.first_cut_s > args.header_deadline_s + 2:
            failures.append(f"the first cut came at {tally.first_cut_s} s, after the deadline")
    if not report["healthz"]["n"] or not report["force_profile"]["n"]:
        failures.append("the normal client made no request of a kind")
    if report["error_count"]:
        failures.append(f"{report['error_count']} normal requests failed: {report['errors'][:3]}")
    if rss_before is not None and rss_during is not None and \
            rss_during - rss_before > args.max_rss_growth_mib:
        failures.append(f"memory grew {rss_during - rss_before:.1f} MiB > "
                        f"{args.max_rss_growth_mib}")
    if args.scenario == "trickle" and len(tally.clients_cut) < args.count:
        failures.append(f"only {len(tally.clients_cut)} of {args.count} trickling clients "
                        "were cut off by the header deadline")
    for f in failures:
        print("hostile_clients: FAIL: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
