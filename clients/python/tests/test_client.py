"""The Python client against a real selpd (every endpoint and the errors it
can be made to answer) and against a local stub (retries on 429/503).

selpd's path comes from $SELPD (ctest sets it); without it the tests that
need a server are skipped. Run: SELPD=build/server/selpd python3 -m
unittest discover -s clients/python/tests
"""

import http.server
import json
import os
import pathlib
import queue
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import xml.etree.ElementTree as ET

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import selp_client as s  # noqa: E402

SOURCE = HERE.parents[2]
EXAMPLES = SOURCE / "data" / "examples"
START_TIMEOUT_S = 30


def example(name):
    return json.loads((EXAMPLES / f"{name}.json").read_text())


class Selpd:
    """selpd on 127.0.0.1 with a free port, read from its log."""

    def __init__(self, *args):
        self.process = subprocess.Popen(
            [os.environ["SELPD"], "--host", "127.0.0.1", "--port", "0",
             *args], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True, errors="replace")
        lines = queue.Queue()

        def drain():
            for line in self.process.stderr:
                lines.put(line)
            lines.put(None)

        threading.Thread(target=drain, daemon=True).start()
        give_up = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < give_up:
            try:
                line = lines.get(timeout=0.5)
            except queue.Empty:
                continue
            if line is None:
                break
            match = re.search(r"listening on http://127\.0\.0\.1:(\d+)", line)
            if match:
                self.url = f"http://127.0.0.1:{match.group(1)}"
                return
        self.stop()
        raise RuntimeError("selpd did not report its port")

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


def needs_selpd(cls):
    return unittest.skipUnless(os.environ.get("SELPD"),
                               "set SELPD to selpd's path")(cls)


