"""Typed request and response bodies of the selpd API (schemas/*.json).

Every body is a dataclass. ``to_json()`` gives the wire form (fields left
at ``None`` are omitted, so the server applies its defaults) and
``from_json()`` reads an answer. Fields the server adds in later versions
are kept in ``extra`` rather than dropped or rejected. Environments
(``env``) stay plain dicts: they are written by hand or loaded from a file,
in one of three shapes (drone rooms, tabletop blocks, ``env_data``).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass, field
from typing import Any, Optional

Environment = dict[str, Any]

__all__ = [
    "Environment", "Body", "PlanRequest", "Verdict", "AutomatonSize",
    "DecodeStep", "Decoding", "Grounding", "Translated", "PlanTranslation",
    "PlanTiming", "PlanResponse", "CheckRequest", "Violation", "CheckResponse",
    "SimulateRequest", "Leg", "SimulateResponse", "EquivalentRequest",
    "EquivalentResponse", "AutomatonRequest", "Transition",
    "AutomatonResponse", "VoteRequest", "VoteGroup", "CandidateError",
    "VoteResponse", "Landmark", "TranslateRequest", "Lifted", "Scored",
    "TranslateResponse", "Backend", "BackendsResponse", "HealthResponse",
    "ReadyResponse", "ProblemDetail"
]

# Python names that differ from the wire names.
_RENAMED = {"from_": "from"}


class Body:
    """Conversion between a dataclass and its JSON object."""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            if f.name == "extra":
                continue
            value = getattr(self, f.name)
            if value is not None:
                out[_RENAMED.get(f.name, f.name)] = _dump(value)
        out.update(getattr(self, "extra", {}) or {})
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any]):
        if not isinstance(data, dict):
            raise TypeError(f"{cls.__name__}: expected a JSON object, got "
                            f"{type(data).__name__}")
        hints = typing.get_type_hints(cls)
        known = {}
        extra = dict(data)
        for f in dataclasses.fields(cls):
            if f.name == "extra":
                continue
            wire = _RENAMED.get(f.name, f.name)
            if wire in extra:
                known[f.name] = _load(hints[f.name], extra.pop(wire))
        if "extra" in {f.name for f in dataclasses.fields(cls)}:
            known["extra"] = extra
        return cls(**known)


def _dump(value: Any) -> Any:
    if isinstance(value, Body):
        return value.to_json()
    if isinstance(value, list):
        return [_dump(v) for v in value]
    if isinstance(value, dict):
        return {k: _dump(v) for k, v in value.items()}
    return value


def _load(hint: Any, value: Any) -> Any:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        return None if value is None else _load(args[0], value)
    if origin is list and isinstance(value, list):
        (item,) = typing.get_args(hint)
        return [_load(item, v) for v in value]
    if isinstance(hint, type) and issubclass(hint, Body):
        return hint.from_json(value)
    return value


def _body(cls):
    """A dataclass with keyword-only fields (required ones have no default)."""
    return dataclass(kw_only=True)(cls)


# ----------------------------------------------------------------- /plan

@_body
class PlanRequest(Body):
    env: Environment
    formula: Optional[str] = None
    main_formula: Optional[str] = None
    task: Optional[str] = None
    constraints: Optional[list[str]] = None
    semantics: Optional[str] = None  # "ltlf" | "cosafe"
    planner: Optional[str] = None  # selp, unconstrained, reprompt, bfs, optimal
    backend: Optional[str] = None
    translation_backend: Optional[str] = None
    seed: Optional[int] = None
    temperature: Optional[float] = None
    max_steps: Optional[int] = None
    mask_mode: Optional[str] = None  # "mask" | "resample"
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Verdict(Body):
    safe: bool
    complete: bool
    reason: str
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class AutomatonSize(Body):
    states: int
    transitions: int
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class DecodeStep(Body):
    step: int
    action: str
    candidates: int
    masked: list[str]
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Decoding(Body):
    steps: int
    masked: int
    model_calls: int
    stop_reason: str
    trace: Optional[list[DecodeStep]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Grounding(Body):
    """A landmark mention, the proposition it was grounded to, how well."""

    text: str
    prop: str
    score: float
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Translated(Body):
    text: str
    formula: str
    confidence: float
    groundings: Optional[list[Grounding]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class PlanTranslation(Body):
    constraints: list[Translated]
    task: Optional[Translated] = None
    backend: Optional[str] = None
    model_calls: Optional[int] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class PlanTiming(Body):
    automaton: float
    planning: float
    total: float
    translation: Optional[float] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class PlanResponse(Body):
    plan: list[str]
    formula: str
    main_formula: str
    planner: str
    semantics: str
    backend: str
    verdict: Verdict
    automaton: AutomatonSize
    decoding: Decoding
    estimated_execution_steps: float
    seed: int
    temperature: float
    timing_ms: PlanTiming
    translation: Optional[PlanTranslation] = None
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- /check

@_body
class CheckRequest(Body):
    formula: str
    plan: list[str]
    env: Optional[Environment] = None
    props: Optional[list[str]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Violation(Body):
    step: int
    action: str
    reason: str  # constraint, combination, domain, domain_rule
    conjunct: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class CheckResponse(Body):
    accepted: bool
    violation: Optional[Violation] = None
    completion: Optional[list[str]] = None
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- /simulate

@_body
class SimulateRequest(Body):
    env: Environment
    plan: list[str]
    render: Optional[str] = None  # "svg"
    trajectory: Optional[bool] = None
    max_sim_time_s: Optional[float] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Leg(Body):
    to: str
    steps: int
    phases: Optional[list[int]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class SimulateResponse(Body):
    success: bool
    execution_steps: int
    control_hz: int
    physics_hz: int
    sim_time_s: float
    legs: list[Leg]
    failure_reason: Optional[str] = None
    failure_detail: Optional[str] = None
    failed_step: Optional[int] = None
    trajectory: Optional[list[dict[str, Any]]] = None
    svg: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def execution_time_s(self) -> float:
        """The execution time (ET): control steps at the control rate."""
        return self.execution_steps / self.control_hz


# ----------------------------------------------------------------- /equivalent

@_body
class EquivalentRequest(Body):
    a: str
    b: str
    semantics: Optional[str] = None  # "ltlf" | "ltl"
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class EquivalentResponse(Body):
    equivalent: bool
    # null, a trace [[props...]...] (ltlf) or {prefix, cycle} (ltl)
    witness: Any
    semantics: str
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- /automaton

@_body
class AutomatonRequest(Body):
    formula: str
    props: Optional[list[str]] = None
    alphabet: Optional[str] = None  # "full" | "onehot"
    format: Optional[str] = None  # json, hoa, dot, svg
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Transition(Body):
    from_: int
    to: int
    label: str
    letters: list[list[str]]
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class AutomatonResponse(Body):
    formula: str
    states: int
    initial: int
    props: list[str]
    alphabet: str
    accepting: list[int]
    sink: Optional[int]
    transitions: list[Transition]
    hoa: Optional[str] = None
    dot: Optional[str] = None
    svg: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- /vote

@_body
class VoteRequest(Body):
    candidates: list[str]
    semantics: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class VoteGroup(Body):
    formula: str
    count: int
    members: list[str]
    indices: Optional[list[int]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class CandidateError(Body):
    index: int
    candidate: str
    reason: str
    detail: str
    position: Optional[int] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class VoteResponse(Body):
    formula: str
    votes: list[VoteGroup]
    confidence: float
    syntax_errors: list[CandidateError]
    semantics: str
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- /translate

@_body
class Landmark(Body):
    """A proposition with the names people use for it (TranslateRequest)."""

    id: str
    names: Optional[list[str]] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class TranslateRequest(Body):
    text: str
    env: Optional[Environment] = None
    props: Optional[list[str | Landmark]] = None
    backend: Optional[str] = None
    samples: Optional[int] = None
    paraphrases: Optional[int] = None
    semantics: Optional[str] = None
    seed: Optional[int] = None
    temperature: Optional[float] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Lifted(Body):
    text: str
    formula: str
    mapping: dict[str, str]
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class Scored(Body):
    formula: str
    score: float
    pattern: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class TranslateResponse(Body):
    formula: str
    lifted: Lifted
    groundings: list[Grounding]
    votes: list[VoteGroup]
    confidence: float
    candidates: list[str]
    syntax_errors: list[CandidateError]
    semantics: str
    timing_ms: float
    backend: Optional[str] = None
    paraphrases: Optional[list[str]] = None
    explanation: Optional[str] = None
    model_calls: Optional[int] = None
    nbest: Optional[list[Scored]] = None
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- GET routes

@_body
class Backend(Body):
    name: str
    kind: str
    score: bool
    choose: bool
    sample: bool
    api: Optional[str] = None
    score_method: Optional[str] = None
    choice_method: Optional[str] = None
    reproducible: Optional[str] = None
    logprobs: Optional[str] = None
    probe: Optional[str] = None
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class BackendsResponse(Body):
    backends: list[Backend]
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class HealthResponse(Body):
    status: str
    version: str
    extra: dict[str, Any] = field(default_factory=dict)


@_body
class ReadyResponse(Body):
    ready: bool
    extra: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------- problems

@_body
class ProblemDetail(Body):
    """One entry of a problem's ``errors``: where in the request, and what."""

    pointer: str
    detail: str
    position: Optional[int] = None
    span: Optional[dict[str, int]] = None
    extra: dict[str, Any] = field(default_factory=dict)
