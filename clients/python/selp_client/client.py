"""The selpd HTTP client: one method per endpoint, standard library only."""

from __future__ import annotations

import email.utils
import json
import socket
import time
import urllib.error
import urllib.parse
import urllib.request
from typing import Any, Callable, Optional

from . import models as m

__all__ = ["Client", "ProblemError", "TransportError"]


class ProblemError(Exception):
    """A non-2xx answer (RFC 9457 problem+json, or a bare HTTP error).

    ``reason`` is the stable machine token to branch on (for example
    ``ltl.parse.unexpected_end``); ``detail`` is written for people;
    ``errors`` says where in the request, as JSON Pointers.
    """

    def __init__(self, status: int, body: dict[str, Any],
                 retry_after: Optional[float] = None):
        self.status = status
        self.body = body
        self.type: str = body.get("type", "about:blank")
        self.title: str = body.get("title", "")
        self.detail: str = body.get("detail", "")
        self.code: Optional[str] = body.get("code")
        self.reason: Optional[str] = body.get("reason")
        self.request_id: Optional[str] = body.get("request_id")
        self.errors: list[m.ProblemDetail] = [
            m.ProblemDetail.from_json(e) for e in body.get("errors") or []
            if isinstance(e, dict)]
        self.retry_after = retry_after
        super().__init__(f"{status} {self.reason or self.title}: {self.detail}")


class TransportError(OSError):
    """The server could not be reached, or did not answer in time."""


def _retry_after(value: Optional[str]) -> Optional[float]:
    """Retry-After as seconds: delta-seconds or an HTTP date."""
    if not value:
        return None
    value = value.strip()
    if value.isdigit():
        return float(value)
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    return max(0.0, when.timestamp() - time.time())


class Client:
    """A client of one selpd.

    >>> client = Client("http://127.0.0.1:8080", api_key=None, timeout=120)
    >>> answer = client.plan(m.PlanRequest(env=env, formula="F lab"))

    ``timeout`` bounds each attempt (connect and each read) in seconds.
    A 429 or 503 answer is retried up to ``retries`` times after the
    server's ``Retry-After`` (capped at ``max_retry_wait`` seconds; 1 s when
    absent); the last one is raised. Requests with bodies are idempotent in
    selpd (plans are seeded), so retrying them is safe. Thread safety: a
    Client holds no connection, so one may be shared between threads.
    """

    def __init__(self, base_url: str = "http://127.0.0.1:8080", *,
                 api_key: Optional[str] = None, timeout: float = 120.0,
                 retries: int = 3, max_retry_wait: float = 30.0,
                 sleep: Callable[[float], None] = time.sleep):
        if not base_url.startswith(("http://", "https://")):
            raise ValueError(f"base_url must be http:// or https://, got "
                             f"{base_url!r}")
        self.base_url = base_url.rstrip("/")
        self.api_key = api_key
        self.timeout = timeout
        self.retries = retries
        self.max_retry_wait = max_retry_wait
        self._sleep = sleep

    # ------------------------------------------------------------ endpoints

    def plan(self, request: m.PlanRequest) -> m.PlanResponse:
        return m.PlanResponse.from_json(self.post("/plan", request.to_json()))

    def check(self, request: m.CheckRequest) -> m.CheckResponse:
        return m.CheckResponse.from_json(self.post("/check",
                                                   request.to_json()))

    def simulate(self, request: m.SimulateRequest) -> m.SimulateResponse:
        return m.SimulateResponse.from_json(
            self.post("/simulate", request.to_json()))

    def equivalent(self, request: m.EquivalentRequest
                   ) -> m.EquivalentResponse:
        return m.EquivalentResponse.from_json(
            self.post("/equivalent", request.to_json()))

    def automaton(self, request: m.AutomatonRequest) -> m.AutomatonResponse:
        return m.AutomatonResponse.from_json(
            self.post("/automaton", request.to_json()))

    def vote(self, request: m.VoteRequest) -> m.VoteResponse:
        return m.VoteResponse.from_json(self.post("/vote", request.to_json()))

    def translate(self, request: m.TranslateRequest) -> m.TranslateResponse:
        return m.TranslateResponse.from_json(
            self.post("/translate", request.to_json()))

    def backends(self) -> m.BackendsResponse:
        return m.BackendsResponse.from_json(self.get("/backends"))

    def healthz(self) -> m.HealthResponse:
        return m.HealthResponse.from_json(self.get("/healthz"))

    def readyz(self) -> m.ReadyResponse:
        return m.ReadyResponse.from_json(self.get("/readyz"))

    def openapi(self) -> dict[str, Any]:
        """The server's OpenAPI document."""
        return self.get("/openapi.json")

    def metrics(self) -> str:
        """The Prometheus exposition text of GET /metrics."""
        return self._request("GET", "/metrics", None).decode("utf-8")

    # ------------------------------------------------------------ generic

    def post(self, path: str, body: Any) -> Any:
        """POST a JSON body; the JSON answer."""
        return json.loads(self._request("POST", path, body))

    def get(self, path: str) -> Any:
        return json.loads(self._request("GET", path, None))

    def _request(self, method: str, path: str, body: Any) -> bytes:
        data = None if body is None else json.dumps(body).encode("utf-8")
        headers = {"Accept": "application/json"}
        if data is not None:
            headers["Content-Type"] = "application/json"
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        url = self.base_url + path
        attempt = 0
        while True:
            request = urllib.request.Request(url, data=data, headers=headers,
                                             method=method)
            try:
                with urllib.request.urlopen(request,
                                            timeout=self.timeout) as answer:
                    return answer.read()
            except urllib.error.HTTPError as e:
                problem = _problem(e)
            except (urllib.error.URLError, socket.timeout,
                    ConnectionError) as e:
                reason = getattr(e, "reason", e)
                raise TransportError(f"{method} {url}: {reason}") from e
            if problem.status not in (429, 503) or attempt >= self.retries:
                raise problem
            attempt += 1
            wait = problem.retry_after if problem.retry_after is not None \
                else 1.0
            self._sleep(min(wait, self.max_retry_wait))


def _problem(error: urllib.error.HTTPError) -> ProblemError:
    raw = error.read()
    try:
        body = json.loads(raw)
        if not isinstance(body, dict):
            raise ValueError
    except ValueError:
        # Not problem+json (e.g. a proxy's page): keep what can be said.
        body = {"title": error.reason or f"HTTP {error.code}",
                "status": error.code,
                "detail": raw[:300].decode("utf-8", "replace")}
    return ProblemError(error.code, body,
                        _retry_after(error.headers.get("Retry-After")))