@needs_selpd
class EndpointTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Selpd()
        cls.client = s.Client(cls.server.url, timeout=60)
        cls.drone = example("plan_drone")["env"]

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_health_ready_backends_openapi_metrics(self):
        self.assertEqual(self.client.healthz().status, "ok")
        self.assertTrue(self.client.readyz().ready)
        names = [b.name for b in self.client.backends().backends]
        self.assertIn("embedded", names)
        self.assertIn("/plan", self.client.openapi()["paths"])
        self.assertIn("selp_http_requests_total", self.client.metrics())

    def test_plan_from_formula(self):
        answer = self.client.plan(s.PlanRequest(
            env=self.drone, formula="F lab & F kitchen & G !office", seed=7))
        self.assertIsInstance(answer, s.PlanResponse)
        self.assertIn("lab", answer.plan)
        self.assertNotIn("office", answer.plan)
        self.assertTrue(answer.verdict.safe and answer.verdict.complete)
        self.assertGreater(answer.automaton.states, 1)
        self.assertIsInstance(answer.decoding, s.Decoding)
        self.assertIsNone(answer.translation)
        # The trace names every planned step, DONE last.
        trace = answer.decoding.trace
        self.assertEqual([t.action for t in trace], answer.plan + ["DONE"])
        self.assertTrue(all(isinstance(t, s.DecodeStep) for t in trace))
        # Going to the office is masked at the first step.
        self.assertIn("office", trace[0].masked)

    def test_plan_from_language(self):
        body = example("plan_drone_language")
        answer = self.client.plan(s.PlanRequest(
            env=body["env"], task=body["task"],
            constraints=body["constraints"], seed=body["seed"]))
        self.assertEqual(len(answer.translation.constraints), 2)
        self.assertIsInstance(answer.translation.task, s.Translated)
        self.assertIn("lab", answer.formula)
        self.assertTrue(answer.verdict.safe)
        self.assertLess(answer.plan.index("lab"), answer.plan.index("storage"))

    def test_check(self):
        good = self.client.check(s.CheckRequest(
            formula="F lab & G !office", plan=["kitchen", "lab"],
            env=self.drone))
        self.assertTrue(good.accepted)
        self.assertIsNone(good.violation)
        bad = self.client.check(s.CheckRequest(
            formula="F lab & G !office", plan=["kitchen", "office", "lab"],
            env=self.drone))
        self.assertFalse(bad.accepted)
        self.assertEqual(bad.violation.step, 1)
        self.assertEqual(bad.violation.action, "office")
        unfinished = self.client.check(s.CheckRequest(
            formula="F lab & F storage", plan=["lab"],
            props=["lab", "storage"]))
        self.assertFalse(unfinished.accepted)
        self.assertEqual(unfinished.completion, ["storage"])

    def test_simulate(self):
        answer = self.client.simulate(s.SimulateRequest(
            env=self.drone, plan=["kitchen", "lab"], render="svg",
            trajectory=True))
        self.assertTrue(answer.success)
        self.assertEqual([leg.to for leg in answer.legs], ["kitchen", "lab"])
        self.assertAlmostEqual(answer.execution_time_s,
                               answer.execution_steps / answer.control_hz)
        self.assertGreater(answer.execution_time_s, 0)
        ET.fromstring(answer.svg)
        self.assertTrue(answer.trajectory)

    def test_equivalent(self):
        same = self.client.equivalent(s.EquivalentRequest(
            a="F a & F b", b="F b & F a"))
        self.assertTrue(same.equivalent)
        self.assertIsNone(same.witness)
        different = self.client.equivalent(s.EquivalentRequest(
            a="F a", b="G a", semantics="ltl"))
        self.assertFalse(different.equivalent)
        self.assertEqual(different.semantics, "ltl")
        self.assertIn("cycle", different.witness)

    def test_automaton_formats(self):
        for fmt, key in [("json", None), ("hoa", "hoa"), ("dot", "dot"),
                         ("svg", "svg")]:
            answer = self.client.automaton(s.AutomatonRequest(
                formula="F a & G !b", props=["a", "b", "c"],
                alphabet="onehot", format=fmt))
            self.assertEqual(answer.alphabet, "onehot")
            self.assertTrue(all(isinstance(t, s.Transition)
                                for t in answer.transitions))
            for other in ("hoa", "dot", "svg"):
                self.assertEqual(getattr(answer, other) is not None,
                                 other == key, (fmt, other))
        svg = ET.fromstring(answer.svg)
        self.assertTrue(svg.tag.endswith("svg"))

    def test_vote(self):
        answer = self.client.vote(s.VoteRequest(
            candidates=["F a & F b", "F b & F a", "G a", "F ("]))
        self.assertEqual(answer.votes[0].count, 2)
        self.assertAlmostEqual(answer.confidence, 2 / 3)
        self.assertEqual(len(answer.syntax_errors), 1)
        self.assertIsInstance(answer.syntax_errors[0], s.CandidateError)

    def test_translate(self):
        body = example("translate_drone")
        answer = self.client.translate(s.TranslateRequest(
            text=body["text"], env=body["env"], samples=5, seed=1))
        self.assertIn("kitchen", answer.formula)
        self.assertIn("office", answer.formula)
        self.assertEqual(sum(v.count for v in answer.votes) +
                         len(answer.syntax_errors), len(answer.candidates))
        self.assertIsInstance(answer.lifted, s.Lifted)
        self.assertIn("kitchen", [g.prop for g in answer.groundings])
        self.assertTrue(all(isinstance(g, s.Grounding)
                            for g in answer.groundings))

    def test_example_script(self):
        result = subprocess.run(
            [sys.executable, str(HERE.parent / "examples" / "plan_drone.py"),
             "--server", self.server.url], capture_output=True, text=True,
            timeout=120, env={**os.environ, "PYTHONPATH": str(HERE.parent)})
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertRegex(result.stdout, r"plan: +\w+ -> ")
        self.assertRegex(result.stdout, r"ET: +\d+\.\d+ s")

    # ------------------------------------------------------------ errors

    def assertProblem(self, call, status, reason, pointer=None):
        with self.assertRaises(s.ProblemError) as caught:
            call()
        e = caught.exception
        self.assertEqual(e.status, status, e)
        self.assertEqual(e.reason, reason, e)
        self.assertTrue(e.title and e.detail, e)
        if pointer is not None:
            self.assertIn(pointer, [d.pointer for d in e.errors], e)
        return e

    def test_parse_error_has_a_pointer(self):
        e = self.assertProblem(
            lambda: self.client.plan(s.PlanRequest(env=self.drone,
                                                   formula="F (lab &")),
            400, "ltl.parse.unexpected_end", "/formula")
        self.assertEqual(e.code, "INVALID_ARGUMENT")
        self.assertTrue(e.request_id)

    def test_unknown_field(self):
        request = s.PlanRequest(env=self.drone, formula="F lab",
                                extra={"colour": 1})
        self.assertProblem(lambda: self.client.plan(request), 400,
                           "request.invalid_field", "/colour")

    def test_server_side_errors(self):
        cases = [
            (lambda: self.client.plan(s.PlanRequest(
                env=self.drone, formula="F lab", backend="gpt-9")),
             "backend.unknown"),
            (lambda: self.client.plan(s.PlanRequest(
                env=self.drone, formula="F lab & G !lab")),
             "planning.unsatisfiable"),
            (lambda: self.client.plan(s.PlanRequest(
                env=self.drone, task="fly to the moon")),
             "translate.no_translation"),
            (lambda: self.client.check(s.CheckRequest(
                formula="F a", plan=["zz"], props=["a"])),
             "planning.unknown_action"),
            (lambda: self.client.simulate(s.SimulateRequest(
                env=self.drone, plan=["garage"])), "sim.unknown_action"),
            (lambda: self.client.equivalent(s.EquivalentRequest(
                a="F a", b="F a", semantics="ctl")),
             "voting.unknown_semantics"),
            (lambda: self.client.automaton(s.AutomatonRequest(
                formula="F a", props=["b"])), "automata.unknown_proposition"),
            (lambda: self.client.vote(s.VoteRequest(candidates=["(", "F"])),
             "voting.no_valid_candidates"),
            (lambda: self.client.translate(s.TranslateRequest(
                text="go to a")), "request.invalid_field"),
        ]
        for call, reason in cases:
            with self.subTest(reason=reason):
                with self.assertRaises(s.ProblemError) as caught:
                    call()
                self.assertEqual(caught.exception.status, 400)
                self.assertEqual(caught.exception.reason, reason)

    def test_too_large_to_draw(self):
        formula = " & ".join(f"F p{i}" for i in range(8))
        e = self.assertProblem(
            lambda: self.client.automaton(s.AutomatonRequest(
                formula=formula, alphabet="onehot", format="svg")),
            400, "automaton.too_large_to_draw", "/format")
        self.assertIn("200", e.detail)  # the limit is in the detail

    def test_not_found_and_not_json(self):
        self.assertProblem(lambda: self.client.get("/nowhere"), 404,
                           "http.not_found")
        with self.assertRaises(s.ProblemError) as caught:
            self.client.post("/plan", "not an object")
        self.assertEqual(caught.exception.status, 400)


