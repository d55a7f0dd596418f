// fsmlang studio, the page: the editor, checks with clickable counterexamples, the drawing, the
// animator, Table 1 and the simulator, talking to the server over one WebSocket and a JSON API.

import { Editor, makeTokenizer } from "./editor.js";
import { Drawing } from "./drawing.js";
import { Simulator } from "./simulate.js";

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const token = params.get("token") || "";
const DIAGNOSE_DELAY = 180; // [ms] after the last keystroke
const READABLE_SCALE = 0.8; // a neighbourhood is drawn at least this large (its 11 px labels stay >= 9 px)

const app = {
  file: null, version: null, saved: "", session: Math.random().toString(36).slice(2),
  diag: null, check: null, checkText: null, model: null, target: null, view: "full",
  focus: { path: [], current: null, dead: null }, anim: null, activeStep: null,
};

function esc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
}

// Two messages in the header, one line each (the whole text in the title): `status` says what the
// analysis is doing or found (reading, checking, a violation); `notice` confirms what the person
// did (saved, formatted, downloaded) or why it failed, and stays until their next action or edit,
// so a check that finishes later never hides a save's confirmation.
function status(text, busy = false) {
  $("status").textContent = text;
  $("status").title = text;
  $("status").classList.toggle("busy", busy);
}

function notice(text) {
  $("notice").textContent = text;
  $("notice").title = text;
}

async function api(path, body, method = "POST") {
  const res = await fetch(path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token), {
    method, headers: { "Content-Type": "application/json" }, body: body ? JSON.stringify(body) : undefined,
  });
  return res;
}

// ---- the WebSocket: requests carry a sequence number; a reply older than the latest is dropped
let ws = null;
let seq = 0;
const latest = {};
const handlers = {};
function connect() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  ws = new WebSocket(`${proto}//${location.host}/ws?token=${encodeURIComponent(token)}`);
  ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    const base = m.type.replace(/_event$/, "");
    if (m.seq != null && latest[base] != null && m.seq < latest[base]) return; // superseded
    (handlers[m.type] || (() => {}))(m);
  };
  ws.onclose = () => status("disconnected from the studio server: reload the page");
  return new Promise((resolve) => { ws.onopen = resolve; });
}
function send(type, fields = {}) {
  const s = ++seq;
  latest[type === "simulate" ? "sim" : type] = s; // the reply kind of each request
  ws.send(JSON.stringify({ type, seq: s, ...fields }));
  return s;
}
window.studio = app; // for the end-to-end tests and the curious
app.status = status;
app.notice = notice;

// ---- the editor
let editor;
let timer = null;
function changed(text) {
  clearTimeout(timer);
  notice("");
  app.activeStep = null;
  updateTitle();
  timer = setTimeout(() => {
    send("diagnose", { text });
    status("reading…", true);
  }, DIAGNOSE_DELAY);
}

function updateTitle() {
  const dirty = editor.text !== app.saved;
  document.title = (dirty ? "● " : "") + (app.file || "untitled") + " — fsmlang studio";
  $("save").disabled = !app.file || !dirty;
}

handlers.diagnose = (m) => {
  const d = m.result;
  app.diag = d;
  showProblems();
  if (!d.ok) {
    status(`${d.diagnostics.filter((x) => x.severity === "error").length} error(s) in the spec`);
    $("checks").querySelectorAll(".target").forEach((t) => t.classList.add("stale"));
    drawing.setStale(true); // keep the last good drawing, marked as out of date
    return;
  }
  fillTargets(d.names);
  const text = editor.text;
  app.checkText = text;
  send("check", { text });
  status("checking…", true);
  if (!app.check) $("checks").textContent = "checking…";
  requestModel();
};

handlers.check = (m) => {
  if (m.status !== "done") {
    status("check failed");
    $("checks").textContent = m.result.message;
    return;
  }
  app.check = m.result;
  renderChecks();
  showProblems();
  const failed = app.check.targets.some((t) => t.findings.some((f) => f.severity === "error"));
  const limits = app.check.diagnostics.filter((x) => x.severity === "error");
  status(limits.length ? limits[0].message : failed ? "checked: a violation was found" : "checked: no violation");
  markFindingOnDrawing();
};

