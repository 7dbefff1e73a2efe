#!/usr/bin/env python3
"""The web console in a real browser: headless Chromium (Debian's) driven
through its DevTools protocol over --remote-debugging-pipe.

Starts selpd on 127.0.0.1 (free port), loads / with ?scenario=... (the page
runs a scripted session and reports it in #scenario-result), and checks:
the drone example planned from language shows its formula, a safe and
complete plan, the automaton and the simulation pictures; the check tab
shows the violating step of an unsafe plan; --no-console answers 404 at /.
Screenshots (PNG) go to --out-dir. Exits 77 (skipped) without Chromium.

    console_browser_test.py --selpd build/server/selpd --out-dir build/tests
"""

import argparse
import base64
import json
import os
import pathlib
import queue
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

SKIP = 77
SCENARIO_TIMEOUT_S = 60
START_TIMEOUT_S = 30


class Selpd:
    def __init__(self, selpd, *args):
        self.process = subprocess.Popen(
            [selpd, "--host", "127.0.0.1", "--port", "0", *args],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True, errors="replace")
        lines = queue.Queue()
        threading.Thread(target=lambda: [lines.put(l) for l in
                                         self.process.stderr] + [lines.put(None)],
                         daemon=True).start()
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
                self.url = f"http://127.0.0.1:{match.group(1)}/"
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


