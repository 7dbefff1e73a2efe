#!/usr/bin/env python3
"""Hostile clients against a real selpd on 127.0.0.1 (a free port).

Each case is one attack of issue 15: it asserts selpd's answer, that
/healthz answers within HEALTH_BOUND_S on a fresh connection while the
attack runs, and that selpd's peak RSS stays under RSS_BOUND_MB. The script
starts selpd itself, stops it with SIGTERM at the end and checks that it
exits 0. Every network wait is bounded; the whole run takes about a minute.

Usage: hostile_test.py SELPD [--table]   (--table prints the measurements)
"""

import json
import os
import select
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

HEALTH_BOUND_S = 1.0
RSS_BOUND_MB = 600
HTTP_THREADS = 2  # compute workers; default max_in_flight = 4 x this

FAILURES = []
TABLE = []


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Selpd:
    def __init__(self, binary, *args, env_extra=None):
        self.port = free_port()
        self.log = tempfile.TemporaryFile()
        env = dict(os.environ)
        env.update(env_extra or {})
        self.proc = subprocess.Popen(
            [binary, "--port", str(self.port), "--http-threads",
             str(HTTP_THREADS), "--log-level", "warn", *args],
            stdout=self.log, stderr=self.log, env=env)
        give_up = time.time() + 15
        while time.time() < give_up:
            try:
                if get(self.port, "/healthz", timeout=1)[0] == 200:
                    return
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("selpd did not start")

    def rss_mb(self, field="VmRSS"):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1]) / 1024
        return 0.0

    def stop(self, timeout=20):
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None

    def output(self):
        self.log.seek(0)
        return self.log.read().decode(errors="replace")


def connect(port, timeout=5):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    s.settimeout(timeout)
    return s


