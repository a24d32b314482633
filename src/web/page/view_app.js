// FuseLab view: plays back a finished run folder (docs/teach.md, "Viewing a run folder"). It reads
// /folder.json (what the folder holds and the worlds' geometry, built by the server) and the folder's
// own files under /files/ (CSV and JSON, with the token's cookie), and draws them with view.js.

import { View, wrapAngle } from './view.js';

const $ = (id) => document.getElementById(id);
const FILES = '/files/';

const app = {
  index: null,
  track: null,     // {id, label, geometry, times, poses, ranges, vectors, behaviors, colors, goal}
  t: 0,
  playing: false,
  lastFrame: null,
};
const view = new View($('world'));
window.fuselabView = Object.freeze({ pose: null, t_s: 0, run: null });

function setState(s) {
  document.body.dataset.state = s;
  $('state-label').textContent = s;
  $('play').disabled = !app.track || s === 'playing' || s === 'loading';
  $('pause').disabled = s !== 'playing';
}

function showError(text) {
  $('error').hidden = false;
  $('error').textContent = text;
  setState('error');
}

async function fetchText(path) {
  const r = await fetch(path, { credentials: 'same-origin', cache: 'no-store' });
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.text();
}
const fetchJson = async (path) => JSON.parse(await fetchText(path));

/** CSV text → {header: [...], rows: [[cells]]} (plain fields, one header line; docs/formats.md). */
export function parseCsv(text) {
  const lines = text.split('\n').filter((l) => l.length);
  return { header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',')) };
}
const num = (s) => (s === '' || s === undefined ? NaN : Number(s));

