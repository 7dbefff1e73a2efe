"""A Python client of selpd, the selp planning service (standard library only).

    from selp_client import Client, PlanRequest
    client = Client("http://127.0.0.1:8080")
    answer = client.plan(PlanRequest(env=env, task="visit the lab"))
"""

from .client import Client, ProblemError, TransportError
from .models import *  # noqa: F401,F403 (the request and response types)
from .models import __all__ as _models

__all__ = ["Client", "ProblemError", "TransportError", *_models]
__version__ = "0.1.0"