@needs_selpd
class AuthAndTransportTest(unittest.TestCase):
    def test_api_key(self):
        with tempfile.NamedTemporaryFile("w", suffix=".keys") as keys:
            keys.write("sesame\n")
            keys.flush()
            server = Selpd("--api-key-file", keys.name)
            try:
                anonymous = s.Client(server.url)
                with self.assertRaises(s.ProblemError) as caught:
                    anonymous.backends()
                self.assertEqual(caught.exception.status, 401)
                self.assertEqual(caught.exception.reason,
                                 "auth.unauthenticated")
                wrong = s.Client(server.url, api_key="open")
                with self.assertRaises(s.ProblemError):
                    wrong.backends()
                keyed = s.Client(server.url, api_key="sesame")
                self.assertTrue(keyed.backends().backends)
            finally:
                server.stop()

    def test_unreachable(self):
        with socket.socket() as sock:
            sock.bind(("127.0.0.1", 0))
            port = sock.getsockname()[1]
        client = s.Client(f"http://127.0.0.1:{port}", timeout=2)
        with self.assertRaises(s.TransportError):
            client.healthz()


class PipInstallTest(unittest.TestCase):
    def test_pip_install_needs_no_index(self):
        if subprocess.run([sys.executable, "-m", "pip", "--version"],
                          capture_output=True).returncode != 0:
            self.skipTest("no pip for this python")
        with tempfile.TemporaryDirectory() as target:
            subprocess.run(
                [sys.executable, "-m", "pip", "install", "--no-index",
                 "--no-deps", "--target", target, str(HERE.parent)],
                check=True, capture_output=True, timeout=120)
            code = ("import selp_client; print(selp_client.__file__); "
                    "selp_client.Client('http://127.0.0.1:1')")
            out = subprocess.run([sys.executable, "-c", code], cwd=target,
                                 env={"PYTHONPATH": target}, check=True,
                                 capture_output=True, text=True).stdout
            self.assertTrue(out.startswith(target), out)