handlers.error = (m) => status(m.message);

// ---- problems (front-end diagnostics, check diagnostics, positioned findings)
function allProblems() {
  const out = [...(app.diag?.diagnostics || [])];
  if (app.check && app.diag?.ok) {
    for (const d of app.check.diagnostics) if (!out.some((o) => o.message === d.message)) out.push(d);
    for (const t of app.check.targets) {
      for (const f of t.findings) {
        if (f.line) out.push({ severity: f.severity, message: `${t.name}: ${f.message}`, line: f.line,
          column: f.column, end_line: 0, end_column: 0, code: f.check });
      }
    }
  }
  return out;
}

function showProblems() {
  const list = allProblems();
  editor.setDiagnostics(list);
  const box = $("problems");
  if (!list.length) { box.innerHTML = `<div class="row note">no problems</div>`; return; }
  box.innerHTML = list.map((d, i) =>
    `<div class="row" data-i="${i}"><span class="where">${d.line}:${d.column}</span>` +
    `<span class="sev-${d.severity}">${d.severity}</span> ${esc(d.message)}` +
    (d.hint ? `<div class="hint">hint: ${esc(d.hint)}</div>` : "") + `</div>`).join("");
  box.querySelectorAll(".row").forEach((row) => row.addEventListener("click", () => {
    const d = list[Number(row.dataset.i)];
    if (d.line > 0) editor.reveal(d.line, d.column);
  }));
}

// ---- checks: every target with its verdicts; counterexample steps are clickable
const CHECK_NAMES = [["deadlock", "deadlock"], ["property", "safety"], ["progress", "progress"]];

function verdicts(t, explored) {
  const chips = [];
  const by = (c) => t.findings.filter((f) => f.check === c);
  const chip = (label, list) => {
    const bad = list.some((f) => f.severity === "error");
    const cls = bad ? "fail" : list.length ? "warn" : "pass";
    chips.push(`<span class="verdict ${cls}" data-check="${esc(label)}">${esc(label)} ${bad ? "✗" : list.length ? "!" : "✓"}</span>`);
  };
  if (explored) {
    for (const [c, label] of CHECK_NAMES) chip(label, by(c));
    for (const a of app.diag?.assertions || []) {
      chip("LTL " + a, t.findings.filter((f) => f.check === "ltl" && f.details?.assertion === a));
    }
  }
  if (t.kind !== "composite") {
    chip("determinism", by("nondeterminism"));
    chip("reachability", by("unreachable"));
  }
  if (by("releaser_conflict").length) chip("releasers", by("releaser_conflict"));
  return chips.join("");
}

function renderChecks() {
  const box = $("checks");
  const c = app.check;
  const explored = new Set(app.diag?.targets || []);
  let html = "";
  for (const d of c.diagnostics) html += `<div class="sev-${d.severity}">${esc(d.message)}</div>`;
  if (!c.targets.length && !c.diagnostics.length) html += `<div class="note">nothing to check</div>`;
  c.targets.forEach((t, ti) => {
    html += `<div class="target" data-target="${esc(t.name)}"><h3>${esc(t.name)}` +
      `<span class="counts">${t.kind}, ${t.states.toLocaleString()} states, ${t.transitions.toLocaleString()} transitions</span></h3>` +
      `<div class="verdicts">${verdicts(t, explored.has(t.name))}</div>`;
    t.findings.forEach((f, fi) => {
      html += `<div class="finding" data-check="${esc(f.check)}"><span class="msg sev-${f.severity}">${esc(f.check)}</span> ${esc(f.message)}` +
        (f.state ? ` <span class="note">state ${esc(f.state)}</span>` : "");
      const steps = [...f.trace.map((a) => [a, false]), ...f.cycle.map((a) => [a, true])];
      if (steps.length) {
        html += `<ol class="steps">` + steps.map(([a, cyc], si) =>
          `<li class="${cyc ? "cycle" : ""}" data-t="${ti}" data-f="${fi}" data-s="${si}"><span class="n">${si + 1}</span>${esc(a)}</li>`).join("") + `</ol>`;
      }
      html += `</div>`;
    });
    html += `</div>`;
  });
  box.innerHTML = html;
  box.querySelectorAll(".steps li").forEach((li) => li.addEventListener("click", () =>
    selectStep(Number(li.dataset.t), Number(li.dataset.f), Number(li.dataset.s))));
  fillReplay();
}

