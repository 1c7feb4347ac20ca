// The page of `vcbr serve`: vanilla JS over the JSON API (docs/serve.md). Images and figures
// are fetched with the token and shown as blob URLs, since an <img src> cannot send a header.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { retrieval: null, blobs: [] };

function token() {
  return $("token").value || localStorage.getItem("vcbr-token") || "";
}

const needsToken = document.body.dataset.auth === "yes";

// Thrown on a 401: the page asks for the token (askToken) rather than showing an error.
class TokenNeeded extends Error {}

async function api(path, options = {}) {
  const headers = Object.assign({}, options.headers || {});
  const t = token();
  if (t) headers["Authorization"] = "Bearer " + t;
  const response = await fetch(path, Object.assign({}, options, { headers }));
  if (response.status === 401) throw new TokenNeeded(t ? "wrong" : "missing");
  if (!response.ok) {
    let detail = response.statusText;
    try { detail = (await response.json()).detail; } catch (e) { /* not JSON */ }
    throw new Error(`${response.status}: ${detail}`);
  }
  return response;
}

// Ask for the token: "missing" before anyone typed one, "wrong" when the server refused it.
function askToken(why) {
  const ask = $("token-needed");
  ask.hidden = false;
  ask.textContent = why === "wrong"
    ? "The server refused this token: type the right one in the token field above."
    : "This server needs a token: type it in the token field above (it is kept in this browser).";
  $("library").textContent = "token needed";
  $("token").focus();
}

// An error of a call: the token prompt for a 401, else the one line in the status.
function failed(e) {
  if (e instanceof TokenNeeded) { askToken(e.message); status(""); } else status(e.message, true);
}

async function blobUrl(path) {
  const url = URL.createObjectURL(await (await api(path)).blob());
  state.blobs.push(url);
  return url;
}

function status(text, error = false) {
  $("status").textContent = text;
  $("status").className = error ? "error" : "";
}

function el(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== "") e.textContent = text;
  return e;
}

const chosen = { initial: null, final: null };   // Blob per state

function preview(which, blob) {
  chosen[which] = blob;
  $(which + "-preview").src = URL.createObjectURL(blob);
}

for (const which of ["initial", "final"]) {
  $(which).addEventListener("change", () => {
    if ($(which).files.length) preview(which, $(which).files[0]);
  });
}

$("pick").addEventListener("change", async () => {
  const url = $("pick").value;
  if (!url) return;
  try {
    for (const which of ["initial", "final"]) {
      preview(which, await (await api(`${url}/images/${which}`)).blob());
    }
    status("the images of " + $("pick").selectedOptions[0].textContent);
  } catch (e) { failed(e); }
});

$("token").addEventListener("change", () => {
  localStorage.setItem("vcbr-token", $("token").value);
  load();
});

async function load() {
  if (needsToken && !token()) { askToken("missing"); return; }
  try {
    const info = await (await api("/info")).json();
    $("token-needed").hidden = true;
    $("library").textContent = `${info.library}: ${info.cases} cases`;
    const strategy = $("strategy");
    strategy.length = 1;
    for (const s of info.strategies) strategy.append(el("option", { value: s.name }, s.name));
    const labels = $("labels");
    labels.replaceChildren(...Object.keys(info.labels).map((l) => el("option", { value: l })));
    const cases = await (await api("/cases?limit=1000")).json();
    const pick = $("pick");
    pick.length = 1;
    for (const c of cases.cases) pick.append(el("option", { value: c.url }, `${c.id} (${c.label})`));
    status("");
  } catch (e) { failed(e); }
}

function fmt(x) { return Number(x).toFixed(3); }

