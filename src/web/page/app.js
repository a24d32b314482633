// FuseLab teach: the page a person drives a demonstration from (docs/teach.md).
// One WebSocket to /ws?token=T (T: the page URL's token); JSON text frames both ways.

import { StickInput } from './input.js';
import { View, lerpPose } from './view.js';

const $ = (id) => document.getElementById(id);
const STATES = ['connecting', 'ready', 'driving', 'finished', 'validating', 'done', 'error'];
// which buttons a driver may press in each state (docs/teach.md: discard drops the drive under way;
// again leaves a finished try, its validation or an error for a new drive)
const ENABLED = {
  connecting: [],
  ready: ['start', 'quit'],
  driving: ['finish', 'discard', 'quit'],
  finished: ['again', 'quit'],
  validating: ['again', 'quit'],
  done: ['again', 'quit'],
  error: ['again', 'quit'],
};
const BUTTONS = ['start', 'finish', 'discard', 'again', 'quit'];
const TRAIL_MAX = 20000;

const app = {
  ws: null,
  hello: null,
  geometry: null,      // the world drawn now
  demoGeometry: null,  // the demonstration's world (geometry messages without "world": "validation")
  state: 'connecting',
  role: null,
  prev: null,          // the state message before the last, {msg, at}
  last: null,          // the last state message, {msg, at} (at: performance.now() at receipt)
  trail: [],
  pastRuns: [],        // finished validation runs: {start, points, success}
  demoTrail: null,     // the demonstration's trail, kept (faint) while its validation runs
  validation: null,    // {start, expected, pose} of the run being drawn
  result: null,
  validations: {},     // start → {start, expected, observed, success}
  sent: null,          // the last stick sent
  sentCount: 0,
  stateLog: [],        // {tick, at, stick} of the last states (for latency measurements)
  sendLog: [],         // {at, linear, angular} of the last sticks sent (at: performance.now() when sent)
  frames: [],          // performance.now() of the recent animation frames
  closed: false,
  pending: false,      // a control was sent; the buttons wait for the server's answer
  camera: null,        // {t_s, width, height, count} of the last camera frame
  runOrder: [],        // the validation starts run so far, in order
  runExpected: {},     // start → its expected outcome (validation_begin)
};

const view = new View($('world'));
const input = new StickInput(window, $('touch'), $('touch-knob'));

function setState(s, message) {
  if (!STATES.includes(s)) s = 'error';
  const was = app.state;
  app.state = s;
  document.body.dataset.state = s;
  $('state-label').textContent = s;
  if (message !== undefined) $('message').textContent = message || '';
  if ((s === 'driving' || s === 'ready') && s !== was) {
    app.trail = []; app.pastRuns = []; app.demoTrail = null; app.prev = app.last = null; app.validation = null;
    app.runGoal = undefined;
    app.runOrder = []; app.runExpected = {};
    $('run-label').hidden = true;
    if (app.demoGeometry) app.geometry = app.demoGeometry;
    $('error').hidden = true;
  }
  if (s === 'ready' && was !== 'ready' && was !== 'connecting') clearResults();
  updateButtons();
}

function updateButtons() {
  // a control sent and not answered yet (by a phase or an error): no second press
  const allowed = app.role === 'driver' && !app.pending ? ENABLED[app.state] || [] : [];
  for (const b of BUTTONS) $(b).disabled = !allowed.includes(b) || app.closed;
}

function showError(text) {
  const e = $('error');
  e.hidden = false;
  e.textContent = text;
}

function send(obj) {
  if (app.ws && app.ws.readyState === WebSocket.OPEN) { app.ws.send(JSON.stringify(obj)); return true; }
  return false;
}

function fmt(v, digits, unit) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '–';
  const t = v.toFixed(digits);
  return (Number(t) === 0 ? (0).toFixed(digits) : t) + (unit ? ' ' + unit : '');   // no "-0"
}

/** A weight as the table shows it: four significant digits; the exact value is in data-value. */
export function fmtWeight(w) {
  if (w === null || w === undefined || !Number.isFinite(w)) return '—';
  return Number(w.toPrecision(4)).toString();
}

// ---- messages ----

