#!/usr/bin/env python3
"""Compares two evaluation reports (report.json) on every deterministic
field: timings (pt, ms, *_ms) and what describes sharding are left out.
Exits 1 and names the differing keys when they differ.

Usage: compare_reports.py EXPECTED ACTUAL [TASKS]
  TASKS: the number of task rows both must have
"""
import json
import sys


def deterministic(node):
    skip = {"pt", "ms", "shard", "merged_shards", "complete_merge"}
    if isinstance(node, dict):
        return {k: deterministic(v) for k, v in node.items()
                if k not in skip and not k.endswith("_ms")}
    if isinstance(node, list):
        return [deterministic(v) for v in node]
    return node


def main():
    expected, actual = (deterministic(json.load(open(p))) for p in sys.argv[1:3])
    if len(sys.argv) > 3 and len(expected["tasks"]) != int(sys.argv[3]):
        sys.exit(f"compare_reports: {len(expected['tasks'])} task rows, expected {sys.argv[3]}")
    if expected != actual:
        for key in sorted(set(expected) | set(actual)):
            if expected.get(key) != actual.get(key):
                print(f"compare_reports: '{key}' differs:\n"
                      f" expected {json.dumps(expected.get(key))[:2000]}\n"
                      f" actual   {json.dumps(actual.get(key))[:2000]}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