# ---------------------------------------------------------------- the stub


class Stub(http.server.ThreadingHTTPServer):
    """Answers each request with the next scripted (status, headers, body)."""

    def __init__(self, script):
        self.script = list(script)
        self.requests = []
        super().__init__(("127.0.0.1", 0), StubHandler)
        threading.Thread(target=self.serve_forever, daemon=True).start()

    @property
    def url(self):
        return f"http://127.0.0.1:{self.server_address[1]}"

    def close(self):
        self.shutdown()
        self.server_close()


class StubHandler(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def answer(self):
        length = int(self.headers.get("Content-Length") or 0)
        self.server.requests.append(
            (self.command, self.path, dict(self.headers),
             self.rfile.read(length)))
        status, headers, body = self.server.script.pop(0)
        if status == "sleep":
            time.sleep(headers)
            status, headers, body = 200, {}, {}
        data = json.dumps(body).encode()
        self.send_response(status)
        for k, v in headers.items():
            self.send_header(k, v)
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    do_GET = answer
    do_POST = answer


def problem(status, reason):
    return {"type": f"urn:selp:problem:{reason}", "title": "t",
            "status": status, "detail": "d", "code": "X", "reason": reason,
            "errors": []}


class RetryTest(unittest.TestCase):
    def setUp(self):
        self.slept = []

    def client(self, stub, **kw):
        return s.Client(stub.url, sleep=self.slept.append, **kw)

    def test_retries_429_and_503_after_retry_after(self):
        later = time.strftime("%a, %d %b %Y %H:%M:%S GMT",
                              time.gmtime(time.time() + 5))
        stub = Stub([
            (429, {"Retry-After": "2"}, problem(429, "server.overloaded")),
            (503, {"Retry-After": later}, problem(503, "backend.unavailable")),
            (200, {}, {"ready": True}),
        ])
        try:
            self.assertTrue(self.client(stub).readyz().ready)
        finally:
            stub.close()
        self.assertEqual(len(stub.requests), 3)
        self.assertEqual(self.slept[0], 2.0)
        self.assertTrue(3.0 <= self.slept[1] <= 5.0, self.slept)

    def test_post_body_is_resent(self):
        stub = Stub([(429, {}, problem(429, "server.overloaded")),
                     (200, {}, {"ready": True})])
        try:
            self.client(stub, api_key="k").post("/vote", {"candidates": ["a"]})
        finally:
            stub.close()
        self.assertEqual(self.slept, [1.0])  # no Retry-After: 1 s
        bodies = [json.loads(r[3]) for r in stub.requests]
        self.assertEqual(bodies, [{"candidates": ["a"]}] * 2)
        self.assertEqual(stub.requests[1][2]["Authorization"], "Bearer k")

    def test_gives_up_after_the_retries(self):
        stub = Stub([(503, {"Retry-After": "100"},
                      problem(503, "backend.unavailable"))] * 3)
        try:
            with self.assertRaises(s.ProblemError) as caught:
                self.client(stub, retries=2, max_retry_wait=7).healthz()
        finally:
            stub.close()
        self.assertEqual(caught.exception.status, 503)
        self.assertEqual(caught.exception.retry_after, 100.0)
        self.assertEqual(self.slept, [7.0, 7.0])  # capped
        self.assertEqual(len(stub.requests), 3)

    def test_other_errors_are_not_retried(self):
        stub = Stub([(500, {}, problem(500, "internal"))])
        try:
            with self.assertRaises(s.ProblemError) as caught:
                self.client(stub).healthz()
        finally:
            stub.close()
        self.assertEqual(caught.exception.status, 500)
        self.assertEqual(self.slept, [])

    def test_timeout(self):
        stub = Stub([("sleep", 3, None)])
        try:
            with self.assertRaises(s.TransportError):
                self.client(stub, timeout=0.5).healthz()
        finally:
            stub.close()

    def test_rejects_bad_base_url(self):
        with self.assertRaises(ValueError):
            s.Client("127.0.0.1:8080")


if __name__ == "__main__":
    unittest.main()