const handlers = {
  hello(m) {
    app.hello = m;
    app.role = m.role === 'driver' ? 'driver' : 'watcher';
    document.body.dataset.role = app.role;
    $('role').textContent = app.role;
    $('what').textContent = [m.experiment, m.demo, m.teacher].filter(Boolean).join(' · ');
    if (app.role !== 'driver') input.disable();
    $('camera').hidden = !m.camera;
    setState(m.state || 'ready');
  },
  geometry(m) {
    app.geometry = m;
    if (m.world !== 'validation') app.demoGeometry = m;
  },
  state(m) {
    const at = performance.now();
    if (m.validation !== undefined && (!app.validation || app.validation.start !== m.validation)) {
      beginRun({ start: m.validation });
    }
    app.prev = app.last;
    app.last = { msg: m, at };
    if (app.prev && app.prev.msg.tick >= m.tick) app.prev = null;  // a new run: no interpolation back
    app.trail.push([m.pose[0], m.pose[1]]);
    if (app.trail.length > TRAIL_MAX) app.trail.splice(0, app.trail.length - TRAIL_MAX);
    app.stateLog.push({ tick: m.tick, at, stick: m.stick, t_s: m.t_s, validation: m.validation });
    if (app.stateLog.length > 4000) app.stateLog.splice(0, 1000);
    showStatus(m);
  },
  phase(m) {
    app.pending = false;
    setState(m.state, m.message);
    if (m.state === 'error' && m.message) showError(m.message);
  },
  result(m) { app.result = m; showWeights(m); },
  validation_begin(m) { beginRun(m); },
  validation(m) {
    app.validations[m.start] = m;
    if (app.validation && app.validation.start === m.start) {
      app.pastRuns.push({ start: m.start, points: app.trail, success: !!m.success });
      app.trail = [];
      app.validation = null;
    }
    showRunLabel();
    showValidationRow(m);
  },
  camera(m) {
    if (!m.png) return;
    $('camera').hidden = false;
    $('camera-img').src = 'data:image/png;base64,' + m.png;
    $('camera-img').hidden = false;
    app.camera = { t_s: m.t_s, width: m.width, height: m.height, count: (app.camera ? app.camera.count : 0) + 1 };
    $('camera-caption').textContent = `PTZ CAMERA  ${fmt(m.t_s, 1, 's')}`;
  },
  error(m) {
    showError(m.message || 'error');
    if (app.pending) { app.pending = false; updateButtons(); }
  },
};

function beginRun(m) {
  if (!app.validation && !app.pastRuns.length && app.trail.length) app.demoTrail = app.trail;
  if (app.validation && app.trail.length) app.pastRuns.push({ start: app.validation.start, points: app.trail, success: null });
  app.validation = { start: m.start, expected: m.expected, pose: m.pose, goal: m.goal || null };
  app.runGoal = app.validation.goal;   // drawn until the next run or a new drive
  app.trail = [];
  app.prev = app.last = null;
  if (!app.runOrder.includes(m.start)) app.runOrder.push(m.start);
  app.runExpected[m.start] = m.expected;
  showRunLabel();
  const prior = app.validations[m.start] || {};
  showValidationRow({ ...prior, start: m.start, expected: m.expected ?? prior.expected, current: true });
}

/** The run label: a line per validation run so far, its outcome against the expected one. */
function showRunLabel() {
  const lbl = $('run-label');
  lbl.hidden = !app.runOrder.length;
  lbl.innerHTML = '';
  for (const start of app.runOrder) {
    const v = app.validations[start];
    const expected = v ? v.expected : app.runExpected[start];
    const line = document.createElement('div');
    line.dataset.start = start;
    line.textContent = `validation from ${start}: expected ${expected ?? '–'}` +
      (v ? `, observed ${v.observed} ${v.success ? '✓' : '✗'}` : ' …');
    if (v) line.className = v.success ? 'ok' : 'bad';
    lbl.appendChild(line);
  }
}

function clearResults() {
  app.result = null;
  app.validations = {};
  $('weights').tHead.innerHTML = '';
  $('weights').tBodies[0].innerHTML = '';
  $('validation').tBodies[0].innerHTML = '';
}

function showStatus(m) {
  $('st-time').textContent = fmt(m.t_s, 1, 's');
  $('st-speed').textContent = `${fmt(m.v_mps, 2, 'm/s')}, ${fmt(m.omega_radps !== undefined ? m.omega_radps * 180 / Math.PI : undefined, 0, '°/s')}`;
  $('st-distance').textContent = fmt(m.distance_m, 2, 'm');
  $('st-clearance').textContent = fmt(m.clearance_m, 2, 'm');
  $('st-outcome').textContent = (m.outcome || '–') + (m.validation !== undefined ? ` (validation from ${m.validation})` : '');
}

