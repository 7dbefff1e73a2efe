// The selp web console: plain JavaScript over selpd's public JSON API.
// Every URL is relative (so the page works behind a path-prefixing proxy),
// and the API key lives in this page's memory only (never stored).
"use strict";

const $ = (id) => document.getElementById(id);

// An element with attributes and children (strings become text nodes).
function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") node.className = v;
    else node.setAttribute(k, v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return node;
}

function show(container, ...children) {
  container.replaceChildren(...children.flat().filter((c) => c !== null && c !== undefined));
}

// A non-2xx answer: the problem+json body, kept whole.
class Problem extends Error {
  constructor(status, body) {
    super(body.detail || body.title || `HTTP ${status}`);
    this.status = status;
    this.body = body;
  }
}

async function call(method, path, body) {
  const headers = { Accept: "application/json" };
  const key = $("api-key").value.trim();
  if (key) headers.Authorization = `Bearer ${key}`;
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const response = await fetch(path, {
    method,
    headers,
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await response.text();
  let json;
  try {
    json = JSON.parse(text);
  } catch {
    json = { title: response.statusText, detail: text.slice(0, 300) };
  }
  if (!response.ok) throw new Problem(response.status, json);
  return json;
}

// A problem as the API sent it: title, detail, reason and the pointers.
function problemView(error) {
  if (!(error instanceof Problem)) {
    return el("div", { class: "problem" },
      el("strong", {}, "Request failed"), el("p", {}, String(error.message)));
  }
  const p = error.body;
  return el("div", { class: "problem" },
    el("strong", {}, `${p.title || "Error"} (${error.status})`),
    p.detail ? el("p", { class: "detail" }, p.detail) : null,
    p.reason ? el("p", {}, "reason ", el("code", { class: "reason" }, p.reason)) : null,
    (p.errors || []).length
      ? el("ul", {}, p.errors.map((e) =>
          el("li", {}, el("code", {}, e.pointer || "/"), " ", e.detail || "")))
      : null);
}

// ---------------------------------------------------------------- examples

let examples = {};

// The example's actions: room ids, block ids, or env_data's rooms.
function actionsOf(env) {
  if (!env || typeof env !== "object") return [];
  if (Array.isArray(env.rooms)) return env.rooms.map((r) => r.id);
  if (Array.isArray(env.blocks)) return env.blocks.map((b) => b.id);
  if (env.env_data && typeof env.env_data === "object") {
    return Object.values(env.env_data).flatMap((floor) =>
      floor && typeof floor === "object" ? Object.keys(floor) : []);
  }
  return [];
}

function fillPlanForm(name) {
  const ex = examples[name] || {};
  $("plan-env").value = ex.env ? JSON.stringify(ex.env, null, 2) : "";
  $("plan-task").value = ex.task || "";
  $("plan-constraints").value = (ex.constraints || []).join("\n");
  $("plan-formula").value = ex.task ? "" : ex.formula || "";
  $("plan-planner").value = ex.planner || "selp";
  $("plan-seed").value = ex.seed ?? 7;
}

function fillCheckForm(name) {
  const ex = examples[name] || {};
  $("check-env").value = ex.env ? JSON.stringify(ex.env, null, 2) : "";
  $("check-formula").value = ex.formula || "";
  $("check-plan").value = (ex.plan || []).join(", ");
  $("check-props").value = (ex.props || []).join(", ");
}

async function loadExamples() {
  examples = await call("GET", "console/examples.json");
  const planNames = Object.keys(examples).filter((n) => n.startsWith("plan_"));
  const checkNames = Object.keys(examples).filter((n) => n.startsWith("check_"));
  const options = (names) => names.map((n) => el("option", { value: n }, n));
  show($("plan-example"), options(planNames), el("option", { value: "" }, "(paste your own)"));
  show($("check-example"), options(checkNames), el("option", { value: "" }, "(paste your own)"));
  const first = planNames.includes("plan_drone_language") ? "plan_drone_language" : planNames[0];
  $("plan-example").value = first;
  fillPlanForm(first);
  fillCheckForm(checkNames[0]);
}

// ---------------------------------------------------------------- plan tab

function translationView(text, answer) {
  const votes = el("table", { class: "votes" },
    el("tr", {}, el("th", {}, "votes"), el("th", {}, "formula")),
    (answer.votes || []).map((v, i) =>
      el("tr", { class: i === 0 ? "winner" : "" },
        el("td", { class: "num" }, v.count), el("td", {}, el("code", {}, v.formula)))));
  const candidates = (answer.candidates || []).map((c) => el("li", {}, el("code", {}, c)));
  const groundings = (answer.groundings || []).length
    ? el("p", { class: "groundings" }, "grounded: ",
        answer.groundings.map((g, i) => el("span", {}, i ? ", " : "",
          `“${g.text}” → `, el("code", {}, g.prop), ` (${Number(g.score).toFixed(2)})`)))
    : null;
  return el("div", { class: "translated" },
    el("p", { class: "text" }, `“${text}”`),
    el("p", {}, el("code", { class: "formula" }, answer.formula), " ",
      el("span", { class: "badge" }, `confidence ${Number(answer.confidence).toFixed(2)}`)),
    groundings,
    votes,
    candidates.length
      ? el("details", {}, el("summary", {}, `${candidates.length} candidates`), el("ul", {}, candidates))
      : null);
}

function verdictView(plan) {
  const v = plan.verdict;
  const ok = v.safe && v.complete;
  const timing = plan.timing_ms || {};
  return el("div", {},
    el("p", {}, "formula ", el("code", { class: "formula", id: "plan-formula-out" }, plan.formula)),
    el("p", { id: "verdict-line", class: ok ? "good" : "bad" },
      ok ? "✔ safe and complete" : `✘ ${v.safe ? "safe" : "unsafe"}, ${v.complete ? "complete" : "incomplete"}`),
    el("p", { class: "muted" }, v.reason),
    el("dl", {},
      el("dt", {}, "planner"), el("dd", {}, `${plan.planner} (${plan.backend})`),
      el("dt", {}, "automaton"), el("dd", {}, `${plan.automaton.states} states, ${plan.automaton.transitions} transitions`),
      el("dt", {}, "decoding"), el("dd", {}, `${plan.decoding.steps} steps, ${plan.decoding.masked} masked, ${plan.decoding.stop_reason}`),
      el("dt", {}, "server time"), el("dd", {}, `${Number(timing.total || 0).toFixed(1)} ms`)));
}

function planView(plan) {
  const trace = (plan.decoding && plan.decoding.trace) || [];
  const rows = plan.plan.map((action, i) => {
    const step = trace[i];
    const masked = step ? step.masked : null;
    return el("li", {},
      el("span", { class: "action" }, action),
      masked === null
        ? el("span", { class: "muted" }, " (found by search)")
        : masked.length
          ? el("span", { class: "masked" }, ` masked: ${masked.join(", ")}`)
          : el("span", { class: "muted" }, " nothing masked"));
  });
  const done = trace[plan.plan.length];
  if (done && done.action === "DONE") {
    rows.push(el("li", { class: "done" }, el("span", { class: "action" }, "DONE"),
      done.masked.length ? el("span", { class: "masked" }, ` masked: ${done.masked.join(", ")}`) : null));
  }
  return el("div", {},
    el("ol", { class: "steps", id: "plan-steps" }, rows),
    el("p", { class: "muted" }, `estimated execution: ${plan.estimated_execution_steps.toFixed(0)} control steps`));
}

function simulationView(sim) {
  const seconds = sim.execution_steps / sim.control_hz;
  return el("div", {},
    el("p", { id: "sim-line", class: sim.success ? "good" : "bad" },
      sim.success ? `✔ executed in ${seconds.toFixed(2)} s` : `✘ ${sim.failure_reason}: ${sim.failure_detail || ""}`,
      el("span", { class: "muted" }, ` (${sim.execution_steps} steps at ${sim.control_hz} Hz)`)),
    picture(sim.svg, "simulation-svg"));
}

// An SVG document from the API, shown inline (it is our own server's
// output; scripts in it would not run through innerHTML anyway).
function picture(svg, id) {
  const box = el("div", { class: "svg", id });
  box.innerHTML = svg.replace(/^<\?xml[^>]*>\s*/, "").replace(/<!DOCTYPE[^>]*>\s*/, "");
  return box;
}

function planRequest() {
  const envText = $("plan-env").value.trim();
  let env;
  try {
    env = JSON.parse(envText);
  } catch (e) {
    throw new Error(`the environment is not valid JSON: ${e.message}`);
  }
  const body = { env, planner: $("plan-planner").value };
  const seed = $("plan-seed").value;
  if (seed !== "") body.seed = Number(seed);
  const formula = $("plan-formula").value.trim();
  const task = $("plan-task").value.trim();
  const constraints = $("plan-constraints").value.split("\n").map((s) => s.trim()).filter(Boolean);
  if (formula) {
    body.formula = formula;
  } else {
    if (task) body.task = task;
    body.constraints = constraints;
  }
  return body;
}

async function runPlan() {
  const started = performance.now();
  document.body.dataset.state = "running";
  $("plan-run").disabled = true;
  $("plan-status").textContent = "planning…";
  const placeholders = ["translation", "verdict", "automaton", "plan", "simulation"];
  for (const id of placeholders) show($(id), el("p", { class: "muted" }, "…"));
  const result = { ok: false };
  try {
    const body = planRequest();
    const texts = body.formula ? [] : [body.task, ...body.constraints].filter(Boolean);
    // /plan's answer has each text's formula but not the votes and
    // candidates: /translate gives those.
    const translations = Promise.allSettled(texts.map((text) =>
      call("POST", "translate", { text, env: body.env, samples: 10, seed: body.seed ?? 0 })));
    let plan;
    try {
      plan = await call("POST", "plan", body);
    } catch (e) {
      show($("verdict"), problemView(e));
      for (const id of ["automaton", "plan", "simulation"]) show($(id), el("p", { class: "muted" }, "—"));
      show($("translation"), await translationsView(texts, translations));
      throw e;
    }
    show($("verdict"), verdictView(plan));
    show($("plan"), planView(plan));
    result.formula = plan.formula;
    result.plan = plan.plan;
    result.verdict = plan.verdict;
    const actions = actionsOf(body.env);
    const automaton = call("POST", "automaton", {
      formula: plan.formula, alphabet: "onehot", format: "svg",
      ...(actions.length ? { props: actions } : {}),
    }).then((a) => {
      show($("automaton"),
        el("p", { class: "muted" }, `${a.states} states, accepting ${a.accepting.join(", ")}, sink ${a.sink ?? "none"}`),
        picture(a.svg, "automaton-svg"));
      result.automaton = true;
    }, (e) => show($("automaton"), problemView(e)));
    const simulation = call("POST", "simulate", { env: body.env, plan: plan.plan, render: "svg" })
      .then((s) => {
        show($("simulation"), simulationView(s));
        result.simulation = true;
        result.execution_s = s.execution_steps / s.control_hz;
      }, (e) => show($("simulation"), problemView(e)));
    show($("translation"), await translationsView(texts, translations, plan));
    await Promise.all([automaton, simulation]);
    result.ok = true;
  } catch (e) {
    if (!(e instanceof Problem)) show($("verdict"), problemView(e));
    result.error = e instanceof Problem ? e.body.reason : String(e.message);
  } finally {
    // Wait for layout so that "drawn" means painted.
    await new Promise((r) => requestAnimationFrame(() => r()));
    result.ms = Math.round(performance.now() - started);
    $("plan-status").textContent = result.ok ? `everything drawn in ${result.ms} ms` : `failed after ${result.ms} ms`;
    $("plan-run").disabled = false;
    document.body.dataset.state = "done";
  }
  return result;
}

// One view per text: /plan's own translation (formula, confidence,
// groundings) when there is one, with /translate's votes and candidates.
async function translationsView(texts, translations, plan) {
  if (!texts.length) {
    return el("p", { class: "muted" },
      plan ? "The formula was given directly; nothing to translate." : "Nothing to translate.");
  }
  const settled = await translations;
  const planned = plan && plan.translation
    ? [plan.translation.task, ...plan.translation.constraints].filter(Boolean) : [];
  return texts.map((text, i) => {
    const own = planned[i] || {};
    if (settled[i].status === "fulfilled") return translationView(text, { ...settled[i].value, ...own });
    if (own.formula) return translationView(text, own);
    return el("div", {}, el("p", { class: "text" }, `“${text}”`), problemView(settled[i].reason));
  });
}

// ---------------------------------------------------------------- check tab

async function runCheck() {
  const started = performance.now();
  document.body.dataset.state = "running";
  const out = $("check");
  const result = { ok: false };
  try {
    const body = {
      formula: $("check-formula").value.trim(),
      plan: $("check-plan").value.split(",").map((s) => s.trim()).filter(Boolean),
    };
    const envText = $("check-env").value.trim();
    if (envText) {
      try {
        body.env = JSON.parse(envText);
      } catch (e) {
        throw new Error(`the environment is not valid JSON: ${e.message}`);
      }
    } else {
      const props = $("check-props").value.split(",").map((s) => s.trim()).filter(Boolean);
      body.props = props.length ? props : [...new Set(body.plan)];
    }
    const answer = await call("POST", "check", body);
    const v = answer.violation;
    // A violated plan has no completion; the prefix before the violation may.
    const repair = v && v.step > 0
      ? await call("POST", "check", { ...body, plan: body.plan.slice(0, v.step) })
      : null;
    const completion = v ? repair && repair.completion : answer.completion;
    const steps = body.plan.map((a, i) =>
      el("li", { class: v && v.step === i ? "violating" : v && i > v.step ? "after" : "" },
        el("span", { class: "action" }, a)));
    show(out,
      el("p", { id: "check-line", class: answer.accepted ? "good" : "bad" },
        answer.accepted ? "✔ the plan satisfies the formula"
          : v ? `✘ violated at step ${v.step} (${v.action})` : "✘ the plan does not (yet) satisfy the formula"),
      v ? el("dl", {},
        el("dt", {}, "reason"), el("dd", {}, v.reason),
        el("dt", {}, "conjunct"), el("dd", {}, el("code", {}, v.conjunct || ""))) : null,
      el("ol", { class: "steps", start: "0" }, steps),
      completion
        ? el("p", { id: "completion-line" },
            v ? `shortest completion of the first ${v.step} step(s) instead: ` : "shortest completion: ",
            completion.length ? el("code", {}, completion.join(" → ")) : "(none needed)")
        : null);
    result.ok = true;
    result.accepted = answer.accepted;
    result.violation = v || null;
    result.completion = completion || null;
  } catch (e) {
    show(out, problemView(e));
    result.error = e instanceof Problem ? e.body.reason : String(e.message);
  } finally {
    result.ms = Math.round(performance.now() - started);
    $("check-status").textContent = `${result.ok ? "checked" : "failed"} in ${result.ms} ms`;
    document.body.dataset.state = "done";
  }
  return result;
}

// ---------------------------------------------------------------- wiring

function selectTab(name) {
  for (const tab of document.querySelectorAll(".tab")) tab.classList.toggle("active", tab.dataset.tab === name);
  for (const pane of document.querySelectorAll(".pane")) pane.classList.toggle("active", pane.id === `pane-${name}`);
}

// ?scenario=plan:<example> plans the example, ?scenario=check:<example>
// checks the example's plan; the outcome goes into <pre id="scenario-result">
// (read by the browser test).
async function runScenario(spec) {
  const [kind, name] = spec.split(":");
  let outcome;
  if (kind === "plan") {
    $("plan-example").value = name;
    fillPlanForm(name);
    outcome = await runPlan();
  } else if (kind === "check") {
    selectTab("check");
    $("check-example").value = name;
    fillCheckForm(name);
    outcome = await runCheck();
  } else {
    outcome = { error: `unknown scenario '${spec}'` };
  }
  document.body.append(el("pre", { id: "scenario-result", hidden: "" }, JSON.stringify(outcome)));
  document.body.dataset.state = "scenario-done";
}

async function start() {
  for (const tab of document.querySelectorAll(".tab")) tab.addEventListener("click", () => selectTab(tab.dataset.tab));
  $("plan-example").addEventListener("change", (e) => fillPlanForm(e.target.value));
  $("check-example").addEventListener("change", (e) => fillCheckForm(e.target.value));
  $("plan-form").addEventListener("submit", (e) => { e.preventDefault(); runPlan(); });
  $("check-form").addEventListener("submit", (e) => { e.preventDefault(); runCheck(); });
  const params = new URLSearchParams(location.search);
  try {
    await loadExamples();
  } catch (e) {
    show($("verdict"), problemView(e));
  }
  if (params.get("scenario")) await runScenario(params.get("scenario"));
}

start();
