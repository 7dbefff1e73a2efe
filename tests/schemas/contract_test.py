#!/usr/bin/env python3
"""The HTTP contract: schemas/ against the examples and a real selpd.

Run by ctest as schemas.contract:

    contract_test.py --selpd build/bin/selpd --source-dir .

1. Every schemas/*.schema.json is a valid JSON Schema 2020-12, and
   schemas/openapi.json names every one of them.
2. Every data/examples/<endpoint>_*.json validates against the endpoint's
   request schema.
3. A real selpd (127.0.0.1, a free port) answers a catalogue of good and bad
   requests to every endpoint; every answer has its documented status and
   reason, and its body validates against the response schema (2xx) or the
   problem schema. Where a request schema can decide, it agrees with the
   server on accepting or rejecting the body.
4. GET /openapi.json is a self-contained OpenAPI 3.1 document whose schemas
   are the files (bundled as cmake/SelpBundleOpenApi.cmake does) and whose
   examples validate against their request schemas.

Validation uses python3-jsonschema (Debian 12 ships 4.10; newer versions
with the `referencing` library work too). Every network wait is bounded and
the servers are killed in `finally`.
"""

import argparse
import copy
import http.client
import json
import os
import pathlib
import queue
import re
import signal
import subprocess
import sys
import threading
import time

try:
    import jsonschema
    from jsonschema import Draft202012Validator
except ImportError:  # pragma: no cover - environment problem
    sys.exit("contract_test.py: python3-jsonschema is missing "
             "(scripts/packages.txt; run scripts/install-deps.sh)")

HTTP_TIMEOUT_S = 60.0
START_TIMEOUT_S = 30.0
STOP_TIMEOUT_S = 15.0

# Endpoint -> (method, request schema file or None, response schema file).
ENDPOINTS = {
    "/plan": ("POST", "plan.request", "plan.response"),
    "/check": ("POST", "check.request", "check.response"),
    "/simulate": ("POST", "simulate.request", "simulate.response"),
    "/equivalent": ("POST", "equivalent.request", "equivalent.response"),
    "/automaton": ("POST", "automaton.request", "automaton.response"),
    "/vote": ("POST", "vote.request", "vote.response"),
    "/translate": ("POST", "translate.request", "translate.response"),
    "/backends": ("GET", None, "backends.response"),
    "/healthz": ("GET", None, "healthz.response"),
    "/readyz": ("GET", None, "readyz.response"),
    "/metrics": ("GET", None, None),  # Prometheus text
    "/openapi.json": ("GET", None, None),
    "/": ("GET", None, None),  # the web console's page (HTML)
}

# google.rpc code -> HTTP status (common/error.cc HttpStatusFor).
CODE_STATUS = {
    "CANCELLED": 499, "INVALID_ARGUMENT": 400, "DEADLINE_EXCEEDED": 504,
    "NOT_FOUND": 404, "RESOURCE_EXHAUSTED": 429, "FAILED_PRECONDITION": 400,
    "OUT_OF_RANGE": 400, "UNIMPLEMENTED": 501, "INTERNAL": 500,
    "UNAVAILABLE": 503, "UNAUTHENTICATED": 401,
}


class Failures:
    """Collects failed checks so that one run reports all of them."""

    def __init__(self):
        self.messages = []
        self.checks = 0

    def check(self, condition, message):
        self.checks += 1
        if not condition:
            self.messages.append(message)
            print("FAIL: " + message, file=sys.stderr)
        return condition


# --- schemas -----------------------------------------------------------------


class SchemaSet:
    """The schema files, with cross-file $refs resolvable by file name."""

    def __init__(self, schema_dir):
        self.dir = schema_dir
        self.files = {}
        for path in sorted(schema_dir.glob("*.schema.json")):
            with open(path, encoding="utf-8") as f:
                self.files[path.name] = json.load(f)
        self._registry = None
        try:
            import referencing
            import referencing.jsonschema
            self._registry = referencing.Registry().with_resources(
                (name, referencing.Resource.from_contents(
                    schema,
                    default_specification=referencing.jsonschema.DRAFT202012))
                for name, schema in self.files.items())
        except ImportError:
            pass  # jsonschema < 4.18: RefResolver below

    def validator(self, name):
        schema = self.files[name + ".schema.json"]
        if self._registry is not None:
            return Draft202012Validator(schema, registry=self._registry)
        resolver = jsonschema.RefResolver(
            base_uri=name + ".schema.json", referrer=schema, store=self.files)
        return Draft202012Validator(schema, resolver=resolver)

    def errors(self, name, instance):
        return [f"{'/'.join(map(str, e.absolute_path)) or '(root)'}: "
                f"{e.message[:300]}"
                for e in self.validator(name).iter_errors(instance)]


def document_validator(document, component):
    """Validates against components/schemas/<component> of an OpenAPI
    document, resolving "#/components/..." inside the document."""
    root = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$ref": "#/components/schemas/" + component,
        "components": document["components"],
    }
    return Draft202012Validator(root)


def bundled_component(files, file_name, component_of):
    """What cmake/SelpBundleOpenApi.cmake makes of one schema file."""
    schema = copy.deepcopy(files[file_name])
    schema.pop("$schema", None)
    name = component_of[file_name]

    def rewrite(node):
        if isinstance(node, dict):
            out = {}
            for key, value in node.items():
                if key == "$ref" and isinstance(value, str):
                    target, _, fragment = value.partition("#")
                    owner = component_of[target] if target else name
                    value = "#/components/schemas/" + owner + fragment
                out[key] = rewrite(value)
            return out
        if isinstance(node, list):
            return [rewrite(v) for v in node]
        return node

    return rewrite(schema)


