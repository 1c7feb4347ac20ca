// The page of `vcbr serve`: vanilla JS over the JSON API (docs/serve.md). Images and figures
// are fetched with the token and shown as blob URLs, since an <img src> cannot send a header.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { retrieval: null, blobs: [] };

function token() {
  return $("token").value || localStorage.getItem("vcbr-token") || "";
}

async function api(path, options = {}) {
  const headers = Object.assign({}, options.headers || {});
  const t = token();
  if (t) headers["Authorization"] = "Bearer " + t;
  const response = await fetch(path, Object.assign({}, options, { headers }));
  if (!response.ok) {
    let detail = response.statusText;
    try { detail = (await response.json()).detail; } catch (e) { /* not JSON */ }
    throw new Error(`${response.status}: ${detail}`);
  }
  return response;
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
  } catch (e) { status(e.message, true); }
});

$("token").addEventListener("change", () => {
  localStorage.setItem("vcbr-token", $("token").value);
  load();
});

async function load() {
  try {
    const info = await (await api("/info")).json();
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
  } catch (e) { status(e.message, true); }
}

function fmt(x) { return Number(x).toFixed(3); }

async function show(r) {
  state.retrieval = r;
  $("result").hidden = false;
  $("result-label").textContent = r.abstained ? "abstained" : r.label;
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
  $("notes").textContent = r.diagnostics.join(" ");
  $("figures").replaceChildren();
  if (!$("retain-label").value && r.label) $("retain-label").value = r.label;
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
  } catch (e) { status(e.message, true); }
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
  } catch (e) { status(e.message, true); }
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
  } catch (e) { status(e.message, true); }
});

if (localStorage.getItem("vcbr-token")) $("token").value = localStorage.getItem("vcbr-token");
load();