// The states a sequence of actions reaches in an LTS (a set per step, the start state first).
function replay(lts, actions) {
  const index = new Map(lts.actions.map((a, i) => [a, i]));
  const out = new Map();
  for (const [s, a, d] of lts.transitions) {
    if (!out.has(s)) out.set(s, []);
    out.get(s).push([a, d]);
  }
  let current = new Set([0]);
  const sets = [current];
  for (const name of actions) {
    const a = index.get(name);
    const next = new Set();
    for (const s of current) for (const [b, d] of out.get(s) || []) if (b === a) next.add(d);
    if (!next.size) break;
    current = next;
    sets.push(current);
  }
  return sets;
}

function selectStep(ti, fi, si) {
  const t = app.check.targets[ti];
  const f = t.findings[fi];
  document.querySelectorAll(".steps li.active").forEach((li) => li.classList.remove("active"));
  document.querySelector(`.steps li[data-t="${ti}"][data-f="${fi}"][data-s="${si}"]`)?.classList.add("active");
  app.activeStep = { target: t.name, finding: f, step: si };
  editor.showPlaces(f.places?.[si] || []);
  if (app.target !== t.name) { setTarget(t.name); return; } // marked when the model arrives
  markStep();
}

function markStep() {
  const s = app.activeStep;
  if (!s || !app.model || app.model.target !== s.target) return;
  const steps = [...s.finding.trace, ...s.finding.cycle];
  const sets = replay(app.model.lts, steps.slice(0, s.step + 1));
  const path = sets.flatMap((x) => [...x]);
  const current = [...sets[sets.length - 1]][0];
  const lastStep = s.step === steps.length - 1;
  setFocus({ path, current, dead: s.finding.check === "deadlock" && lastStep ? current : null });
}

// A deadlock (or violation) on the drawn target is marked as soon as the check answers.
function markFindingOnDrawing() {
  if (!app.check || !app.model || app.activeStep || app.anim?.path.length) return;
  const t = app.check.targets.find((x) => x.name === app.model.target);
  const f = t?.findings.find((x) => x.check === "deadlock" || x.check === "property");
  if (!f) return;
  const sets = replay(app.model.lts, f.trace);
  const end = [...sets[sets.length - 1]][0];
  setFocus({ path: sets.flatMap((x) => [...x]), current: null, dead: f.check === "deadlock" ? end : null });
}

function setFocus(focus) {
  app.focus = focus;
  if (app.view === "neighbourhood" || (app.model && !app.model.dot && app.view === "full")) {
    const wanted = [...focus.path, focus.current, focus.dead].filter((x) => x !== null && x !== undefined);
    if (wanted.some((s) => !drawing.has(s))) { send("neighbourhood", { focus: wanted }); return; }
  }
  drawing.mark(focus);
}

// ---- targets and the model (LTS for the drawing, the animator and the table)
function fillTargets(names) {
  if (!names.length) return;
  // the file's first default target, until a target is chosen (and while the chosen one exists)
  if (!app.targetChosen && app.diag?.targets?.length) app.target = app.diag.targets[0];
  if (!names.includes(app.target)) app.target = names.find((n) => n !== "DEFAULT") || names[0];
  for (const id of ["draw-target", "anim-target", "table-target"]) {
    const sel = $(id);
    sel.innerHTML = names.map((n) => `<option ${n === app.target ? "selected" : ""}>${esc(n)}</option>`).join("");
  }
}