def check_schema_files(schemas, openapi_source, failures):
    for name, schema in schemas.files.items():
        try:
            Draft202012Validator.check_schema(schema)
            ok = True
        except jsonschema.exceptions.SchemaError as e:
            ok = False
            failures.check(False, f"{name} is not a valid 2020-12 schema: "
                                  f"{e.message}")
        if ok:
            failures.check(True, name)
        failures.check(
            schema.get("$schema") ==
            "https://json-schema.org/draft/2020-12/schema",
            f"{name}: $schema must be draft 2020-12")
        failures.check("title" in schema and "description" in schema,
                       f"{name}: needs a title and a description")
    named = {}
    for component, entry in openapi_source["components"]["schemas"].items():
        target = entry.get("$ref", "")
        failures.check(target in schemas.files,
                       f"openapi.json: components/schemas/{component} refers "
                       f"to {target!r}, which is not in schemas/")
        named[target] = component
    for name in schemas.files:
        failures.check(name in named,
                       f"schemas/{name} is not named in openapi.json's "
                       "components/schemas")
    # Cross-file references name existing files and fragments.
    for name, schema in schemas.files.items():
        for ref in all_refs(schema):
            target, _, fragment = ref.partition("#")
            doc = schemas.files.get(target) if target else schema
            failures.check(doc is not None,
                           f"{name}: $ref {ref!r} names no schema file")
            if doc is not None:
                failures.check(resolve_pointer(doc, fragment) is not None,
                               f"{name}: $ref {ref!r} does not resolve")
    return named


def all_refs(node):
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "$ref" and isinstance(value, str):
                yield value
            else:
                yield from all_refs(value)
    elif isinstance(node, list):
        for value in node:
            yield from all_refs(value)


def resolve_pointer(document, pointer):
    node = document
    if pointer in ("", "/"):
        return node
    for token in pointer.lstrip("/").split("/"):
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(node, dict) and token in node:
            node = node[token]
        elif isinstance(node, list) and token.isdigit() and \
                int(token) < len(node):
            node = node[int(token)]
        else:
            return None
    return node


# --- the server ---------------------------------------------------------------