def read_response(s, buffer=b"", head_only=False):
    """Reads one final response from s; returns (status, headers, body, rest).
    Interim 1xx responses are skipped, as RFC 9110 requires of clients."""
    while True:
        while b"\r\n\r\n" not in buffer:
            chunk = s.recv(65536)
            if not chunk:
                raise EOFError("connection closed before a response")
            buffer += chunk
        head, _, buffer = buffer.partition(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        status = int(lines[0].split()[1])
        headers = {}
        for line in lines[1:]:
            name, _, value = line.partition(":")
            headers[name.strip().lower()] = value.strip()
        if 100 <= status < 200:
            continue
        length = 0 if head_only else int(headers.get("content-length", "0"))
        while len(buffer) < length:
            chunk = s.recv(65536)
            if not chunk:
                raise EOFError("connection closed inside a body")
            buffer += chunk
        return status, headers, buffer[:length], buffer[length:]


def exchange(port, raw, timeout=10):
    with connect(port, timeout) as s:
        s.sendall(raw)
        status, headers, body, _ = read_response(s)
        return status, headers, body


def get(port, path, timeout=5):
    return exchange(port, f"GET {path} HTTP/1.1\r\nHost: x\r\n"
                    "Connection: close\r\n\r\n".encode(), timeout)


def post(path, body, extra=""):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    return (f"POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: "
            f"application/json\r\nContent-Length: {len(data)}\r\n{extra}"
            "Connection: close\r\n\r\n").encode() + data


def closed_after(s, timeout=3):
    """True if the server closes s (EOF or reset) within timeout."""
    s.settimeout(timeout)
    try:
        while True:
            if not s.recv(65536):
                return True
    except (ConnectionResetError, BrokenPipeError):
        return True
    except socket.timeout:
        return False


class HealthProbe:
    """Probes /healthz every 200 ms on fresh connections while an attack
    runs; records the worst latency and any failure."""

    def __init__(self, port):
        self.port = port
        self.worst = 0.0
        self.failures = 0
        self.count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            start = time.monotonic()
            try:
                ok = get(self.port, "/healthz", timeout=HEALTH_BOUND_S * 3)[0] == 200
            except (OSError, EOFError):
                ok = False
            elapsed = time.monotonic() - start
            self.count += 1
            self.worst = max(self.worst, elapsed)
            if not ok or elapsed > HEALTH_BOUND_S:
                self.failures += 1
            self._stop.wait(0.2)

    def finish(self):
        self._stop.set()
        self._thread.join()
        return self


def case(name, server, attack):
    """Runs attack(port) -> (ok, answer text) under a health probe."""
    probe = HealthProbe(server.port)
    try:
        ok, answer = attack(server.port)
    except Exception as e:  # noqa: BLE001 - a crash of the case is a failure
        ok, answer = False, f"exception {type(e).__name__}: {e}"
    probe.finish()
    peak = server.rss_mb("VmHWM")
    healthy = probe.failures == 0 and probe.count > 0
    row = (name, answer, probe.worst * 1000, probe.count, peak)
    TABLE.append(row)
    verdict = "ok" if ok and healthy and peak < RSS_BOUND_MB else "FAIL"
    print(f"[{verdict}] {name}: {answer}; /healthz worst {probe.worst*1000:.0f} ms"
          f" over {probe.count} probes ({probe.failures} late or failed);"
          f" peak RSS {peak:.0f} MB", flush=True)
    if verdict != "ok":
        FAILURES.append(name)


def problem(status, headers, body):
    try:
        reason = json.loads(body).get("reason", "")
    except ValueError:
        reason = "(no json)"
    return f"{status} {reason}", headers.get("content-type", "")


# ------------------------------------------------------------------ attacks


def slowloris(port, connections=16, seconds=4.5):
    """More connections than workers, each sending a header byte a second:
    each ends with 408 once head_timeout_s (3 s here) passes."""
    socks = [connect(port) for _ in range(connections)]
    line = b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: "
    start = time.monotonic()
    statuses = []
    sent = [0] * connections
    while time.monotonic() - start < seconds:
        for i, s in enumerate(socks):
            # Stop trickling once the server has answered (408).
            if select.select([s], [], [], 0)[0]:
                sent[i] = len(line)
            if sent[i] < len(line):
                try:
                    s.send(line[sent[i]:sent[i] + 1])
                    sent[i] += 1
                except OSError:
                    sent[i] = len(line)
        time.sleep(1.0)
    for s in socks:
        try:
            statuses.append(read_response(s)[0])
        except (OSError, EOFError):
            statuses.append("closed")
        s.close()
    elapsed = time.monotonic() - start
    ok = all(st == 408 for st in statuses)
    return ok, f"{statuses.count(408)}/{connections} got 408 in {elapsed:.1f} s"


def idle_connections(port, connections=300):
    """Many idle connections hold no worker: each is closed after the
    keep-alive/head timeout, and meanwhile everything still answers."""
    socks = [connect(port) for _ in range(connections)]
    status = get(port, "/readyz")[0]
    closed = sum(closed_after(s, 5) for s in socks)
    for s in socks:
        s.close()
    return status == 200 and closed == connections, \
        f"/readyz {status} with {connections} idle; {closed} closed by timeout"


def framing(port):
    """Ambiguous framing is 400 and closes the connection."""
    cases = {
        "Content-Length: abc": 400,
        "Content-Length: 0x40": 400,
        "Content-Length: 23abc": 400,
        "Content-Length: +23": 400,
        "Content-Length: -1": 400,
        "Content-Length: 23, 23": 400,
        "Content-Length: 2\r\nContent-Length: 3": 400,
        "Transfer-Encoding : chunked": 400,
        "Content-Length : 2": 400,
        "Transfer-Encoding: chunked\r\nContent-Length: 2": 400,
        "Transfer-Encoding: chunked": 411,
        " Folded: x": 400,
    }
    bad = []
    for header, want in cases.items():
        with connect(port) as s:
            s.sendall(f"POST /check HTTP/1.1\r\nHost: x\r\nContent-Type: "
                      f"application/json\r\n{header}\r\n\r\n{{}}".encode())
            status, headers, body, _ = read_response(s)
            if status != want or headers.get("connection") != "close" \
                    or not closed_after(s):
                bad.append(f"{header!r}: {status}")
    # Two requests in one: the unread bytes of a rejected body never run.
    smuggled = (b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
    with connect(port) as s:
        s.sendall(b"POST /check HTTP/1.1\r\nHost: x\r\nContent-Type: "
                  b"application/json\r\nContent-Length: 99999999999\r\n\r\n"
                  + b"x" * 5000 + smuggled)
        first = read_response(s)
        try:
            rest = first[3] + s.recv(65536)
        except OSError:
            rest = b""
        if first[0] != 413 or b"HTTP/1.1" in rest:
            bad.append(f"smuggling: {first[0]}, then {rest[:40]!r}")
    return not bad, f"{len(cases) + 1} framings rejected" + (
        f"; wrong: {bad}" if bad else "")


def huge_head(port):
    """Head over 64 KiB or with over 100 fields: 431 problem+json."""
    results = []
    many = "".join(f"X-H{i}: v\r\n" for i in range(101))
    big = "X-Big: " + "a" * 70000 + "\r\n"
    for extra in (many, big):
        with connect(port) as s:
            try:
                s.sendall(f"GET /healthz HTTP/1.1\r\nHost: x\r\n{extra}\r\n"
                          .encode())
            except OSError:
                pass
            status, headers, body, _ = read_response(s)
            results.append(problem(status, headers, body))
    ok = all(r == ("431 http.header_too_large", "application/problem+json")
             for r in results)
    return ok, ", ".join(r[0] for r in results)


def long_header_stream(port):
    """32 k headers of 8 kB sent as fast as possible: cut off at 64 KiB."""
    with connect(port) as s:
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
        sent = 0
        try:
            for i in range(32000):
                s.sendall(f"X-{i}: {'b' * 8000}\r\n".encode())
                sent += 8000
        except OSError:
            pass
        try:
            status = read_response(s)[0]
        except (OSError, EOFError):
            status = "closed"
    return status == 431, f"{status} after {sent // 1024} KiB sent"


def pipelining(port):
    """Two requests in one packet: two answers, in order."""
    with connect(port) as s:
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                  b"GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n"
                  + post("/check", {"formula": "F a", "trace": [["a"]]}))
        first = read_response(s)
        second = read_response(s, first[3])
        third = read_response(s, second[3])
    ok = (first[0], second[0]) == (200, 200) and b"status" in first[2] \
        and b"ready" in second[2] and third[0] in (200, 400)
    return ok, f"answers {first[0]}, {second[0]}, {third[0]} in order"


def half_close(port):
    """A client that shuts down its sending side still gets its answer."""
    with connect(port) as s:
        s.sendall(post("/equivalent", {"a": "F a", "b": "F F a"}))
        s.shutdown(socket.SHUT_WR)
        status, _, body, _ = read_response(s)
    return status == 200, f"{status} after SHUT_WR"


def overload(port, clients=24):
    """More concurrent slow POSTs than max_in_flight (4 x workers = 8):
    the excess gets 429 with Retry-After at once."""
    body = {"formula": SLOW_FORMULA, "props": SLOW_PROPS, "alphabet": "full"}
    results = []
    lock = threading.Lock()

    def one():
        try:
            status, headers, _ = exchange(port, post("/automaton", body), 30)
            with lock:
                results.append((status, headers.get("retry-after")))
        except (OSError, EOFError) as e:
            with lock:
                results.append((str(e), None))

    threads = [threading.Thread(target=one) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(40)
    refused = [r for r in results if r[0] == 429]
    ok = len(refused) >= clients - 4 * HTTP_THREADS and \
        all(r[1] == "1" for r in refused)
    statuses = sorted({str(r[0]) for r in results})
    return ok, f"{len(refused)}/{clients} got 429 (statuses {statuses})"


def disconnect_cancels(port):
    """Clients that close while their request runs: the requests are
    cancelled, so the compute pool is free again long before the deadline."""
    body = {"formula": SLOW_FORMULA, "props": SLOW_PROPS, "alphabet": "full"}
    for _ in range(4 * HTTP_THREADS):
        s = connect(port)
        s.sendall(post("/automaton", body))
        s.close()
    time.sleep(0.5)
    start = time.monotonic()
    in_flight = None
    while time.monotonic() - start < 5:
        metrics = get(port, "/metrics")[2].decode()
        for line in metrics.splitlines():
            if line.startswith("selp_http_in_flight "):
                in_flight = float(line.split()[1])
        if in_flight == 0:
            break
        time.sleep(0.1)
    took = time.monotonic() - start + 0.5
    return in_flight == 0, f"in flight back to {in_flight} after {took:.1f} s"


def unknown_fields(port):
    """200 000 unknown keys: a capped list of violations, a small answer."""
    body = "{" + ",".join(f'"k{i}":1' for i in range(200000)) + \
        ',"formula":"F a","trace":[["a"]]}'
    status, headers, answer = exchange(port, post("/check", body.encode()), 30)
    parsed = json.loads(answer)
    errors = parsed.get("errors", [])
    ok = status == 400 and len(errors) <= 101 and len(answer) < 64 * 1024
    return ok, f"{status} {parsed.get('reason')} with {len(errors)} errors, " \
        f"{len(answer)} bytes"


def huge_number(port):
    """1e999 is a clear 400 without library internals in the detail."""
    status, _, answer = exchange(port, post(
        "/check", b'{"formula":"F a","trace":[["a"]],"x":1e999}'))
    ok = status == 400 and b"json.exception" not in answer
    return ok, f"{status} {json.loads(answer).get('reason')}"


def state_budget(port):
    """A full alphabet over many props is refused before allocating: a 400
    budget_exceeded decided from the conjuncts' sizes, not a 504 at the
    deadline (4 s here)."""
    formula = " & ".join(f"F(p{i} & X(X(X(q{i}))))" for i in range(8))
    props = [f"p{i}" for i in range(8)] + [f"q{i}" for i in range(8)]
    start = time.monotonic()
    status, _, answer = exchange(port, post("/automaton", {
        "formula": formula, "props": props, "alphabet": "full"}), 60)
    took = time.monotonic() - start
    reason = json.loads(answer).get("reason", "")
    ok = status == 400 and reason == "automata.budget_exceeded"
    return ok, f"{status} {reason} after {took:.1f} s"


def response_budget(port):
    """A huge /automaton answer is cut by the response budget or the
    deadline, not built to the end."""
    props = [f"p{i}" for i in range(16)]
    start = time.monotonic()
    status, _, answer = exchange(port, post("/automaton", {
        "formula": "F(p0 & X(X(X(p8))))", "props": props,
        "alphabet": "full"}), 60)
    took = time.monotonic() - start
    reason = json.loads(answer).get("reason", "") if status != 200 else ""
    ok = status in (400, 413, 504) and took < 10
    return ok, f"{status} {reason} after {took:.1f} s, {len(answer)} bytes"


CACHE_BYTES = 24 << 20


def cache_bytes(port):
    """Distinct automata of ~8 MB tables each: the cache stays within
    automaton_cache_bytes (the answers themselves are refused by the
    response budget, but the automata are built and cached)."""
    held = []
    for n in range(8):
        formula = f"F(a & {'X(' * (11 + n % 2)}b{')' * (12 + n % 2)}" + \
            f" & F({'cdef'[n // 2]})"
        status, _, _ = exchange(port, post("/automaton", {
            "formula": formula, "props": list("abcdefgh"),
            "alphabet": "full"}), 30)
        metrics = get(port, "/metrics")[2].decode()
        for line in metrics.splitlines():
            if line.startswith("selp_automaton_cache_bytes "):
                held.append(float(line.split()[1]))
    peak = max(held) if held else -1
    ok = len(held) == 8 and 0 < peak <= CACHE_BYTES
    return ok, f"cache held at most {peak / 2**20:.1f} MiB (limit " \
        f"{CACHE_BYTES >> 20} MiB)"


def unauthenticated_bodies(port):
    """With API keys, a 401 comes before the body is read."""
    with connect(port) as s:
        s.sendall(b"POST /plan HTTP/1.1\r\nHost: x\r\nContent-Type: "
                  b"application/json\r\nContent-Length: 15000000\r\n\r\n")
        status, headers, body, _ = read_response(s)
        closed = closed_after(s)
    ok = status == 401 and closed
    return ok, f"{status} before the body, connection closed: {closed}"


def backlog(port, connections=200):
    """A burst of simultaneous connections is answered, none refused."""
    results = []
    lock = threading.Lock()

    def one():
        try:
            status = get(port, "/readyz", 10)[0]
        except (OSError, EOFError) as e:
            status = type(e).__name__
        with lock:
            results.append(status)

    threads = [threading.Thread(target=one) for _ in range(connections)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(20)
    good = results.count(200)
    return good == connections, f"{good}/{connections} answered"


# A formula whose automaton over a full alphabet takes seconds and polls
# the deadline (so that cancellation is visible).
SLOW_FORMULA = "F(a & " + "X(" * 18 + "b" + ")" * 19
SLOW_PROPS = ["a", "b", "c", "d", "e", "f"]


def sigterm_with_slow_clients(binary):
    """SIGTERM while 8 slow clients hold connections and one request runs:
    the slow ones are closed at once, the running one gets its answer
    (here the 504 of its 2 s deadline, within the 5 s grace), and selpd
    exits 0."""
    server = Selpd(binary, "--shutdown-grace-s", "5", "--request-deadline-s",
                   "2")
    socks = [connect(server.port) for _ in range(8)]
    for s in socks:
        s.send(b"GET /healthz HTTP/1.1\r\n")
    running = connect(server.port)
    running.sendall(post("/automaton", {"formula": SLOW_FORMULA,
                                        "props": SLOW_PROPS,
                                        "alphabet": "full"}))
    time.sleep(0.3)
    start = time.monotonic()
    server.proc.send_signal(signal.SIGTERM)
    slow_closed = sum(closed_after(s, 1) for s in socks)
    try:
        answer = read_response(running)[0]
    except (OSError, EOFError) as e:
        answer = type(e).__name__
    code = server.stop(timeout=15)
    took = time.monotonic() - start
    for s in socks + [running]:
        s.close()
    ok = code == 0 and took < 5 and slow_closed == 8 and answer == 504
    text = (f"{slow_closed}/8 slow closed, in-flight answered {answer}, "
            f"exit {code} after {took:.1f} s")
    TABLE.append(("SIGTERM, 8 slow clients + 1 running", text, 0.0, 0, 0.0))
    print(f"[{'ok' if ok else 'FAIL'}] SIGTERM: {text}", flush=True)
    if not ok:
        FAILURES.append("sigterm")


def main():
    binary = sys.argv[1]
    server = Selpd(binary, "--head-timeout-s", "3", "--keep-alive-timeout-s",
                   "2", "--request-deadline-s", "4", "--max-response-bytes",
                   str(4 << 20), "--automaton-cache-bytes", str(CACHE_BYTES))
    try:
        for name, attack in [
            ("slowloris: 16 conns, 1 byte/s", slowloris),
            ("300 idle connections", idle_connections),
            ("ambiguous framing and smuggling", framing),
            ("head > 64 KiB / > 100 fields", huge_head),
            ("32k x 8 kB headers streamed", long_header_stream),
            ("pipelined requests", pipelining),
            ("half-closed client", half_close),
            ("burst of 200 connections (backlog)", backlog),
            ("24 concurrent slow POSTs", overload),
            ("clients that disconnect", disconnect_cancels),
            ("200k unknown fields", unknown_fields),
            ("1e999", huge_number),
            ("8 conjuncts x 16 props (state bytes)", state_budget),
            ("26 MB /automaton answer", response_budget),
            ("8 distinct large automata (cache bytes)", cache_bytes),
        ]:
            case(name, server, attack)
    finally:
        code = server.stop()
        if code != 0:
            FAILURES.append(f"selpd exit {code}")
            print(server.output()[-4000:])
    keys = tempfile.NamedTemporaryFile("w", delete=False)
    keys.write("hostile-test-key\n")
    keys.close()
    authed = Selpd(binary, "--api-key-file", keys.name)
    try:
        case("15 MB unauthenticated body", authed, unauthenticated_bodies)
    finally:
        authed.stop()
        os.unlink(keys.name)
    sigterm_with_slow_clients(binary)
    if "--table" in sys.argv:
        print("\n| attack | answer | /healthz worst | probes | peak RSS |")
        print("|---|---|---|---|---|")
        for name, answer, worst, count, peak in TABLE:
            print(f"| {name} | {answer} | {worst:.0f} ms | {count} | "
                  f"{peak:.0f} MB |")
    if FAILURES:
        print("FAILED:", ", ".join(FAILURES))
        return 1
    print("all hostile-client cases passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