async function show(r) {
  state.retrieval = r;
  $("result").hidden = false;
  $("result-label").textContent = r.abstained ? "abstained" : r.label;
  // confidence: null until the memory gives one (Retrieval.confidence, issue 27)
  $("confidence").hidden = r.confidence === null || r.confidence === undefined;
  $("confidence").textContent = $("confidence").hidden ? "" : `confidence ${fmt(r.confidence)}`;
  $("abstained").hidden = !r.abstained;
  $("abstained").textContent = r.abstained ? r.abstain_reason + " (the rows below are the nearest cases, not an answer)" : "";
  const names = r.candidates.length ? Object.keys(r.candidates[0].scores) : [];
  const head = el("tr");
  for (const h of ["rank", "case", "label", "score", ...names, "S_i", "S_f"]) {
    head.append(el("th", { class: ["case", "label"].includes(h) ? "text" : "" }, h));
  }
  $("candidates").tHead.replaceChildren(head);
  const body = $("candidates").tBodies[0];
  body.replaceChildren();
  for (const c of r.candidates) {
    const row = el("tr", { "data-label": c.label, "data-id": c.id });
    row.append(el("td", {}, c.rank), el("td", { class: "text" }, c.id), el("td", { class: "text label" }, c.label),
      el("td", {}, fmt(c.score)), ...names.map((n) => el("td", { "data-strategy": n }, fmt(c.scores[n]))));
    for (const which of ["initial", "final"]) {
      const cell = el("td");
      const img = el("img", { alt: `${c.id} ${which}` });
      cell.append(img);
      row.append(cell);
      blobUrl(c.images[which]).then((u) => { img.src = u; }).catch(() => {});
    }
    body.append(row);
  }
  showStrategies(r);
  $("notes").textContent = r.diagnostics.join(" ");
  $("figures").replaceChildren();
  if (!$("retain-label").value && r.label) $("retain-label").value = r.label;
}

// Per strategy: its weight in the combination and its own top case, with its score and its
// rank in the combined answer ("-" when it is not among the k).
function showStrategies(r) {
  const body = $("strategies").tBodies[0];
  body.replaceChildren();
  for (const s of r.strategies) {
    const b = s.best;
    const row = el("tr", { "data-strategy": s.name, "data-best": b ? b.id : "" });
    row.append(el("td", { class: "text" }, s.name), el("td", { class: "weight" }, s.weight === null ? "-" : fmt(s.weight)),
      el("td", { class: "text best" }, b ? b.id : "-"), el("td", { class: "text label" }, b ? b.label : "-"),
      el("td", { class: "score" }, b ? fmt(b.score) : "-"), el("td", { class: "rank" }, b && b.rank !== null ? b.rank : "-"));
    body.append(row);
  }
}

$("retrieve").addEventListener("click", async () => {
  if (!chosen.initial || !chosen.final) { status("choose both images first", true); return; }
  const form = new FormData();
  form.append("initial", chosen.initial, "initial.png");
  form.append("final", chosen.final, "final.png");
  form.append("k", $("k").value || "3");
  if ($("strategy").value) form.append("strategy", $("strategy").value);
  status("retrieving…");
  try {
    const r = await (await api("/retrieve", { method: "POST", body: form })).json();
    await show(r);
    status(`retrieval ${r.retrieval_id}`);
  } catch (e) { failed(e); }
});

$("explain").addEventListener("click", async () => {
  if (!state.retrieval) return;
  status("drawing the explanation…");
  try {
    const ex = await (await api(`/retrievals/${state.retrieval.retrieval_id}/explain`)).json();
    const box = $("figures");
    box.replaceChildren();
    for (const f of ex.figures) {
      const fig = el("figure", { "data-name": f.name });
      const img = el("img", { alt: f.name });
      fig.append(img, el("figcaption", {}, f.caption));
      box.append(fig);
      img.src = await blobUrl(f.url);
    }
    status(`why ${ex.case_id}: ${ex.figures.length} figures`);
  } catch (e) { failed(e); }
});

$("retain").addEventListener("click", async () => {
  if (!state.retrieval) return;
  const label = $("retain-label").value.trim();
  if (!label) { status("give the target's label", true); return; }
  const id = $("retain-id").value.trim() || `retained/${state.retrieval.retrieval_id}`;
  try {
    const out = await (await api("/revise", {
      method: "POST", headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ retrieval_id: state.retrieval.retrieval_id, label, retain_as: id }),
    })).json();
    status(`retained ${out.retained.id} (${out.retained.label}); the retrieval was ${out.correct ? "right" : "wrong"}`);
    load();
  } catch (e) { failed(e); }
});

if (localStorage.getItem("vcbr-token")) $("token").value = localStorage.getItem("vcbr-token");
load();