function setTarget(name) {
  app.target = name;
  app.targetChosen = true;
  for (const id of ["draw-target", "anim-target", "table-target"]) $(id).value = name;
  requestModel();
}

function requestModel() {
  if (!app.diag?.ok || !app.target) return;
  send("model", { text: editor.text, target: app.target });
  $("draw-note").textContent = "composing…";
}

handlers.model = async (m) => {
  if (m.status !== "done" || !m.result.ok) {
    const why = m.status !== "done" ? m.result.message : m.result.diagnostics.map((d) => d.message).join("; ");
    $("draw-note").textContent = why;
    drawing.message(why);
    app.model = null;
    app.anim = null;
    $("anim-state").textContent = why;
    $("anim-actions").innerHTML = "";
    $("anim-history").innerHTML = "";
    $("table").textContent = why;
    return;
  }
  const r = m.result;
  app.model = r;
  const n = r.lts.states.length;
  $("draw-note").textContent = `${r.target}: ${n.toLocaleString()} states, ${r.lts.transitions.length.toLocaleString()} transitions`;
  await drawModel();
  startAnimator();
  renderTable();
  if (app.activeStep) markStep(); else if (app.anim?.path.length) markAnimator(); else markFindingOnDrawing();
};

// The view menu says what is drawn: past the drawing limit "whole LTS" cannot be drawn, so it is
// disabled (with the size) and the trace neighbourhood is shown and selected instead; a model that
// fits again returns to the whole LTS unless the person chose another view.
function syncViewMenu(r) {
  const full = $("draw-view").querySelector('option[value="full"]');
  const big = !r.dot;
  full.disabled = big;
  full.textContent = big ? `whole LTS (${r.lts.states.length.toLocaleString()} states: past the limit of ${r.draw_limit})` : "whole LTS";
  if (big && app.view === "full") { app.view = "neighbourhood"; app.viewAuto = true; }
  else if (!big && app.viewAuto) { app.view = "full"; app.viewAuto = false; }
  $("draw-view").value = app.view;
}

async function drawModel() {
  const r = app.model;
  if (!r) return;
  syncViewMenu(r);
  const n = r.lts.states.length;
  if (app.view === "full" && r.dot) { await drawing.show(r.dot); return; }
  if (app.view === "minimised") { send("minimised", { text: editor.text, target: r.target }); return; }
  if (!r.dot) {
    $("draw-note").textContent += ` — past the drawing limit of ${r.draw_limit} states: showing the ` +
      "neighbourhood of the trace; pick the minimised view for more";
  }
  const focus = [...app.focus.path, app.focus.current, app.focus.dead].filter((x) => x !== null && x !== undefined && x < n);
  send("neighbourhood", { focus });
}

handlers.minimised = async (m) => {
  if (m.status !== "done" || !m.result.ok) { $("draw-note").textContent = "cannot minimise: " + (m.result.message || ""); return; }
  if (!m.result.dot) { drawing.message(`minimised, it still has ${m.result.states.toLocaleString()} states: past the drawing limit`); return; }
  await drawing.show(m.result.dot, null, false);
  $("draw-note").textContent = `${app.target} minimised (weak bisimulation): ${m.result.states} states; states are renumbered`;
};

handlers.neighbourhood = async (m) => {
  // drawn at a readable size around the state in focus (the whole cut-out fitted is unreadable)
  await drawing.show(m.result.dot, m.result.ids, true, { minScale: READABLE_SCALE });
  drawing.mark(app.focus);
  const f = app.focus;
  drawing.centreOn([f.dead, f.current, ...[...f.path].reverse()].find((x) => x !== null && x !== undefined && drawing.has(x)) ?? 0);
};

// ---- the animator: fsmlang's Animator on the server (the `fsmlang animate` logic) walks the drawn
// target; the page shows the whole alphabet as buttons, the enabled ones marked, and the history
function startAnimator() { // a new model: start over, or keep the walk while it still replays
  const keep = app.anim && app.anim.target === app.model.target ? app.anim.path.map(([a]) => a) : [];
  send("animate", keep.length ? { op: "walk", actions: keep } : { op: "reset" });
}