class Browser:
    """Chromium with the DevTools protocol on fds 3 (in) and 4 (out):
    NUL-terminated JSON messages."""

    def __init__(self, chromium, profile):
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()

        def fds():
            # Through fresh descriptors, so that neither dup2 clobbers the
            # other's source; 3 and 4 are kept open (pass_fds) for exec.
            read, write = os.dup(to_browser_r), os.dup(from_browser_w)
            os.dup2(read, 3)
            os.dup2(write, 4)

        self.process = subprocess.Popen(
            [chromium, "--headless=new", "--remote-debugging-pipe",
             "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-extensions", "--hide-scrollbars",
             "--force-color-profile=srgb", f"--user-data-dir={profile}",
             "about:blank"],
            preexec_fn=fds, pass_fds=(3, 4),
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b""
        self.next_id = 0
        self.session = None
        targets = self.send("Target.getTargets")["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.send("Target.attachToTarget",
                                 targetId=page["targetId"],
                                 flatten=True)["sessionId"]

    def send(self, method, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if self.session and not method.startswith("Target."):
            message["sessionId"] = self.session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.from_browser, 1 << 16)
                if not chunk:
                    raise RuntimeError("Chromium closed the pipe")
                self.buffer += chunk
            raw, self.buffer = self.buffer.split(b"\0", 1)
            answer = json.loads(raw)
            if answer.get("id") == self.next_id:
                if "error" in answer:
                    raise RuntimeError(f"{method}: {answer['error']}")
                return answer.get("result", {})

    def evaluate(self, expression):
        result = self.send("Runtime.evaluate", expression=expression,
                           returnByValue=True)
        return result.get("result", {}).get("value")

    def run(self, url, script=None):
        """Loads `url` (then runs `script`, if given) and waits for the
        page's scenario to finish; returns its outcome and the wall-clock
        seconds it took."""
        self.send("Emulation.setDeviceMetricsOverride", width=1440,
                  height=1000, deviceScaleFactor=1, mobile=False)
        started = time.monotonic()
        self.send("Page.navigate", url=url)
        if script:
            while self.evaluate("document.getElementById('plan-example')"
                                "?.options.length") in (None, 0):
                time.sleep(0.05)
            self.evaluate(script)
        give_up = started + SCENARIO_TIMEOUT_S
        while time.monotonic() < give_up:
            state = self.evaluate("document.body && document.body.dataset.state")
            if state == "scenario-done":
                text = self.evaluate(
                    "document.getElementById('scenario-result').textContent")
                return json.loads(text), time.monotonic() - started
            time.sleep(0.05)
        raise RuntimeError(f"the scenario at {url} did not finish in "
                           f"{SCENARIO_TIMEOUT_S} s")

    def screenshot(self, path):
        height = self.evaluate("document.documentElement.scrollHeight")
        self.send("Emulation.setDeviceMetricsOverride", width=1440,
                  height=min(int(height), 4000), deviceScaleFactor=1,
                  mobile=False)
        data = self.send("Page.captureScreenshot", format="png")["data"]
        path.write_bytes(base64.b64decode(data))

    def close(self):
        try:
            self.send("Browser.close")
        except (RuntimeError, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self.to_browser)
        os.close(self.from_browser)


class Checks:
    def __init__(self):
        self.failed = []

    def __call__(self, condition, what):
        print(("ok   " if condition else "FAIL ") + what)
        if not condition:
            self.failed.append(what)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--selpd", required=True)
    parser.add_argument("--out-dir", required=True, type=pathlib.Path)
    parser.add_argument("--chromium", default=None)
    parser.add_argument("--measure", type=int, default=0, metavar="N",
                        help="only time N Plan runs of each example and "
                             "print the medians (no checks)")
    args = parser.parse_args()
    chromium = args.chromium or shutil.which("chromium") or \
        shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: no chromium on PATH (Debian: apt-get install chromium)")
        return SKIP
    args.out_dir.mkdir(parents=True, exist_ok=True)
    check = Checks()

    server = Selpd(args.selpd)
    profile = tempfile.mkdtemp(prefix="selp-console-test-")
    browser = Browser(chromium, profile)
    if args.measure:
        try:
            for name in ("plan_drone_language", "plan_drone", "plan_tabletop"):
                times = sorted(browser.run(f"{server.url}?scenario=plan:{name}")
                               [0]["ms"] for _ in range(args.measure))
                print(f"{name}: median {times[len(times) // 2]} ms from Plan "
                      f"to everything drawn (min {times[0]}, max {times[-1]}, "
                      f"{args.measure} runs)")
        finally:
            browser.close()
            server.stop()
            shutil.rmtree(profile, ignore_errors=True)
        return 0
    try:
        drone, seconds = browser.run(server.url + "?scenario=plan:plan_drone_language")
        browser.screenshot(args.out_dir / "console_plan_drone.png")
        print(f"drone from language: {drone['ms']} ms from Plan to drawn "
              f"({seconds:.2f} s with page load)")
        check(drone.get("ok"), f"drone plan ran: {drone}")
        formula = drone.get("formula", "").replace(" ", "")
        check(all(f"F{goal}" in formula for goal in
                  ("lab", "storage", "kitchen")) and
              "G!office" in formula and "!storageUlab" in formula,
              f"formula {formula!r}: the goals, G !office, !storage U lab")
        plan = drone.get("plan", [])
        check({"lab", "storage", "kitchen"} <= set(plan) and
              "office" not in plan and
              plan.index("lab") < plan.index("storage"),
              f"plan {plan} visits the goals, lab before storage")
        check(drone.get("verdict", {}).get("safe") and
              drone.get("verdict", {}).get("complete"), "verdict safe, complete")
        check(drone.get("execution_s", 0) > 0, "execution time shown")
        nodes = browser.evaluate(
            "document.querySelectorAll('#automaton-svg svg g.node').length")
        edges = browser.evaluate(
            "document.querySelectorAll('#automaton-svg svg g.edge').length")
        check(nodes and nodes > 2 and edges and edges > 1,
              f"automaton picture drawn ({nodes} nodes, {edges} edges)")
        sim_svg = browser.evaluate(
            "!!document.querySelector('#simulation-svg svg') && "
            "document.querySelector('#simulation-svg svg')"
            ".getBoundingClientRect().width > 100")
        check(sim_svg, "simulation picture drawn")
        grounded = browser.evaluate(
            "document.getElementById('translation').textContent")
        check("grounded:" in (grounded or "") and "→ kitchen" in grounded,
              "the translation shows the groundings")
        masked = browser.evaluate(
            "document.getElementById('plan-steps').textContent")
        check("masked" in (masked or ""), "plan steps show masked actions")
        verdict = browser.evaluate("document.getElementById('verdict-line').textContent")
        check("safe and complete" in (verdict or ""), f"verdict line: {verdict!r}")

        tabletop, seconds = browser.run(server.url + "?scenario=plan:plan_tabletop")
        browser.screenshot(args.out_dir / "console_plan_tabletop.png")
        print(f"tabletop from formula: {tabletop['ms']} ms from Plan to drawn")
        check(tabletop.get("ok") and tabletop.get("automaton") and
              tabletop.get("simulation"), f"tabletop plan ran: {tabletop}")

        checked, _ = browser.run(server.url + "?scenario=check:check_drone")
        browser.screenshot(args.out_dir / "console_check_drone.png")
        violation = checked.get("violation") or {}
        check(checked.get("ok") and not checked.get("accepted") and
              violation.get("step") == 1 and violation.get("action") == "office",
              f"check shows the violation at step 1 (office): {checked}")
        line = browser.evaluate("document.getElementById('check-line').textContent")
        check("violated at step 1" in (line or ""), f"check line: {line!r}")
        marked = browser.evaluate(
            "document.querySelector('#check li.violating .action').textContent")
        check(marked == "office", "the violating step is marked")
        completion = browser.evaluate(
            "document.getElementById('completion-line')?.textContent")
        check(checked.get("completion") == ["lab"] and
              "lab" in (completion or ""),
              f"the shortest completion before the violation: {completion!r}")

        # A problem is shown with its title, detail and reason.
        browser.run(server.url + "?scenario=plan:plan_drone")
        browser.evaluate("document.getElementById('plan-formula').value = 'F (lab &'")
        browser.evaluate("document.getElementById('plan-run').click()")
        give_up = time.monotonic() + 20
        problem = None
        while time.monotonic() < give_up and not problem:
            problem = browser.evaluate(
                "document.querySelector('#verdict .problem')?.textContent")
            time.sleep(0.05)
        check(problem and "ltl.parse.unexpected_end" in problem,
              f"problem shown: {problem!r}")
        browser.screenshot(args.out_dir / "console_problem.png")
    finally:
        browser.close()
        server.stop()
        shutil.rmtree(profile, ignore_errors=True)

    # With API keys: the page loads without one; its API calls send the key
    # typed into the key field.
    with tempfile.TemporaryDirectory() as tmp:
        keys = pathlib.Path(tmp) / "keys"
        keys.write_text("console-test-key\n")
        keyed = Selpd(args.selpd, "--api-key-file", str(keys))
        browser = Browser(chromium, pathlib.Path(tmp) / "profile")
        try:
            refused, _ = browser.run(
                keyed.url, "runScenario('check:check_drone')")
            check(refused.get("error") == "auth.unauthenticated",
                  f"without the key: {refused}")
            accepted, _ = browser.run(
                keyed.url, "document.getElementById('api-key').value = "
                "'console-test-key'; runScenario('check:check_drone')")
            check(accepted.get("ok") and accepted.get("violation"),
                  f"with the key: {accepted}")
        finally:
            browser.close()
            keyed.stop()

    off = Selpd(args.selpd, "--no-console")
    try:
        try:
            urllib.request.urlopen(off.url, timeout=10)
            status = 200
        except urllib.error.HTTPError as e:
            status = e.code
        check(status == 404, f"--no-console: GET / is {status}")
    finally:
        off.stop()

    print(f"screenshots in {args.out_dir}")
    if check.failed:
        print(f"{len(check.failed)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