function showWeights(r) {
  const table = $('weights');
  const behaviors = app.hello ? app.hello.behaviors : Object.keys(Object.values(r.weights || {})[0] || {});
  const head = table.tHead, body = table.tBodies[0];
  head.innerHTML = '';
  body.innerHTML = '';
  const hr = head.insertRow();
  const th = document.createElement('th');
  th.textContent = 'method';
  hr.appendChild(th);
  for (const b of behaviors) { const h = document.createElement('th'); h.textContent = b; hr.appendChild(h); }
  const methods = [...(r.methods || Object.keys(r.weights || {}))];
  const dm = r.default_method;
  if (dm && methods.includes(dm)) { methods.splice(methods.indexOf(dm), 1); methods.unshift(dm); }
  const row = (method, kind, label, weights, atBound) => {
    const tr = body.insertRow();
    tr.dataset.method = method;
    tr.dataset.kind = kind;
    const c = tr.insertCell();
    c.textContent = label;
    for (const b of behaviors) {
      const td = tr.insertCell();
      const w = weights ? weights[b] : null;
      td.dataset.behavior = b;
      td.dataset.value = w === null || w === undefined ? 'null' : String(w);
      const bound = (atBound || []).includes(b);
      td.dataset.atBound = String(bound);
      td.textContent = fmtWeight(w) + (bound ? ' (at bound)' : '');
      td.title = td.dataset.value;
    }
  };
  for (const m of methods) row(m, 'learned', m === dm ? `${m} (default)` : m, (r.weights || {})[m], (r.at_bound || {})[m]);
  if (r.teacher_weights) row('teacher', 'teacher', "scripted teacher", r.teacher_weights);
  if (r.paper_weights) row('paper', 'paper', "paper's", r.paper_weights);
}

function showValidationRow(v) {
  const body = $('validation').tBodies[0];
  let tr = [...body.rows].find((r) => r.dataset.start === String(v.start));
  if (!tr) {
    tr = body.insertRow();
    tr.dataset.start = String(v.start);
    for (let i = 0; i < 4; i++) tr.insertCell();
  }
  for (const r of body.rows) r.classList.toggle('current', r === tr && !!v.current);
  if (v.expected !== undefined) tr.dataset.expected = String(v.expected);
  if (v.observed !== undefined) tr.dataset.observed = String(v.observed);
  if (v.success !== undefined) tr.dataset.success = String(!!v.success);
  tr.cells[0].textContent = String(v.start);
  tr.cells[1].textContent = v.expected !== undefined ? String(v.expected) : '';
  tr.cells[2].textContent = v.observed !== undefined ? String(v.observed) : (v.current ? 'running…' : '');
  tr.cells[3].textContent = v.success === undefined ? '' : (v.success ? '✓' : '✗');
  tr.classList.toggle('ok', v.success === true);
  tr.classList.toggle('bad', v.success === false);
}

// ---- connection ----

function connect() {
  const token = new URLSearchParams(location.search).get('token') || '';
  const url = (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws?token=' + encodeURIComponent(token);
  let ws;
  try { ws = new WebSocket(url); } catch (e) { setState('error'); showError(`cannot connect: ${e.message}`); return; }
  app.ws = ws;
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { showError(`bad message from the server: ${e.message}`); return; }
    const h = handlers[m.type];
    if (h) h(m);
  };
  ws.onclose = (ev) => {
    app.closed = true;
    updateButtons();
    input.disable();
    const why = ev.reason ? `: ${ev.reason}` : '';
    if (app.state === 'done') {
      $('message').textContent = 'the server closed the connection' + why;
    } else {  // the server went away without saying done (or never answered): nothing works any more
      const text = app.state === 'connecting' ? 'could not connect to the FuseLab server' : 'the server closed the connection';
      setState('error', text + why);
      showError(text + why);
    }
  };
  ws.onerror = () => {};
}

for (const b of BUTTONS) {
  $(b).addEventListener('click', () => {
    if (b === 'quit' && !confirmQuit()) return;
    if (!send({ type: b })) return;
    app.pending = true;
    updateButtons();
    $(b).blur();  // keys go on steering, not pressing the button again
  });
}
function confirmQuit() { return true; }