class Server:
    """A selpd on 127.0.0.1 with port 0; the port is read from its log."""

    def __init__(self, selpd, extra_args):
        self.process = subprocess.Popen(
            [selpd, "--host", "127.0.0.1", "--port", "0", "--log-level",
             "info"] + extra_args,
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True, errors="replace")
        self.lines = queue.Queue()
        self.log = []
        threading.Thread(target=self._drain, daemon=True).start()
        try:
            self.port = self._wait_for_port()
        except BaseException:
            self.stop()
            raise

    def _drain(self):
        for line in self.process.stderr:
            self.log.append(line)
            self.lines.put(line)
        self.lines.put(None)

    def _wait_for_port(self):
        give_up = time.monotonic() + START_TIMEOUT_S
        pattern = re.compile(r"listening on http://127\.0\.0\.1:(\d+)")
        while time.monotonic() < give_up:
            try:
                line = self.lines.get(timeout=0.5)
            except queue.Empty:
                continue
            if line is None:
                break
            match = pattern.search(line)
            if match:
                return int(match.group(1))
        raise RuntimeError("selpd did not report its port; log:\n" +
                           "".join(self.log))

    def request(self, method, path, body=None, headers=None, raw=None):
        """One exchange on a new connection; returns (status, headers with
        lower-case names, body bytes)."""
        connection = http.client.HTTPConnection("127.0.0.1", self.port,
                                                timeout=HTTP_TIMEOUT_S)
        try:
            if raw is not None:  # bytes sent as they are
                connection.connect()
                connection.sock.sendall(raw)
                response = http.client.HTTPResponse(connection.sock,
                                                    method=method)
                response.begin()
            else:
                all_headers = {"Connection": "close"}
                if body is not None:
                    if not isinstance(body, (bytes, str)):
                        body = json.dumps(body)
                    if isinstance(body, str):
                        body = body.encode("utf-8")
                    all_headers["Content-Type"] = "application/json"
                all_headers.update(headers or {})
                connection.request(method, path, body=body,
                                   headers=all_headers)
                response = connection.getresponse()
            data = response.read()
            return (response.status,
                    {k.lower(): v for k, v in response.getheaders()}, data)
        finally:
            connection.close()

    def stop(self):
        """SIGTERM, then SIGKILL; returns the exit code."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=STOP_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=STOP_TIMEOUT_S)
        return self.process.returncode


# --- the catalogue -----------------------------------------------------------


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def catalogue(examples):
    """(name, path, body, status, reason, schema_ok): schema_ok says what the
    request schema must say about the body (None: not decidable, e.g. not
    JSON). reason is None for 2xx."""
    drone = examples["plan_drone.json"]
    env = drone["env"]
    tabletop = examples["plan_tabletop.json"]["env"]
    cases = []

    def good(name, path, body):
        cases.append((name, path, body, 200, None, True))

    def bad(name, path, body, status, reason, schema_ok):
        cases.append((name, path, body, status, reason, schema_ok))

    # Good requests.
    for file_name, body in sorted(examples.items()):
        good("example " + file_name, "/" + file_name.split("_")[0].split(
            ".")[0], body)
    for planner in ["selp", "unconstrained", "reprompt", "bfs", "optimal"]:
        good("plan with " + planner, "/plan", dict(drone, planner=planner))
    good("plan resample, temperature, backend", "/plan",
         dict(drone, mask_mode="resample", temperature=1.5, seed=3,
              backend="embedded_untrained"))
    good("plan max_steps 1", "/plan", dict(drone, max_steps=1))
    good("plan without main_formula", "/plan",
         {"env": env, "formula": "F lab & F kitchen"})
    good("plan from language", "/plan",
         {"env": env, "task": "visit the lab and the kitchen",
          "constraints": ["never enter the office",
                          "do not go to the kitchen before the lab"]})
    good("plan from constraints only", "/plan",
         {"env": env, "constraints": ["go to the lab"]})
    good("plan cosafe", "/plan",
         {"env": env, "formula": "F lab & (!kitchen U lab)",
          "semantics": "cosafe"})
    good("equivalent infinite traces, not equivalent", "/equivalent",
         {"a": "G F a", "b": "F G a", "semantics": "ltl"})
    good("equivalent infinite traces, equivalent", "/equivalent",
         {"a": "X a", "b": "N a", "semantics": "ltl"})
    good("equivalent finite traces, not equivalent", "/equivalent",
         {"a": "X a", "b": "N a"})
    good("vote infinite traces", "/vote",
         {"candidates": ["G F a", "G F a & F a", "F G a", "("],
          "semantics": "ltl"})
    good("translate infinite traces", "/translate",
         {"text": "go to a", "props": ["a"], "semantics": "ltl"})
    good("plan tabletop selp", "/plan",
         {"env": tabletop, "formula": "F red_block & F green_block"})
    good("check accepted", "/check",
         {"formula": "F lab & G !office", "plan": ["kitchen", "lab"],
          "env": env})
    good("check constraint violation", "/check",
         {"formula": "F lab & G !office", "plan": ["office", "lab"],
          "env": env})
    good("check domain rule", "/check",
         {"formula": "F lab", "plan": ["lab", "lab"], "env": env})
    good("check combination", "/check",
         {"formula": "(F a | F b) & G !a & G !b", "plan": ["c"],
          "props": ["a", "b", "c"]})
    good("check completion", "/check",
         {"formula": "F a & F b", "plan": ["a"], "props": ["a", "b"]})
    good("check empty plan", "/check",
         {"formula": "F a", "plan": [], "props": ["a"]})
    good("check without env or props", "/check",
         {"formula": "F a & X b", "plan": ["a", "b"]})
    good("simulate physical failure", "/simulate",
         {"env": env, "plan": ["lab", "storage"], "max_sim_time_s": 0.05})
    good("simulate tabletop trajectory", "/simulate",
         {"env": tabletop, "plan": ["red_block", "green_block", "DONE"],
          "trajectory": True})
    good("simulate drone svg", "/simulate",
         {"env": env, "plan": ["kitchen"], "render": "svg"})
    good("equivalent", "/equivalent",
         {"a": "F a & F b", "b": "F b & F a", "semantics": "ltlf"})
    good("not equivalent", "/equivalent", {"a": "F a", "b": "G a"})
    for fmt in ["json", "hoa", "dot", "svg"]:
        good("automaton " + fmt, "/automaton",
             {"formula": "F a & G !b", "format": fmt})
    good("automaton onehot with props", "/automaton",
         {"formula": "a U b", "props": ["a", "b", "c"],
          "alphabet": "onehot"})
    good("automaton stats", "/automaton",
         {"formula": "F a & G !b", "format": "stats",
          "alphabet": "onehot", "props": ["a", "b", "c"]})
    for fmt in ["json", "hoa", "dot", "stats"]:
        good("automaton ltl " + fmt, "/automaton",
             {"formula": "G F a & F b", "format": fmt, "semantics": "ltl"})
    good("automaton ltl with props", "/automaton",
         {"formula": "G F a", "props": ["a", "b"], "semantics": "ltl"})
    good("automaton true", "/automaton", {"formula": "true"})
    good("automaton false", "/automaton", {"formula": "false"})
    good("translate", "/translate",
         {"text": "go to a, then b, and never c", "props": ["a", "b", "c"]})
    good("translate with env", "/translate",
         {"text": "visit the lab", "env": env, "seed": 2})
    bad("translate nonsense", "/translate",
        {"text": "the weather is lovely", "props": ["a"]}, 400,
        "translate.no_translation", True)
    bad("translate without vocabulary", "/translate", {"text": "go to a"},
        400, "request.invalid_field", False)
    good("translate with named props", "/translate",
         {"text": "visit the Ruth K. Marlow Theater, then city hall",
          "props": [{"id": "marlow_theatre", "names": ["Marlow Theatre"]},
                    "city_hall"]})
    bad("translate ambiguous landmark", "/translate",
        {"text": "go to the theatre",
         "props": ["marlow_theatre", "globe_theatre"]}, 400,
        "translate.ambiguous_landmark", True)
    bad("translate unmatched landmark", "/translate",
        {"text": "go to Zorblax Tower", "props": ["city_hall"]}, 400,
        "translate.unmatched_landmark", True)
    bad("translate prop with unknown member", "/translate",
        {"text": "go to a", "props": [{"id": "a", "nick": "b"}]}, 400,
        "request.invalid_field", False)
    good("vote", "/vote", {"candidates": ["F a & F b", "F b & F a", "F a"],
                           "semantics": "ltlf"})
    good("vote with errors", "/vote", {"candidates": ["F a", "G (", ")"]})

    # Bad requests the schemas reject too.
    bad("plan not an object", "/plan", [1, 2], 400, "request.invalid_field",
        False)
    bad("plan empty object", "/plan", {}, 400, "request.invalid_field", False)
    bad("plan unknown field", "/plan", dict(drone, colour=1), 400,
        "request.invalid_field", False)
    bad("plan formula wrong type", "/plan", {"env": env, "formula": 7}, 400,
        "request.invalid_field", False)
    bad("plan negative max_steps", "/plan", dict(drone, max_steps=-1), 400,
        "request.invalid_field", False)
    bad("plan max_steps over the limit", "/plan", dict(drone, max_steps=1001),
        400, "request.invalid_field", False)
    bad("plan temperature out of range", "/plan",
        dict(drone, temperature=101), 400, "request.invalid_field", False)
    bad("plan seed negative", "/plan", dict(drone, seed=-1), 400,
        "request.invalid_field", False)
    bad("plan bad mask_mode", "/plan", dict(drone, mask_mode="blur"), 400,
        "request.invalid_field", False)
    bad("plan unknown planner", "/plan", dict(drone, planner="magic"), 400,
        "planning.unknown_planner", False)
    bad("plan no formula", "/plan", {"env": env}, 400,
        "request.invalid_field", False)
    bad("plan no rooms", "/plan",
        {"env": {"domain": "drone", "rooms": []}, "formula": "F a"}, 400,
        "env.invalid", False)
    bad("plan bad room id", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "Lab", "position": [0, 0, 1]}]}, "formula": "F a"}, 400,
        "env.invalid", False)
    bad("plan position not a number", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "a", "floor": 1, "position": [0, "x", 1]}]},
         "formula": "F a"}, 400, "env.invalid", False)
    bad("plan position far away", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "a", "position": [0, 2e6, 1]}]}, "formula": "F a"}, 400,
        "env.invalid", False)
    bad("plan room size zero", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "a", "position": [0, 0, 1], "size": [0, 1, 1]}]},
         "formula": "F a"}, 400, "env.invalid", False)
    bad("plan unknown domain", "/plan",
        {"env": {"domain": "submarine"}, "formula": "F a"}, 400,
        "env.invalid", False)
    bad("plan room unknown field", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "a", "position": [0, 0, 1], "colour": "red"}]},
         "formula": "F a"}, 400, "env.invalid", False)
    bad("plan tabletop without boxes", "/plan",
        {"env": {"domain": "tabletop", "blocks": tabletop["blocks"]},
         "formula": "F red_block"}, 400, "env.invalid", False)
    bad("plan arm with 6 joints", "/plan",
        {"env": dict(tabletop, arm={"joints": [0, 0, 0, 0, 0, 0]}),
         "formula": "F red_block"}, 400, "env.invalid", False)
    bad("plan env_data for a tabletop", "/plan",
        {"env": {"domain": "tabletop", "env_data": {"f": {"a": None}}},
         "formula": "F a"}, 400, "env.invalid", False)
    bad("plan env_data empty", "/plan",
        {"env": {"env_data": {}}, "formula": "F a"}, 400, "env.invalid",
        False)
    bad("check without plan", "/check", {"formula": "F a", "props": ["a"]},
        400, "request.invalid_field", False)
    bad("check env and props", "/check",
        {"formula": "F lab", "plan": ["lab"], "env": env, "props": ["lab"]},
        400, "request.invalid_field", False)
    bad("check plan of numbers", "/check",
        {"formula": "F a", "plan": [1], "props": ["a"]}, 400,
        "request.invalid_field", False)
    bad("simulate empty plan", "/simulate", {"env": env, "plan": []}, 400,
        "sim.empty_plan", False)
    bad("simulate bad render", "/simulate",
        {"env": env, "plan": ["lab"], "render": "png"}, 400,
        "request.invalid_field", False)
    bad("simulate budget too long", "/simulate",
        {"env": env, "plan": ["lab"], "max_sim_time_s": 601}, 400,
        "request.invalid_field", False)
    bad("simulate trajectory not a boolean", "/simulate",
        {"env": env, "plan": ["lab"], "trajectory": "yes"}, 400,
        "request.invalid_field", False)
    bad("equivalent missing b", "/equivalent", {"a": "F a"}, 400,
        "request.invalid_field", False)
    bad("equivalent bad semantics", "/equivalent",
        {"a": "F a", "b": "F a", "semantics": "ctl"}, 400,
        "voting.unknown_semantics", False)
    bad("automaton bad format", "/automaton",
        {"formula": "F a", "format": "png"}, 400, "request.invalid_field",
        False)
    bad("automaton ltl svg", "/automaton",
        {"formula": "G F a", "format": "svg", "semantics": "ltl"}, 400,
        "request.invalid_field", False)
    bad("automaton ltl onehot", "/automaton",
        {"formula": "G F a", "alphabet": "onehot", "semantics": "ltl"}, 400,
        "request.invalid_field", False)
    bad("automaton bad semantics", "/automaton",
        {"formula": "F a", "semantics": "ctl"}, 400,
        "voting.unknown_semantics", False)
    bad("automaton bad alphabet", "/automaton",
        {"formula": "F a", "alphabet": "binary"}, 400,
        "request.invalid_field", False)
    bad("vote without candidates", "/vote", {"candidates": []}, 400,
        "voting.no_candidates", False)
    bad("vote candidates not strings", "/vote", {"candidates": [1]}, 400,
        "request.invalid_field", False)

    # Bad requests that are well-formed: only the server can tell.
    bad("plan unknown backend", "/plan", dict(drone, backend="gpt-9"), 400,
        "backend.unknown", True)
    bad("plan unparsable formula", "/plan",
        {"env": env, "formula": "F (lab &"}, 400, "ltl.parse.unexpected_end",
        True)
    bad("plan unknown proposition", "/plan",
        {"env": env, "formula": "F garage"}, 400,
        "planning.unknown_proposition", True)
    bad("plan unsatisfiable", "/plan",
        {"env": env, "formula": "F lab & G !lab"}, 400,
        "planning.unsatisfiable", True)
    bad("plan duplicate room", "/plan",
        {"env": {"domain": "drone", "rooms": [
            {"id": "a", "position": [0, 0, 1]},
            {"id": "a", "position": [1, 0, 1]}]}, "formula": "F a"}, 400,
        "env.invalid", True)
    bad("plan block with unknown target", "/plan",
        {"env": dict(tabletop, blocks=[dict(tabletop["blocks"][0],
                                            target="box_z")]),
         "formula": "F red_block"}, 400, "env.invalid", True)
    bad("plan env_data without rooms", "/plan",
        {"env": {"env_data": {"f": {}}}, "formula": "F a"}, 400,
        "env.invalid", True)
    bad("plan formula nesting bomb", "/plan",
        {"env": env, "formula": "(" * 20000 + "lab" + ")" * 20000}, 400,
        "ltl.parse.too_deep", True)
    bad("plan from untranslatable language", "/plan",
        {"env": env, "task": "fly to the moon"}, 400,
        "translate.no_translation", True)
    bad("plan without a specification", "/plan",
        {"env": env, "constraints": []}, 400, "request.invalid_field", True)
    bad("check unknown action", "/check",
        {"formula": "F a", "plan": ["zz"], "props": ["a"]}, 400,
        "planning.unknown_action", True)
    bad("simulate unknown action", "/simulate",
        {"env": env, "plan": ["garage"]}, 400, "sim.unknown_action", True)
    bad("equivalent unparsable", "/equivalent", {"a": "F a", "b": "a U"},
        400, "ltl.parse.unexpected_end", True)
    bad("equivalent unknown semantics", "/equivalent",
        {"a": "F a", "b": "F a", "semantics": "ctl"}, 400,
        "voting.unknown_semantics", False)
    bad("plan cosafe with a safety constraint", "/plan",
        {"env": env, "formula": "F lab & G !office", "semantics": "cosafe"},
        400, "plan.not_cosafe", True)
    bad("automaton over budget", "/automaton",
        {"formula": "F(a & X[20] b)", "alphabet": "full"}, 400,
        "automata.budget_exceeded", True)
    bad("automaton too large to draw", "/automaton",
        {"formula": " & ".join(f"F p{i}" for i in range(8)),
         "alphabet": "onehot", "format": "svg"}, 400,
        "automaton.too_large_to_draw", True)
    bad("automaton proposition not in props", "/automaton",
        {"formula": "F a", "props": ["b"]}, 400,
        "automata.unknown_proposition", True)
    bad("vote no valid candidates", "/vote", {"candidates": ["(", "F"]},
        400, "voting.no_valid_candidates", True)

    # Not JSON at all.
    bad("malformed json", "/plan", '{"env": ', 400, "request.malformed_json",
        None)
    bad("json nesting bomb", "/plan", "[" * 200000, 400, "request.too_deep",
        None)
    bad("number beyond double", "/plan",
        '{"env": {}, "formula": "F a", "temperature": 1e999}', 400,
        "request.malformed_json", None)
    return cases


# --- checks --------------------------------------------------------------------


def check_exchange(failures, schemas, name, status, headers, data,
                   expected_status, expected_reason, response_schema):
    """Status, headers and body of one answer against the contract."""
    failures.check(status == expected_status,
                   f"{name}: status {status}, expected {expected_status}: "
                   f"{data[:300]!r}")
    request_id = headers.get("x-request-id", "")
    failures.check(re.fullmatch(r"[A-Za-z0-9._:-]{1,128}", request_id),
                   f"{name}: no valid X-Request-Id")
    content_type = headers.get("content-type", "")
    if name == "GET /metrics":
        failures.check(status == 200 and
                       content_type.startswith("text/plain") and
                       b"# TYPE" in data,
                       f"{name}: {status} {content_type!r} {data[:100]!r}")
        return data
    if name == "GET /":
        failures.check(status == 200 and
                       content_type.startswith("text/html") and
                       data.lstrip().lower().startswith(b"<!doctype html"),
                       f"{name}: {status} {content_type!r} {data[:100]!r}")
        return data
    try:
        body = json.loads(data)
    except ValueError:
        failures.check(False, f"{name}: body is not JSON: {data[:200]!r}")
        return None
    if 200 <= status < 300:
        failures.check(content_type == "application/json",
                       f"{name}: content type {content_type!r}")
        if response_schema is not None:
            errors = schemas.errors(response_schema, body)
            failures.check(not errors,
                           f"{name}: response does not match "
                           f"{response_schema}: {errors[:5]}")
        return body
    failures.check(content_type == "application/problem+json",
                   f"{name}: content type {content_type!r} for {status}")
    errors = schemas.errors("problem", body)
    failures.check(not errors, f"{name}: problem does not match "
                               f"problem.schema.json: {errors[:5]}")
    if not isinstance(body, dict):
        return body
    failures.check(body.get("status") == status,
                   f"{name}: problem status {body.get('status')} != {status}")
    failures.check(body.get("request_id") == request_id,
                   f"{name}: request_id differs from X-Request-Id")
    failures.check(body.get("instance") == "urn:selp:request:" + request_id,
                   f"{name}: instance {body.get('instance')!r}")
    reason = body.get("reason")
    if expected_reason is not None:
        failures.check(reason == expected_reason,
                       f"{name}: reason {reason!r}, expected "
                       f"{expected_reason!r}")
    problem_type = body.get("type")
    failures.check(problem_type in ("about:blank",
                                    f"urn:selp:problem:{reason}"),
                   f"{name}: type {problem_type!r} does not match reason "
                   f"{reason!r}")
    code = body.get("code")
    if problem_type != "about:blank":
        failures.check(CODE_STATUS.get(code) == status,
                       f"{name}: code {code} does not map to {status}")
    if status == 500:
        failures.check(body.get("errors") == [],
                       f"{name}: a 500 must not carry details")
    return body


def run_catalogue(failures, schemas, server, examples):
    for name, path, body, status, reason, schema_ok in catalogue(examples):
        method, request_schema, response_schema = ENDPOINTS[path]
        if schema_ok is not None:
            errors = schemas.errors(request_schema, body)
            failures.check(
                (not errors) == schema_ok,
                f"{name}: {request_schema}.schema.json "
                f"{'rejects' if errors else 'accepts'} the body "
                f"(expected it to {'accept' if schema_ok else 'reject'})"
                f"{': ' + str(errors[:3]) if errors else ''}")
        got = server.request(method, path, body)
        answer = check_exchange(failures, schemas, name, *got, status, reason,
                                response_schema)
        if status == 200 and isinstance(answer, dict):
            check_semantics(failures, name, path, body, answer)


def check_semantics(failures, name, path, body, answer):
    """A few cross-field facts that the schemas cannot state."""
    if path == "/plan":
        env = body["env"]
        if "rooms" in env:
            ids = {r["id"] for r in env["rooms"]}
        elif "blocks" in env:
            ids = {b["id"] for b in env["blocks"]}
        else:
            ids = {room for floor in env["env_data"].values()
                   for room in floor}
        failures.check(set(answer["plan"]) <= ids,
                       f"{name}: plan has actions outside the environment")
        failures.check(("translation" in answer) == ("formula" not in body),
                       f"{name}: translation presence")
    if path == "/automaton":
        fmt = body.get("format", "json")
        failures.check(answer.get("semantics") ==
                       body.get("semantics", "ltlf"),
                       f"{name}: semantics {answer.get('semantics')}")
        failures.check((fmt == "stats") == ("stats" in answer),
                       f"{name}: format {fmt} but keys {sorted(answer)}")
    if path == "/automaton" and "stats" not in answer:
        n = answer["states"]
        ltl = answer["semantics"] == "ltl"
        failures.check(0 <= answer["initial"] < n and
                       all(0 <= s < n for s in answer.get("accepting", [])) and
                       all(0 <= t["from"] < n and 0 <= t["to"] < n
                           for t in answer["transitions"]) and
                       (ltl or answer["sink"] is None or
                        0 <= answer["sink"] < n),
                       f"{name}: state numbers out of range")
        failures.check(not ltl or all(
            0 <= m < answer["acceptance_sets"]
            for t in answer["transitions"] for m in t["marks"]),
            f"{name}: marks out of range")
        fmt = body.get("format", "json")
        failures.check((fmt == "hoa") == ("hoa" in answer) and
                       (fmt == "dot") == ("dot" in answer) and
                       (fmt == "svg") == ("svg" in answer),
                       f"{name}: format {fmt} but keys {sorted(answer)}")
    if path == "/vote":
        failures.check(answer["formula"] == answer["votes"][0]["formula"],
                       f"{name}: formula is not the first vote's")
        total = sum(v["count"] for v in answer["votes"])
        failures.check(total + len(answer["syntax_errors"]) ==
                       len(body["candidates"]),
                       f"{name}: votes and errors do not add up")
    if path == "/simulate":
        failures.check(("trajectory" in answer) == bool(body.get(
            "trajectory")), f"{name}: trajectory presence")
        failures.check(("svg" in answer) == ("render" in body),
                       f"{name}: svg presence")
    if path == "/check" and answer.get("completion") == [] and \
            not answer["accepted"]:
        failures.check(False, f"{name}: not accepted, yet the shortest "
                              "completion is empty")


def run_transport(failures, schemas, server):
    """Problems of the HTTP layer."""
    cases = [
        ("GET on a POST route", "GET", "/plan", None, {}, 405,
         "http.method_not_allowed"),
        ("POST on a GET route", "POST", "/healthz", "{}", {}, 405,
         "http.method_not_allowed"),
        ("unknown path", "GET", "/planz", None, {}, 404, "http.not_found"),
        ("unknown POST path", "POST", "/planz", "{}", {}, 404,
         "http.not_found"),
        ("not JSON", "POST", "/plan", "{}", {"Content-Type": "text/plain"},
         415, "http.unsupported_media_type"),
        ("too large", "POST", "/vote", " " * ((1 << 20) + 1), {}, 413,
         "http.payload_too_large"),
    ]
    for name, method, path, body, headers, status, reason in cases:
        got = server.request(method, path, body, headers)
        check_exchange(failures, schemas, name, *got, status, reason, None)
        if status == 405:
            failures.check("allow" in got[1], f"{name}: no Allow header")
    raw_cases = [
        ("no Content-Length", b"POST /plan HTTP/1.1\r\nHost: 127.0.0.1\r\n"
         b"Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n"
         b"Connection: close\r\n\r\n2\r\n{}\r\n0\r\n\r\n", 411,
         "http.length_required"),
        ("malformed request line", b"GARBAGE\r\n\r\n", 400,
         "http.bad_request"),
    ]
    for name, raw, status, reason in raw_cases:
        got = server.request("POST", "/", raw=raw)
        check_exchange(failures, schemas, name, *got, status, reason, None)
    # A GET route also answers HEAD, without a body.
    status, headers, data = server.request("HEAD", "/openapi.json")
    failures.check(status == 200 and data == b"",
                   f"HEAD /openapi.json: {status} {data[:80]!r}")


def run_get_routes(failures, schemas, server):
    bodies = {}
    for path, (method, _, response_schema) in ENDPOINTS.items():
        if method != "GET":
            continue
        got = server.request("GET", path)
        bodies[path] = check_exchange(failures, schemas, "GET " + path, *got,
                                      200, None, response_schema)
    return bodies


def check_openapi(failures, schemas, document, openapi_source, component_of,
                  version):
    if not isinstance(document, dict):
        failures.check(False, "GET /openapi.json is not a JSON object")
        return
    failures.check(str(document.get("openapi", "")).startswith("3.1."),
                   f"openapi is {document.get('openapi')!r}, not 3.1.x")
    info = document.get("info", {})
    failures.check(isinstance(info.get("title"), str),
                   "info.title is missing")
    failures.check(info.get("version") == version,
                   f"info.version {info.get('version')!r} != /healthz "
                   f"version {version!r}")
    failures.check(document.get("jsonSchemaDialect") ==
                   "https://json-schema.org/draft/2020-12/schema",
                   "jsonSchemaDialect must be 2020-12")
    failures.check(set(document.get("paths", {})) == set(ENDPOINTS),
                   f"paths {sorted(document.get('paths', {}))} != the "
                   f"routes {sorted(ENDPOINTS)}")
    # Self-contained: every $ref is local and resolves.
    for ref in all_refs(document):
        failures.check(ref.startswith("#/") and
                       resolve_pointer(document, ref[1:]) is not None,
                       f"openapi.json: $ref {ref!r} does not resolve in the "
                       "document")
    failures.check("externalValue" not in json.dumps(document),
                   "openapi.json: externalValue left after bundling")
    # The components are the schema files, bundled.
    served = document.get("components", {}).get("schemas", {})
    for file_name, component in component_of.items():
        if file_name not in schemas.files:
            continue
        failures.check(
            served.get(component) ==
            bundled_component(schemas.files, file_name, component_of),
            f"components/schemas/{component} differs from schemas/"
            f"{file_name} (stale build?)")
    failures.check(set(served) == set(openapi_source["components"]
                                      ["schemas"]),
                   "components/schemas differ from the source's")
    operation_ids = []
    for path, item in document.get("paths", {}).items():
        for method, operation in item.items():
            method_ok = method.upper() == ENDPOINTS.get(path, ("?",))[0]
            failures.check(method_ok, f"{path}: unexpected method {method}")
            operation_ids.append(operation.get("operationId"))
            responses = operation.get("responses", {})
            failures.check("200" in responses, f"{method} {path}: no 200")
            for code, response in responses.items():
                if "$ref" in response:
                    response = resolve_pointer(document, response["$ref"][1:])
                for media, content in (response or {}).get("content",
                                                           {}).items():
                    want = "application/problem+json"
                    if code.startswith("2"):
                        want = {"/metrics": "text/plain",
                                "/": "text/html"}.get(path, "application/json")
                    failures.check(media == want,
                                   f"{method} {path} {code}: media {media}")
            request = operation.get("requestBody")
            if method == "post":
                failures.check(request is not None,
                               f"{path}: no requestBody")
            if not request:
                continue
            content = request["content"]["application/json"]
            component = content["schema"]["$ref"].rsplit("/", 1)[-1]
            validator = document_validator(document, component)
            examples = content.get("examples", {})
            failures.check(examples, f"{path}: no request examples")
            for example_name, example in examples.items():
                errors = [e.message for e in
                          validator.iter_errors(example.get("value"))]
                failures.check(not errors,
                               f"{path} example {example_name} does not "
                               f"match {component}: {errors[:3]}")
                file_errors = schemas.errors(
                    ENDPOINTS[path][1], example.get("value"))
                failures.check(not file_errors,
                               f"{path} example {example_name} does not "
                               f"match the schema file: {file_errors[:3]}")
    failures.check(len(operation_ids) == len(set(operation_ids)) and
                   None not in operation_ids,
                   f"operationIds must be unique: {operation_ids}")
    return served


def check_examples(failures, schemas, example_dir):
    examples = {}
    for path in sorted(example_dir.glob("*.json")):
        endpoint = "/" + path.stem.split("_")[0]
        if not failures.check(endpoint in ENDPOINTS and
                              ENDPOINTS[endpoint][1] is not None,
                              f"data/examples/{path.name}: name does not "
                              "start with a POST endpoint (plan_, check_, "
                              "...)"):
            continue
        body = load_json(path)
        errors = schemas.errors(ENDPOINTS[endpoint][1], body)
        failures.check(not errors, f"data/examples/{path.name} does not "
                                   f"match {ENDPOINTS[endpoint][1]}: "
                                   f"{errors[:3]}")
        examples[path.name] = body
    failures.check("plan_drone.json" in examples,
                   "data/examples/plan_drone.json is missing")
    return examples


def check_openapi_examples_source(failures, source_dir, openapi_source):
    for path, item in openapi_source["paths"].items():
        for operation in item.values():
            content = operation.get("requestBody", {}).get("content", {})
            for media in content.values():
                for name, example in media.get("examples", {}).items():
                    if "externalValue" in example:
                        target = (source_dir / "schemas" /
                                  example["externalValue"]).resolve()
                        failures.check(target.is_file(),
                                       f"openapi.json {path} example {name}: "
                                       f"{example['externalValue']} missing")


def run_deadline(failures, schemas, selpd):
    """A second server whose deadline is 1 ms: long computations get 504."""
    server = Server(selpd, ["--request-deadline-s", "0.001"])
    try:
        got = server.request("POST", "/automaton", {
            "formula": "F(a & X[14] b) & F(c & X[14] d)"})
        check_exchange(failures, schemas, "deadline", *got, 504,
                       "automata.deadline_exceeded", None)
    finally:
        code = server.stop()
        failures.check(code == 0, f"selpd (deadline) exited with {code}")


def run_api_keys(failures, schemas, selpd):
    """A server with API keys: 401 problems without the key."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        key_file = pathlib.Path(tmp) / "keys"
        key_file.write_text("# test key\ncontract-test-key\n")
        server = Server(selpd, ["--api-key-file", str(key_file)])
        try:
            vote = {"candidates": ["F a"]}
            got = server.request("POST", "/vote", vote)
            check_exchange(failures, schemas, "no API key", *got, 401,
                           "auth.unauthenticated", None)
            failures.check("www-authenticate" in got[1],
                           "no API key: no WWW-Authenticate header")
            got = server.request("GET", "/openapi.json")
            check_exchange(failures, schemas, "openapi without API key",
                           *got, 401, "auth.unauthenticated", None)
            got = server.request(
                "POST", "/vote", vote,
                {"Authorization": "Bearer contract-test-key"})
            check_exchange(failures, schemas, "with API key", *got, 200,
                           None, "vote.response")
            got = server.request("GET", "/healthz")
            check_exchange(failures, schemas, "healthz without API key",
                           *got, 200, None, "healthz.response")
            # The console's page holds no data; its API calls need the key.
            got = server.request("GET", "/")
            check_exchange(failures, schemas, "GET /", *got, 200, None, None)
        finally:
            code = server.stop()
            failures.check(code == 0, f"selpd (API keys) exited with {code}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--selpd", required=True, help="the selpd binary")
    parser.add_argument("--source-dir", required=True,
                        help="the repository root")
    args = parser.parse_args()
    source_dir = pathlib.Path(args.source_dir).resolve()
    failures = Failures()

    schemas = SchemaSet(source_dir / "schemas")
    failures.check(len(schemas.files) >= 17, "schemas/*.schema.json missing")
    openapi_source = load_json(source_dir / "schemas" / "openapi.json")
    component_of = check_schema_files(schemas, openapi_source, failures)
    check_openapi_examples_source(failures, source_dir, openapi_source)
    examples = check_examples(failures, schemas, source_dir / "data" /
                              "examples")

    server = Server(args.selpd, ["--max-automaton-states", "5000",
                                 "--max-body-bytes", str(1 << 20),
                                 "--http-threads", "2"])
    try:
        gets = run_get_routes(failures, schemas, server)
        version = (gets.get("/healthz") or {}).get("version")
        check_openapi(failures, schemas, gets.get("/openapi.json"),
                      openapi_source, component_of, version)
        run_catalogue(failures, schemas, server, examples)
        run_transport(failures, schemas, server)
        status, _, _ = server.request("GET", "/healthz")
        failures.check(status == 200, "selpd is no longer healthy")
    finally:
        code = server.stop()
    failures.check(code == 0, f"selpd exited with {code}; log tail:\n" +
                   "".join(server.log[-20:]))
    run_deadline(failures, schemas, args.selpd)
    run_api_keys(failures, schemas, args.selpd)

    try:
        from importlib.metadata import version as package_version
        validator_version = package_version("jsonschema")
    except Exception:  # noqa: BLE001 - only for the summary line
        validator_version = "?"
    print(f"contract_test.py: {failures.checks} checks, "
          f"{len(failures.messages)} failed (jsonschema {validator_version})")
    return 1 if failures.messages else 0


if __name__ == "__main__":
    sys.exit(main())