handlers.animate = (m) => {
  app.anim = m.result;
  renderAnimator();
  const waiter = app.animWaiter; // set when the person (or a replay) moved, not for a new model
  app.animWaiter = null;
  if (!app.activeStep) {
    if (waiter || app.anim.path.length) markAnimator(); else markFindingOnDrawing();
  }
  if (waiter) waiter();
};

function animate(op, fields = {}) {
  app.activeStep = null;
  return new Promise((resolve) => { app.animWaiter = resolve; send("animate", { op, ...fields }); });
}

function markAnimator() {
  const s = app.anim;
  if (!s || !app.model || s.target !== app.model.target) return;
  const states = [0, ...s.path.map(([, d]) => d)];
  setFocus({ path: states, current: s.state, dead: s.stuck === "deadlock" ? s.state : null });
}

function renderAnimator() {
  const s = app.anim;
  let head = `${esc(s.target)}: state <b>${s.state}</b> ${esc(s.name)}`;
  $("anim-state").dataset.target = s.target;
  if (s.stuck === "error") head += ` <span class="dead">ERROR: a property was violated</span>`;
  else if (s.stuck === "end") head += ` <span class="note">END: terminated</span>`;
  else if (s.stuck === "deadlock") head += ` <span class="dead">DEADLOCK</span>`;
  if (s.message) head += ` <span class="note">${esc(s.message)}</span>`;
  $("anim-state").innerHTML = head;
  const box = $("anim-actions");
  box.innerHTML = "";
  // tau has a button only while it is enabled; every visible action always has one
  const names = s.enabled.some(([a]) => a === "tau") ? ["tau", ...s.alphabet] : s.alphabet;
  for (const name of names) {
    const moves = s.enabled.map((e, i) => [...e, i + 1]).filter(([a]) => a === name);
    if (!moves.length) {
      const b = document.createElement("button");
      b.textContent = name;
      b.className = "off";
      b.disabled = true;
      box.appendChild(b);
      continue;
    }
    for (const [, , destName, choice] of moves) {
      const b = document.createElement("button");
      b.textContent = name + (moves.length > 1 ? ` → ${destName}` : "");
      b.className = "enabled";
      b.dataset.action = name;
      b.addEventListener("click", () => animate("step", { choice }));
      box.appendChild(b);
    }
  }
  $("anim-history").innerHTML = s.path.map(([a, , name]) =>
    `<li>${esc(a)} <span class="note">→ ${esc(name)}</span></li>`).join("");
  $("anim-history").scrollTop = 1e6;
  $("anim-back").disabled = !s.path.length;
}

function fillReplay() {
  const sel = $("anim-replay");
  const items = [];
  app.check?.targets.forEach((t, ti) => t.findings.forEach((f, fi) => {
    if (f.trace.length || f.cycle.length) items.push(`<option value="${ti}:${fi}">${esc(t.name)}: ${esc(f.check)} (${f.trace.length + f.cycle.length} steps)</option>`);
  }));
  sel.innerHTML = `<option value="">a counterexample…</option>` + items.join("");
}

async function replayCounterexample(value) {
  if (!value) return;
  const [ti, fi] = value.split(":").map(Number);
  const t = app.check.targets[ti], f = t.findings[fi];
  if (app.target !== t.name) {
    setTarget(t.name);
    await new Promise((resolve) => { app.onModel = resolve; });
  }
  await animate("reset");
  for (const name of [...f.trace, ...f.cycle]) { // one step at a time, so that it can be followed
    await animate("walk", { actions: [name] });
    if (app.anim.message) break;
    await new Promise((r) => setTimeout(r, 220));
  }
  $("anim-replay").value = "";
}

