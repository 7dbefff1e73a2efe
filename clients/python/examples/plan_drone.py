#!/usr/bin/env python3
"""Plans a drone mission from language with selpd and prints the plan, its
verdict and its execution time (ET) in the simulator.

    python3 examples/plan_drone.py [--server URL] [--api-key KEY]
"""

import argparse
import sys

from selp_client import (Client, PlanRequest, ProblemError, SimulateRequest,
                         TransportError)

# Six rooms on two floors (data/examples/plan_drone_language.json).
ENV = {
    "domain": "drone",
    "start": [0.0, 0.0, 0.5],
    "rooms": [
        {"id": "lobby", "floor": 1, "position": [1.0, 1.0, 0.5]},
        {"id": "kitchen", "floor": 1, "position": [4.0, 1.0, 0.5]},
        {"id": "office", "floor": 1, "position": [4.0, 4.0, 0.5]},
        {"id": "lab", "floor": 2, "position": [1.0, 4.0, 3.5]},
        {"id": "storage", "floor": 2, "position": [4.0, 4.0, 3.5]},
        {"id": "library", "floor": 2, "position": [1.0, 1.0, 3.5]},
    ],
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="http://127.0.0.1:8080")
    parser.add_argument("--api-key", default=None)
    parser.add_argument("--task",
                        default="visit the lab, the storage and the kitchen")
    parser.add_argument("--constraint", action="append",
                        help="repeatable; default: two example constraints")
    args = parser.parse_args()
    constraints = args.constraint or [
        "do not go to the storage before the lab", "never enter the office"]

    client = Client(args.server, api_key=args.api_key, timeout=60)
    try:
        plan = client.plan(PlanRequest(env=ENV, task=args.task,
                                       constraints=constraints, seed=7))
        sim = client.simulate(SimulateRequest(env=ENV, plan=plan.plan))
    except ProblemError as e:
        print(f"selpd refused: {e.title} ({e.reason}): {e.detail}",
              file=sys.stderr)
        for where in e.errors:
            print(f"  at {where.pointer}: {where.detail}", file=sys.stderr)
        return 1
    except TransportError as e:
        print(f"cannot reach selpd: {e}", file=sys.stderr)
        return 1

    print(f"formula: {plan.formula}")
    print(f"plan:    {' -> '.join(plan.plan)}")
    print(f"verdict: {'safe' if plan.verdict.safe else 'UNSAFE'}, "
          f"{'complete' if plan.verdict.complete else 'incomplete'}")
    if sim.success:
        print(f"ET:      {sim.execution_time_s:.2f} s "
              f"({sim.execution_steps} control steps at {sim.control_hz} Hz)")
    else:
        print(f"simulation failed: {sim.failure_reason}: {sim.failure_detail}")
    return 0 if sim.success else 1


if __name__ == "__main__":
    sys.exit(main())