$('follow').addEventListener('change', (e) => { view.follow = e.target.checked; e.target.blur(); });
document.addEventListener('visibilitychange', () => {
  if (document.hidden && app.role === 'driver') { app.sent = { linear: 0, angular: 0 }; send({ type: 'stick', ...app.sent }); }
});

// ---- the frame loop ----

function frame(now) {
  app.frames.push(now);
  while (app.frames.length && app.frames[0] < now - 1000) app.frames.shift();
  input.pollGamepad();
  // the stick as of now, not of the frame's start (`now`, which can precede a key handler that ran
  // since): a key pressed after the frame began is in this frame's message, not the next one's
  const s = input.value(performance.now());
  if (app.role === 'driver' && !app.closed) {
    const changed = !app.sent || app.sent.linear !== s.linear || app.sent.angular !== s.angular;
    if (app.state === 'driving' || changed) {
      if (send({ type: 'stick', linear: s.linear, angular: s.angular })) {
        app.sent = s;
        app.sentCount++;
        app.sendLog.push({ at: performance.now(), linear: s.linear, angular: s.angular });
        if (app.sendLog.length > 4000) app.sendLog.splice(0, 1000);
      }
    }
  }
  $('st-stick').textContent = `${s.linear.toFixed(2)}, ${s.angular.toFixed(2)} (${input.source})`;

  let pose = null;
  if (app.last) {
    // the interval the last two states came in (validation runs go faster than the drive)
    const nominal = ((app.hello && app.hello.control_period_s) || 0.1) * 1000 / ((app.hello && app.hello.speed) || 1);
    const period = app.prev ? Math.min(4 * nominal, Math.max(5, app.last.at - app.prev.at)) : nominal;
    const alpha = app.prev ? Math.min(1, Math.max(0, (now - app.last.at) / period)) : 1;
    pose = lerpPose(app.prev && app.prev.msg.pose, app.last.msg.pose, alpha);
  } else if (app.validation && app.validation.pose) {
    pose = app.validation.pose;
  } else if (app.geometry && app.geometry.start) {
    const st = app.geometry.start;
    pose = [st.x, st.y, st.yaw_rad];
  }
  view.resize();
  view.draw({
    geometry: app.geometry,
    goal: app.runGoal !== undefined ? app.runGoal : app.geometry && app.geometry.goal,
    pose,
    state: app.last && app.last.msg,
    trail: app.trail,
    pastRuns: app.pastRuns,
    demoTrail: app.geometry === app.demoGeometry ? app.demoTrail : null,
    colors: app.hello && app.hello.colors,
    behaviors: app.hello && app.hello.behaviors,
  });
  requestAnimationFrame(frame);
}

// ---- hooks for scripts (docs/teach.md, "Hooks for scripts") ----

const hooks = {
  get lastState() { return app.last ? app.last.msg : null; },
  get prevState() { return app.prev ? app.prev.msg : null; },
  get geometry() { return app.geometry; },
  get hello() { return app.hello; },
  get result() { return app.result; },
  get validations() { return { ...app.validations }; },
  get stick() { const s = input.value(); return { linear: s.linear, angular: s.angular, source: input.source }; },
  get sentStick() { return app.sent ? { ...app.sent } : null; },
  get sentCount() { return app.sentCount; },
  get state() { return app.state; },
  get role() { return app.role; },
  get follow() { return view.follow; },
  get drawnPose() { return view.drawnPose ? [...view.drawnPose] : null; },
  get fps() { return app.frames.length; },
  get lastKeyTime() { return input.lastKeyTime; },
  get stateLog() { return app.stateLog.slice(); },
  get sendLog() { return app.sendLog.slice(); },
  get pastRuns() { return app.pastRuns.map(r => ({ start: r.start, success: r.success, points: r.points.map(q => [...q]) })); },
  get camera() { return app.camera ? { ...app.camera } : null; },
  worldToPixel(x, y) { return view.px(x, y); },
  worldToClient(x, y) { return view.client(x, y); },
  get devicePixelRatio() { return view.dpr; },
};
Object.defineProperty(window, 'fuselab', { value: Object.freeze(hooks), writable: false, configurable: false });

setState('connecting');
connect();
requestAnimationFrame(frame);
