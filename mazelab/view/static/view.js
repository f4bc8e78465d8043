// The mazelab run view: one page for a live run and for a replay of a run folder.
// Records arrive by server-sent events from /api/events; the page folds them into a state
// and draws it in SVG. Nothing here talks back to the run.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const DIRS = [[-1, 0], [0, 1], [1, 0], [0, -1]]; // N, E, S, W as (row, col) steps
const page = {
  snapshot: null, records: [], learner: null, link: {}, status: {},
  replay: false, position: 0, playing: false, trialStarts: [0], drawPending: false,
};

function el(name, attrs, parent) {
  const node = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

// -- folding records into what is shown -------------------------------------------------
function fold(records, upTo, goals) {
  const s = {
    visited: new Set(), believed: null, seen: null, corrections: [], actions: [], epsilon: null,
    refused: 0, collisions: 0, interventions: 0, trial: 1, done: 0, steps: 0,
  };
  const isGoal = (c) => goals.some((g) => g[0] === c[0] && g[1] === c[1]);
  let pendingReturn = null;
  for (let i = 0; i < upTo; i++) {
    const r = records[i];
    if (r.kind === "intent") {
      s.visited.add(r.cell.join(",")); s.believed = r.cell; s.epsilon = r.epsilon; s.trial = r.trial;
    } else if (r.kind === "result") {
      s.visited.add(r.cell.join(",")); s.believed = r.cell; s.steps += 1;
      if (r.seen) s.seen = r.seen;
      if (r.outcome === "BLOCKED") s.refused += 1;
      if (r.outcome === "BUMPED") s.collisions += 1;
      s.actions[r.trial - 1] = r.step;
      if (isGoal(r.cell)) s.done = Math.max(s.done, r.trial);
    } else if (r.kind === "correction") {
      s.corrections.push(r.cell);
    } else if (r.kind === "return") {
      // each move of the walk back starts where the camera has just confirmed the robot
      pendingReturn = r; s.seen = r.cell;
    } else if (r.kind === "return_result" && pendingReturn) {
      if (r.outcome === "MOVED") {
        // the camera looks next; a correction is logged if it sees the robot elsewhere
        const [dr, dc] = DIRS["NESW".indexOf(pendingReturn.move)];
        s.believed = [pendingReturn.cell[0] + dr, pendingReturn.cell[1] + dc];
        s.seen = s.believed;
      }
      pendingReturn = null;
    } else if (r.kind === "recentre_needed") {
      // the camera has just seen the robot off its centre here (after a walk back's move
      // that timed out in the next cell, since 0.21.0, this is the first record to say so)
      s.seen = r.cell; s.believed = r.cell;
    } else if (r.kind === "intervention") {
      s.interventions += 1;
    }
  }
  return s;
}

// -- drawing -----------------------------------------------------------------------------
function drawMaze(state) {
  const m = page.snapshot.maze;
  const svg = document.getElementById("maze");
  svg.setAttribute("viewBox", `0 0 ${m.cols} ${m.rows}`);
  svg.replaceChildren();
  const blocked = new Set(m.obstacles.map((c) => c.join(",")));
  const goals = new Set(m.goals.map((c) => c.join(",")));
  for (let r = 0; r < m.rows; r++) {
    for (let c = 0; c < m.cols; c++) {
      const key = `${r},${c}`;
      let cls = "cell";
      if (blocked.has(key)) cls += " obstacle";
      else if (goals.has(key)) cls += " goal";
      else if (state.visited.has(key)) cls += " visited";
      el("rect", { x: c, y: r, width: 1, height: 1, class: cls, "data-cell": key }, svg);
    }
  }
  drawArrows(svg, blocked, goals);
  for (const [r, c] of state.corrections) {
    el("circle", { cx: c + 0.2, cy: r + 0.2, r: 0.1, class: "correction", "data-cell": `${r},${c}` }, svg);
  }
  if (state.believed) {
    const [r, c] = state.believed;
    el("circle", { cx: c + 0.5, cy: r + 0.5, r: 0.28, class: "believed", id: "believed", "data-cell": `${r},${c}` }, svg);
  }
  if (state.seen) {
    const [r, c] = state.seen;
    el("rect", { x: c + 0.1, y: r + 0.1, width: 0.8, height: 0.8, class: "seen", id: "seen", "data-cell": `${r},${c}` }, svg);
  }
  // last, so that no marker hides them
  for (const [label, [r, c]] of [["S", m.start], ...m.goals.map((g) => ["G", g])]) {
    const t = el("text", { x: c + 0.08, y: r + 0.3, "font-size": 0.26, "font-weight": "bold", class: "cell-label" }, svg);
    t.textContent = label;
  }
}

function drawArrows(svg, blocked, goals) {
  const learner = page.learner;
  if (!learner) return;
  const m = page.snapshot.maze;
  const values = learner.value.filter((v, i) => !blocked.has(`${Math.floor(i / m.cols)},${i % m.cols}`));
  const lo = Math.min(...values), hi = Math.max(...values);
  learner.action.forEach((a, i) => {
    const r = Math.floor(i / m.cols), c = i % m.cols, key = `${r},${c}`;
    if (blocked.has(key) || goals.has(key)) return;
    const [dr, dc] = DIRS[a];
    const x = c + 0.5, y = r + 0.5, x2 = x + dc * 0.32, y2 = y + dr * 0.32;
    const shade = hi > lo ? 0.25 + 0.75 * (learner.value[i] - lo) / (hi - lo) : 0.6;
    const head = `M ${x2 - dr * 0.1 - dc * 0.12} ${y2 + dc * 0.1 - dr * 0.12} L ${x2} ${y2} ` +
      `L ${x2 + dr * 0.1 - dc * 0.12} ${y2 - dc * 0.1 - dr * 0.12}`;
    el("path", {
      d: `M ${x - dc * 0.25} ${y - dr * 0.25} L ${x2} ${y2} ${head}`, class: "arrow",
      "stroke-opacity": shade.toFixed(2), "data-cell": key, "data-action": a,
    }, svg);
  });
}

function drawChart(state) {
  const svg = document.getElementById("chart");
  const W = 900, H = 220, left = 50, bottom = 30, n = Math.max(page.snapshot.run.trials, 1);
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  svg.replaceChildren();
  const shortest = page.snapshot.maze.shortest_path;
  const top = Math.max(shortest, ...state.actions.filter((v) => v !== undefined), 1);
  const x = (k) => left + (W - left - 20) * (n === 1 ? 0.5 : k / (n - 1));
  const y = (v) => H - bottom - (H - bottom - 15) * v / top;
  el("line", { x1: left, y1: H - bottom, x2: W - 10, y2: H - bottom, stroke: "#666" }, svg);
  el("line", { x1: left, y1: 10, x2: left, y2: H - bottom, stroke: "#666" }, svg);
  el("line", { x1: left, y1: y(shortest), x2: W - 10, y2: y(shortest), stroke: "#2a9d2a", "stroke-dasharray": "6 4" }, svg);
  const label = el("text", { x: W - 12, y: y(shortest) - 4, "text-anchor": "end", "font-size": 12, fill: "#2a9d2a" }, svg);
  label.textContent = `shortest path ${shortest}`;
  for (const v of [0, top]) {
    const t = el("text", { x: left - 6, y: y(v) + 4, "text-anchor": "end", "font-size": 12 }, svg);
    t.textContent = v;
  }
  const points = state.actions.map((v, k) => (v === undefined ? null : `${x(k)},${y(v)}`)).filter(Boolean);
  if (points.length) el("polyline", { points: points.join(" "), fill: "none", stroke: "#1f5fa8", "stroke-width": 2, id: "actions-line" }, svg);
  state.actions.forEach((v, k) => {
    if (v !== undefined) el("circle", { cx: x(k), cy: y(v), r: 3, fill: "#1f5fa8", "data-trial": k + 1, "data-actions": v }, svg);
  });
  const t = el("text", { x: (W + left) / 2, y: H - 6, "text-anchor": "middle", "font-size": 12 }, svg);
  t.textContent = `trial (1–${n})`;
}

function drawStats(state) {
  const link = page.link || {};
  const rows = [
    ["learner", `${page.snapshot.run.learner} on ${page.snapshot.run.backend}, seed ${page.snapshot.run.seed}`],
    ["actions", `${state.steps}`], ["ε", state.epsilon === null ? "–" : state.epsilon.toFixed(2)],
    ["corrections", state.corrections.length], ["refused moves (IR)", state.refused],
    ["collisions (bumper)", state.collisions], ["interventions", state.interventions],
    ["link frames sent / received", `${link.frames_sent ?? "–"} / ${link.frames_received ?? "–"}`],
    ["link retries", link.retries ?? "–"], ["CRC errors", link.crc_errors ?? "–"],
  ];
  // what the summary line names only when it happened: a lossy radio's repairs, an echo
  if (link.repaired) rows.push(["frames repaired (a byte lost)", link.repaired]);
  if (link.echoes) rows.push(["own frames heard back (the radio echoes)", link.echoes]);
  const summary = page.snapshot.summary;
  if (summary && summary.servo_trim) rows.push(["the robot at the end", summary.servo_trim]);
  const body = document.querySelector("#stats tbody");
  body.replaceChildren(...rows.map(([k, v]) => {
    const tr = document.createElement("tr");
    tr.innerHTML = "<td></td><td></td>";
    tr.children[0].textContent = k; tr.children[1].textContent = v;
    return tr;
  }));
}

function draw() {
  page.drawPending = false;
  if (!page.snapshot || !page.snapshot.maze) return;
  const upTo = page.replay ? page.position : page.records.length;
  const state = fold(page.records, upTo, page.snapshot.maze.goals);
  const n = page.snapshot.run.trials;
  const trial = document.getElementById("trial");
  const done = Math.min(state.done, n);
  trial.textContent = done >= n ? `trial ${n} of ${n}` : `trial ${Math.min(done + 1, n)} of ${n}`;
  trial.dataset.done = done;
  drawMaze(state); drawChart(state); drawStats(state);
}

function schedule() {
  if (!page.drawPending) { page.drawPending = true; requestAnimationFrame(draw); }
}

// -- status, camera, replay --------------------------------------------------------------
function showStatus(status) {
  page.status = status;
  const node = document.getElementById("status");
  node.textContent = status.status; node.className = `status ${status.status}`;
  const reason = document.getElementById("reason");
  reason.hidden = !status.reason; reason.textContent = status.reason || "";
  const img = document.getElementById("camera"), note = document.getElementById("camera-note");
  if (status.frame) {
    img.src = `/api/frame.jpg?n=${status.frame}`; img.hidden = false;
    note.textContent = `camera frame ${status.frame}: the calibrated grid and the detection`;
  } else if (!status.live) {
    note.textContent = "no camera frame: a replay shows the step log (frames are shown live only)";
  }
}

function startReplay() {
  page.replay = true;
  page.trialStarts = [0];
  page.records.forEach((r, i) => {
    if (r.kind === "intent" && r.trial > page.trialStarts.length) page.trialStarts.push(i);
  });
  const slider = document.getElementById("slider");
  slider.max = page.trialStarts.length; slider.value = slider.max;
  document.getElementById("slider-value").textContent = slider.value;
  page.position = page.records.length;
  document.getElementById("replay").hidden = false;
  schedule();
}

function seekTrial(k) {
  const starts = page.trialStarts;
  page.position = k >= starts.length ? page.records.length : starts[k];
  document.getElementById("slider-value").textContent = k;
  schedule();
}

function tick() {
  if (!page.playing) return;
  const speed = Number(document.getElementById("speed").value);
  page.position = Math.min(page.records.length, page.position + speed);
  const k = page.trialStarts.filter((s) => s <= page.position).length;
  const slider = document.getElementById("slider");
  slider.value = page.position >= page.records.length ? slider.max : Math.max(k - 1, 0);
  document.getElementById("slider-value").textContent = slider.value;
  if (page.position >= page.records.length) togglePlay(false);
  schedule();
  if (page.playing) setTimeout(tick, 50);
}

function togglePlay(on) {
  page.playing = on;
  document.getElementById("play").textContent = on ? "pause" : "play";
  if (on) {
    if (page.position >= page.records.length) page.position = 0;
    tick();
  }
}

// -- wiring --------------------------------------------------------------------------------
function takeSnapshot(snapshot) {
  page.snapshot = snapshot;
  if (snapshot.learner) page.learner = snapshot.learner;
  if (snapshot.link) page.link = snapshot.link;
  document.getElementById("title").textContent = `mazelab · ${snapshot.folder || "starting"}`;
  schedule();
}

async function main() {
  takeSnapshot(await (await fetch("/api/snapshot")).json());
  showStatus(page.snapshot);
  document.getElementById("slider").addEventListener("input", (e) => seekTrial(Number(e.target.value)));
  document.getElementById("play").addEventListener("click", () => togglePlay(!page.playing));
  const events = new EventSource("/api/events?offset=0");
  events.addEventListener("records", (e) => {
    page.records.push(...JSON.parse(e.data).records);
    if (!page.snapshot.maze) fetch("/api/snapshot").then((r) => r.json()).then(takeSnapshot);
    schedule();
  });
  events.addEventListener("learner", (e) => {
    const data = JSON.parse(e.data);
    page.learner = data.learner; page.link = data.link; schedule();
  });
  events.addEventListener("status", (e) => showStatus(JSON.parse(e.data)));
  events.addEventListener("end", (e) => {
    events.close();
    const data = JSON.parse(e.data);
    page.link = data.link || page.link;
    fetch("/api/snapshot").then((r) => r.json()).then((s) => {
      takeSnapshot(s);
      startReplay();
      document.body.dataset.ended = "1";
    });
  });
  schedule();
}

main();