/** The index of the last time ≤ t (0 before the first). */
function rowAt(times, t) {
  let lo = 0, hi = times.length - 1;
  if (!(hi >= 0)) return -1;
  if (t < times[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
  }
  return lo;
}

function poseAt(track, t) {
  const i = rowAt(track.times, t);
  if (i < 0) return null;
  if (!track.interpolate || i >= track.times.length - 1) return track.poses[i];
  const t0 = track.times[i], t1 = track.times[i + 1], a = Math.min(1, Math.max(0, (t - t0) / (t1 - t0)));
  const p = track.poses[i], q = track.poses[i + 1];
  if (a === 0) return p;
  return [p[0] + (q[0] - p[0]) * a, p[1] + (q[1] - p[1]) * a, p[2] + wrapAngle(q[2] - p[2]) * a];
}

function experimentOf(name) {
  const ex = (app.index && app.index.experiments) || {};
  if (name && ex[name]) return ex[name];
  const keys = Object.keys(ex);
  return keys.length ? ex[keys[0]] : null;
}

// ---- loading a demonstration ----

async function loadDemo(run) {
  const ex = experimentOf(run.experiment);
  // no fused vector is drawn (the files keep the behaviors' vectors, not the weights that ran)
  const colors = ex && ex.colors ? Object.fromEntries(Object.entries(ex.colors).filter(([k]) => k !== 'fused')) : null;
  const label = run.experiment && run.demo ? `${run.experiment} ${run.demo} rep ${run.rep} (demonstration)` : run.id;
  const track = { id: run.id, label, geometry: ex ? ex.world : null, interpolate: false,
    behaviors: ex ? ex.behaviors : [], colors, times: [], poses: [], vectors: null, ranges: null };
  let recording = null;
  if (run.recording) recording = parseCsv(await fetchText(FILES + run.recording));
  if (run.recording_json) {
    try {
      const j = await fetchJson(FILES + run.recording_json);
      if (Array.isArray(j.behaviors)) track.behaviors = j.behaviors;
    } catch (e) { /* the behaviors of the experiment stay */ }
  }
  const poseSource = run.trajectory ? parseCsv(await fetchText(FILES + run.trajectory)) : recording;
  const h = poseSource.header, it = h.indexOf('t_s'), ix = h.indexOf('x_m'), iy = h.indexOf('y_m'), iw = h.indexOf('yaw_rad');
  for (const r of poseSource.rows) { track.times.push(num(r[it])); track.poses.push([num(r[ix]), num(r[iy]), num(r[iw])]); }
  if (recording) {
    const rh = recording.header, rt = rh.indexOf('t_s');
    const cols = track.behaviors.map((b) => [b, rh.indexOf(b + '_x'), rh.indexOf(b + '_y')]).filter(([, a, b]) => a >= 0 && b >= 0);
    track.vectorTimes = recording.rows.map((r) => num(r[rt]));
    track.vectors = recording.rows.map((r) => Object.fromEntries(cols.map(([b, a, c]) => [b, [num(r[a]), num(r[c])]])));
  }
  if (run.perception) {
    try {
      const p = parseCsv(await fetchText(FILES + run.perception));
      const cols = p.header.map((n, i) => [n, i]).filter(([n]) => /^(laser_)?range_?\d+(_m)?$/.test(n) || /^r\d+$/.test(n)).map(([, i]) => i);
      const pt = p.header.indexOf('t_s');
      if (cols.length && pt >= 0) {
        track.rangeTimes = p.rows.map((r) => num(r[pt]));
        track.ranges = p.rows.map((r) => cols.map((i) => num(r[i])));
      }
    } catch (e) { /* no laser drawn */ }
  }
  if (!track.colors && track.behaviors.length) track.colors = null;
  track.duration = track.times.length ? track.times[track.times.length - 1] : 0;
  track.step = 0.1;
  return track;
}

// ---- loading a validation run (a unit's path_m) ----

async function loadValidation(cell) {
  const { scenario, demo, rep, method, start } = cell;
  const unitPath = (app.index.units || []).find((u) => u === `units/${scenario}_${demo}_rep${rep}.json`);
  if (!unitPath) throw new Error(`no unit file units/${scenario}_${demo}_rep${rep}.json in this folder`);
  const unit = await fetchJson(FILES + unitPath);
  const v = (unit.validations || []).find((x) => x.method === method && x.start === start);
  if (!v) throw new Error(`${unitPath} has no validation of ${method} from ${start}`);
  if (!Array.isArray(v.path_m)) return { nopath: true, method };
  if (!v.path_m.length) return { nopath: true, method, empty: true };
  const ex = experimentOf(scenario);
  const track = { id: `${scenario}/${demo}/rep${rep}/${method}/${start}`, geometry: ex ? ex.validation_world : null,
    goal: ex && ex.goals ? ex.goals[start] || null : null,
    interpolate: true, behaviors: [], colors: null, times: [], poses: [], path: v.path_m,
    label: `${scenario} ${demo} rep ${rep} · ${method} from ${start}: expected ${v.expected || '–'}, observed ${v.observed}` };
  const pts = v.path_m, n = pts.length;
  // every 5th control tick (0.5 s) and the run's last sample (its time: the outcome's duration)
  const last = v.outcome && Number.isFinite(v.outcome.duration_s) ? v.outcome.duration_s : (n - 1) * 0.5;
  for (let i = 0; i < n; i++) {
    const t = i === n - 1 && n > 1 ? Math.max(last, (n - 2) * 0.5) : i * 0.5;
    const j = Math.min(i + 1, n - 1), k = j === i ? Math.max(0, i - 1) : i;
    const yaw = j !== k ? Math.atan2(pts[j][1] - pts[k][1], pts[j][0] - pts[k][0]) : 0;
    track.times.push(t);
    track.poses.push([pts[i][0], pts[i][1], yaw]);
  }
  // the final heading: the last segment's
  if (n > 1) track.poses[n - 1][2] = track.poses[n - 2][2];
  track.duration = track.times[n - 1];
  track.step = 0.1;
  return track;
}

// ---- playback ----

function setTrack(track) {
  app.track = track;
  app.playing = false;
  const s = $('time');
  s.min = '0';
  s.max = String(track.duration);
  s.step = String(track.step);
  s.disabled = false;
  $('run-label').hidden = false;
  $('run-label').textContent = track.label;
  seek(0);
  setState('paused');
}

function seek(t) {
  const tr = app.track;
  if (!tr) return;
  app.t = Math.min(Math.max(0, t), tr.duration);
  $('time').value = String(app.t);
  draw();
}

function stateAt(tr, t) {
  const st = {};
  if (tr.vectors) { const i = rowAt(tr.vectorTimes, t); if (i >= 0) st.vectors = tr.vectors[i]; }
  if (tr.ranges) { const i = rowAt(tr.rangeTimes, t); if (i >= 0) st.ranges = tr.ranges[i]; }
  return st;
}

function draw() {
  const tr = app.track;
  view.resize();
  if (!tr) { view.draw({ geometry: experimentOf(null) ? experimentOf(null).world : null }); return; }
  const pose = poseAt(tr, app.t);
  const i = rowAt(tr.times, app.t);
  const trail = tr.interpolate ? [...tr.poses.slice(0, i + 1), pose] : tr.poses.slice(0, i + 1);
  view.draw({ geometry: tr.geometry, goal: tr.goal || null, pose, state: stateAt(tr, app.t), trail, demoTrail: tr.poses,
    colors: tr.vectors ? tr.colors : null, behaviors: tr.behaviors });
  window.fuselabView = Object.freeze({ pose: pose ? [...pose] : null, t_s: app.t, run: tr.id });
  const el = $('pose');
  el.dataset.x = pose ? String(pose[0]) : '';
  el.dataset.y = pose ? String(pose[1]) : '';
  el.dataset.yaw = pose ? String(pose[2]) : '';
  el.dataset.t = String(app.t);
  el.textContent = pose ? `x ${pose[0].toFixed(3)} m, y ${pose[1].toFixed(3)} m, yaw ${(pose[2] * 180 / Math.PI).toFixed(1)}°` : '–';
  $('time-label').textContent = `${app.t.toFixed(1)} / ${tr.duration.toFixed(1)} s`;
}

function frame(now) {
  if (app.playing && app.track) {
    const dt = app.lastFrame === null ? 0 : (now - app.lastFrame) / 1000;
    app.lastFrame = now;
    const t = app.t + dt * Number($('speed').value);
    if (t >= app.track.duration) { seek(app.track.duration); app.playing = false; setState('paused'); }
    else seek(t);
  } else {
    app.lastFrame = null;
  }
  requestAnimationFrame(frame);
}

function play() {
  if (!app.track) return;
  if (app.t >= app.track.duration) seek(0);
  app.playing = true;
  app.lastFrame = null;
  setState('playing');
}
function pause() { app.playing = false; setState('paused'); draw(); }

async function choose(what, loader, element) {
  for (const e of document.querySelectorAll('.current')) e.classList.remove('current');
  if (element) element.classList.add('current');
  $('error').hidden = true;
  $('message').textContent = '';
  app.playing = false;
  setState('loading');
  try {
    const track = await loader(what);
    if (track.nopath) {
      $('message').textContent = track.empty
        ? 'this validation run has no path (its method gave no weights)'
        : `only the default method's validations keep a path (units/*.json path_m); ${track.method} is not it`;
      setState(app.track ? 'paused' : 'ready');
      return;
    }
    setTrack(track);
  } catch (e) {
    showError(String(e.message || e));
  }
}

// ---- the folder's lists ----

function listRuns(runs) {
  const ul = $('runs');
  ul.textContent = '';
  for (const r of runs) {
    const li = document.createElement('li');
    li.dataset.run = r.id;
    li.textContent = r.demo ? `${r.experiment} ${r.demo} rep ${r.rep}`
      : `${r.id === '.' ? 'this folder' : r.id}${r.experiment && !r.experiment.startsWith('world:') ? ` (${r.experiment})` : ''}`;
    li.addEventListener('click', () => choose(r, loadDemo, li));
    ul.appendChild(li);
  }
  if (!runs.length) { const li = document.createElement('li'); li.textContent = 'none in this folder'; ul.appendChild(li); }
}

async function listMatrix() {
  if (!app.index.validation) return;
  const csv = parseCsv(await fetchText(FILES + app.index.validation));
  const h = csv.header, col = (n) => h.indexOf(n);
  const [cs, cd, cr, cm, cst, ce, co, cu] = ['scenario', 'demo', 'rep', 'method', 'start', 'expected', 'observed', 'success'].map(col);
  const starts = {}, rows = new Map();
  for (const r of csv.rows) {
    (starts[r[cs]] = starts[r[cs]] || []).includes(r[cst]) || starts[r[cs]].push(r[cst]);
    const key = [r[cs], r[cd], r[cr], r[cm]].join('|');
    if (!rows.has(key)) rows.set(key, { scenario: r[cs], demo: r[cd], rep: r[cr], method: r[cm], cells: {} });
    rows.get(key).cells[r[cst]] = { expected: r[ce], observed: r[co], success: r[cu] === '1' };
  }
  const table = $('matrix'), head = table.tHead, body = table.tBodies[0];
  let scenario = null;
  for (const row of rows.values()) {
    if (row.scenario !== scenario) {
      scenario = row.scenario;
      const tr = document.createElement('tr');
      tr.className = 'scenario';
      for (const t of [scenario, 'method', ...starts[scenario]]) {
        const th = document.createElement('th'); th.textContent = t; tr.appendChild(th);
      }
      (head.rows.length ? body : head).appendChild(tr);
    }
    const tr = document.createElement('tr');
    for (const t of [`${row.demo} rep ${row.rep}`, row.method]) { const td = document.createElement('td'); td.textContent = t; tr.appendChild(td); }
    for (const st of starts[scenario]) {
      const td = document.createElement('td'), c = row.cells[st];
      if (c) {
        const def = experimentOf(row.scenario);
        const keeps = def && def.default_method === row.method;
        td.className = `cell ${c.success ? 'ok' : 'bad'}${keeps ? '' : ' nopath'}`;
        Object.assign(td.dataset, { scenario: row.scenario, demo: row.demo, rep: row.rep, method: row.method, start: st });
        td.textContent = c.observed;
        td.title = `expected ${c.expected || '–'}, observed ${c.observed}${keeps ? '' : ' (no path kept: not the default method)'}`;
        td.addEventListener('click', () => choose({ ...td.dataset }, loadValidation, td));
      }
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
  table.hidden = false;
  $('matrix-title').hidden = false;
  const defaults = Object.entries(app.index.experiments || {}).filter(([, x]) => x.default_method)
    .map(([n, x]) => `${n}: ${x.default_method}`);
  $('matrix-note').hidden = false;
  $('matrix-note').textContent = 'Click a cell to play its run. Only the default method\'s validations keep a path' +
    (defaults.length ? ` (${defaults.join(', ')})` : '') + '; the others (in italics) show their outcome only.';
}

async function main() {
  $('play').addEventListener('click', play);
  $('pause').addEventListener('click', pause);
  $('time').addEventListener('input', () => { seek(Number($('time').value)); });
  $('follow').addEventListener('change', () => { view.follow = $('follow').checked; draw(); });
  window.addEventListener('resize', draw);
  try {
    app.index = await fetchJson('/folder.json');
    $('what').textContent = app.index.kind;
    listRuns(app.index.runs || []);
    await listMatrix();
    draw();
    setState('ready');
    requestAnimationFrame(frame);
    if ((app.index.runs || []).length === 1 && !app.index.validation) {
      const li = document.querySelector('#runs li');
      await choose(app.index.runs[0], loadDemo, li);
    }
  } catch (e) {
    showError(String(e.message || e));
  }
}

main();
