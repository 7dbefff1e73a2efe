#!/usr/bin/env python3
"""Automaton pictures: `selp ltl dfa --format svg` against `--format json`.

The SVG must parse as XML and hold one node per state (plus the initial
arrow's point), one edge per (source, destination) pair of the JSON
transitions (plus the initial arrow), accepting states as double circles,
the sink dashed, and one-hot labels naming the actions. Too large an
automaton is refused with automaton.too_large_to_draw and the limit.
"""

import argparse
import json
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
SELP = None


def selp(*args, check=True):
    return subprocess.run([SELP, "ltl", "dfa", *args], capture_output=True,
                          text=True, timeout=60, check=check)


def title(group):
    return group.find(f"{SVG}title").text


class AutomatonSvgTest(unittest.TestCase):
    def draw(self, formula, *args):
        answer = json.loads(selp(*args, formula).stdout)
        svg = ET.fromstring(selp("--format", "svg", *args, formula).stdout)
        self.assertEqual(svg.tag, f"{SVG}svg")
        groups = list(svg.iter(f"{SVG}g"))
        nodes = {title(g): g for g in groups if g.get("class") == "node"}
        edges = {title(g): g for g in groups if g.get("class") == "edge"}
        return answer, nodes, edges

    def check_shape(self, formula, *args):
        answer, nodes, edges = self.draw(formula, *args)
        states = {str(s) for s in range(answer["states"])}
        self.assertEqual(set(nodes), states | {"init"})
        pairs = {f"{t['from']}->{t['to']}" for t in answer["transitions"]}
        self.assertEqual(len(pairs), len(answer["transitions"]))
        self.assertEqual(set(edges), pairs | {f"init->{answer['initial']}"})
        for s in states:
            ellipses = len(list(nodes[s].iter(f"{SVG}ellipse")))
            self.assertEqual(ellipses,
                             2 if int(s) in answer["accepting"] else 1, s)
        if answer["sink"] is not None:
            shape = next(nodes[str(answer["sink"])].iter(f"{SVG}ellipse"))
            self.assertIn("stroke-dasharray", shape.attrib)
        return answer, nodes, edges

    def test_full_alphabet(self):
        self.check_shape("G(a -> F b)")
        self.check_shape("F a & G !b")

    def test_onehot_labels_name_the_actions(self):
        answer, _, edges = self.check_shape(
            "F lab & G !office & !storage U lab", "--alphabet", "onehot",
            "--props", "lab,office,storage,kitchen,lobby")
        labels = {key: " ".join(t.text for t in g.iter(f"{SVG}text"))
                  for key, g in edges.items()}
        words = " ".join(labels.values())
        self.assertNotIn("&", words)  # actions, not Boolean formulas
        self.assertNotIn("!", words)
        for t in answer["transitions"]:
            label = labels[f"{t['from']}->{t['to']}"]
            actions = [letter[0] for letter in t["letters"]]
            if len(actions) == len(answer["props"]):
                self.assertEqual(label, "any")
            elif label.startswith("not "):
                left_out = set(answer["props"]) - set(actions)
                self.assertEqual(set(label[4:].replace(",", " ").split()),
                                 left_out)
            else:
                self.assertEqual(set(label.replace(",", " ").split()),
                                 set(actions))

    def test_constants(self):
        self.check_shape("true")
        self.check_shape("false")

    def test_too_large_to_draw(self):
        formula = " & ".join(f"F p{i}" for i in range(8))  # 256 states
        result = selp("--format", "svg", "--alphabet", "onehot", formula,
                      check=False)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("automaton.too_large_to_draw", result.stdout +
                      result.stderr)
        self.assertIn("200", result.stdout + result.stderr)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--selp", required=True)
    args, rest = parser.parse_known_args()
    SELP = args.selp
    unittest.main(argv=[sys.argv[0], *rest])