// ---- Table 1: states, alphabet, transitions (and the state names), as the paper prints them
function renderTable() {
  const lts = app.model.lts;
  const list = (rows) => `<table>${rows.map((r) => `<tr>${r.map((c) => `<td>${esc(c)}</td>`).join("")}</tr>`).join("")}</table>`;
  const cap = 2000;
  const trans = lts.transitions.slice(0, cap).map(([s, a, d]) => [s, lts.actions[a], d]);
  let html = `<h4>Process ${esc(lts.name)}</h4><div class="cols">` +
    `<div><h4>States #</h4>${list([[lts.states.length]])}</div>` +
    `<div><h4>Alphabet</h4>${list(lts.actions.slice(1).map((a) => [a]))}</div>` +
    `<div><h4>Transitions</h4>${list(trans)}${lts.transitions.length > cap ? `<div class="note">first ${cap} of ${lts.transitions.length}</div>` : ""}</div>` +
    `<div><h4>States</h4>${list(lts.states.slice(0, cap).map((n, i) => [i, n]))}</div></div>`;
  $("table").innerHTML = html;
}

// ---- save, format, the controller download, two tabs on one file
async function save(force = false) {
  if (!app.file) return;
  const text = editor.text;
  const res = await api("/api/file", { path: app.file, text, base: app.version, force, session: app.session }, "PUT");
  const body = await res.json();
  if (res.status === 409) {
    banner(`${esc(app.file)} was saved elsewhere (another tab or editor) after you opened it. ` +
      `<button id="b-overwrite">Overwrite with mine</button><button id="b-theirs">Load the saved version</button>` +
      `<button id="b-keep">Keep editing</button>`);
    $("b-overwrite").onclick = () => { banner(null); save(true); };
    $("b-theirs").onclick = () => { banner(null); loadText(body.text, body.version); };
    $("b-keep").onclick = () => banner(null);
    return;
  }
  if (!res.ok) { notice(body.error || "cannot save"); return; }
  app.version = body.version;
  app.saved = text;
  updateTitle();
  notice(`saved ${app.file}`);
}

handlers.file_changed = (m) => {
  if (m.path !== app.file || m.by === app.session || m.version === app.version) return;
  banner(`${esc(app.file)} was just saved in another tab. Your next save will ask before overwriting it. ` +
    `<button id="b-reload">Load it now</button><button id="b-keep">Keep my text</button>`);
  $("b-reload").onclick = async () => { banner(null); await openFile(app.file); };
  $("b-keep").onclick = () => banner(null);
};

function banner(html) {
  $("banner").hidden = !html;
  $("banner").innerHTML = html || "";
}

async function format() {
  const res = await api("/api/format", { text: editor.text });
  const body = await res.json();
  if (!body.ok) { notice("cannot format: " + body.diagnostics[0].message); return; }
  if (body.text !== editor.text) {
    editor.ta.select();
    document.execCommand("insertText", false, body.text); // keeps the browser's undo
    if (editor.text !== body.text) editor.setText(body.text);
    changed(editor.text);
    editor.render();
  }
  notice("formatted");
}

async function downloadController() {
  const target = app.model?.lts && app.diag?.processes.includes(app.target) ? app.target : null;
  const res = await api("/api/controller", { text: editor.text, target, path: app.file });
  if (!res.ok) { notice((await res.json()).error); return; }
  const name = /filename="([^"]+)"/.exec(res.headers.get("Content-Disposition") || "")?.[1] || "controller.py";
  const url = URL.createObjectURL(await res.blob());
  const a = document.createElement("a");
  a.href = url; a.download = name;
  document.body.appendChild(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
  notice(`downloaded ${name}`);
}

// ---- files
async function listFiles() {
  const list = await (await api("/api/files", null, "GET")).json();
  $("file").innerHTML = list.files.map((f) => `<option>${esc(f)}</option>`).join("") || "<option value=''>(no specs)</option>";
  return list;
}

async function newFile() {
  if (editor.text !== app.saved && !confirm("Discard the unsaved changes?")) return;
  const name = prompt("New spec file (a path under the studio's folder, ending .fsp or .lts):", "untitled.fsp");
  if (!name) return;
  const res = await api("/api/file", { path: name, text: "", base: null, session: app.session }, "PUT");
  if (res.status === 409) { notice(`${name} exists already: pick it from the list`); return; }
  if (!res.ok) { notice((await res.json()).error); return; }
  await listFiles();
  await openFile(name);
}

function loadText(text, version) {
  app.version = version;
  app.saved = text;
  app.check = null; app.model = null; app.activeStep = null; app.anim = null; app.targetChosen = false;
  editor.setText(text);
  updateTitle();
  changed(text);
}

async function openFile(path) {
  const res = await api("/api/file?path=" + encodeURIComponent(path), null, "GET");
  const body = await res.json();
  if (!res.ok) { notice(body.error); return; }
  app.file = path;
  $("file").value = path;
  ws.send(JSON.stringify({ type: "watch", path }));
  const u = new URL(location.href);
  u.searchParams.set("file", path);
  history.replaceState(null, "", u);
  loadText(body.text, body.version);
}

// ---- tabs
function showTab(name) {
  for (const b of $("tabs").querySelectorAll("button")) b.classList.toggle("active", b.dataset.tab === name);
  for (const p of document.querySelectorAll(".pane")) p.hidden = p.id !== "pane-" + name;
  $("drawing").hidden = name === "simulate" || name === "table";
  $("pane-" + name).classList.toggle("tall", name === "simulate" || name === "table");
  if (name === "draw" || name === "animate" || name === "checks") setTimeout(() => drawing.fit(), 0);
}

// ---- start
let drawing;
async function main() {
  const syntax = await (await api("/api/syntax", null, "GET")).json();
  editor = new Editor($("editor"), makeTokenizer(syntax), changed);
  app.editor = editor;
  drawing = new Drawing($("drawing"), $("svg-host"));
  app.drawing = drawing;
  drawing.message("the drawing of the chosen target appears here");
  await connect();
  const sim = new Simulator({ send, handlers, text: () => editor.text, status });
  app.sim = sim;
  $("tabs").addEventListener("click", (e) => { if (e.target.dataset.tab) showTab(e.target.dataset.tab); });
  for (const id of ["draw-target", "anim-target", "table-target"]) $(id).addEventListener("change", (e) => setTarget(e.target.value));
  $("draw-view").addEventListener("change", (e) => { app.view = e.target.value; app.viewAuto = false; drawModel(); });
  $("zoom-in").onclick = () => drawing.zoom(1.25);
  $("zoom-out").onclick = () => drawing.zoom(0.8);
  $("zoom-fit").onclick = () => drawing.fit(0);
  $("anim-back").onclick = () => { if (app.anim?.path.length) animate("back"); };
  $("anim-reset").onclick = () => { if (app.anim) animate("reset"); };
  $("anim-replay").addEventListener("change", (e) => replayCounterexample(e.target.value));
  $("save").onclick = () => save();
  $("new").onclick = () => newFile();
  $("format").onclick = () => format();
  $("download").onclick = () => downloadController();
  $("file").addEventListener("change", (e) => {
    if (editor.text !== app.saved && !confirm("Discard the unsaved changes?")) { $("file").value = app.file; return; }
    openFile(e.target.value);
  });
  document.addEventListener("keydown", (e) => {
    if ((e.ctrlKey || e.metaKey) && e.key === "s") { e.preventDefault(); save(); }
    if ((e.ctrlKey || e.metaKey) && e.shiftKey && e.key.toLowerCase() === "f") { e.preventDefault(); format(); }
  });
  window.addEventListener("beforeunload", (e) => { if (editor.text !== app.saved) e.preventDefault(); });
  const list = await listFiles();
  const first = params.get("file") || list.initial || list.files[0];
  if (first) await openFile(first);
  else { editor.setText(""); status("no spec files in this folder: New… makes one"); }
  const origModel = handlers.model;
  handlers.model = async (m) => { await origModel(m); if (app.onModel) { const f = app.onModel; app.onModel = null; f(); } };
  document.body.dataset.ready = "1";
}

main().catch((e) => status("the page failed to start: " + e));
