// The virtual stick: keys, a gamepad (Gamepad API) and an on-screen stick (pointer events).
//
// Keys: ArrowUp/W and ArrowDown/S move the linear axis toward +0.25 / −0.25, ArrowLeft/A and
// ArrowRight/D the angular axis toward +0.25 / −0.25 (left = counter-clockwise = positive). With
// Shift held the key values are ±0.5. An axis reaches its key value linearly in RAMP_S seconds
// (0.5 units/s for ±0.25, 1.0 units/s for ±0.5) and returns to 0 the same way when the key is
// released; Space sets both axes to 0 at once (a key held through it counts again when pressed again). The ramp is a function of time, not of frames: the
// value at time t is exact whatever the frame rate (value(t) = value0 moved toward target by
// rate · (t − t0)).
//
// A gamepad's left stick is used as it reads when it is off centre (beyond DEADZONE), both axes
// inverted as the Linux joystick is (src/demo/live_joystick.h): stick forward = +linear, stick
// left = +angular. The on-screen stick, while a pointer holds it, wins over both.

export const KEY_VALUE = 0.25;
export const KEY_VALUE_SHIFT = 0.5;
export const RAMP_S = 0.5;
export const DEADZONE = 0.08;

const clamp1 = (v) => Math.max(-1, Math.min(1, v));

/** One ramped axis. */
class Axis {
  constructor() { this.v0 = 0; this.t0 = 0; this.target = 0; this.rate = KEY_VALUE / RAMP_S; }
  value(t) {
    const d = this.target - this.v0;
    const step = this.rate * Math.max(0, t - this.t0) / 1000;
    if (Math.abs(d) <= step) return this.target;
    return this.v0 + Math.sign(d) * step;
  }
  /** A new target from time t; rate is kept when the target is 0 (the release ramps as the press did). */
  setTarget(target, t, keyValue) {
    const v = this.value(t);
    this.v0 = v; this.t0 = t;
    if (target !== 0) this.rate = keyValue / RAMP_S;
    this.target = target;
  }
  zero(t) { this.v0 = 0; this.t0 = t; this.target = 0; }
}

const KEYS = {
  ArrowUp: 'up', KeyW: 'up', w: 'up', W: 'up',
  ArrowDown: 'down', KeyS: 'down', s: 'down', S: 'down',
  ArrowLeft: 'left', KeyA: 'left', a: 'left', A: 'left',
  ArrowRight: 'right', KeyD: 'right', d: 'right', D: 'right',
};

export class StickInput {
  /** @param target element that receives keys (window), touchEl the on-screen stick's pad */
  constructor(keyTarget, touchEl, knobEl) {
    this.enabled = true;
    this.lin = new Axis();
    this.ang = new Axis();
    this.held = new Set();     // 'up' 'down' 'left' 'right'
    this.shift = false;
    this.touch = null;         // {linear, angular} while a pointer holds the on-screen stick
    this.pad = null;           // {linear, angular} of the gamepad, when off centre
    this.source = 'keys';
    this.lastKeyTime = null;   // performance.now() when a key last changed a target (or Space zeroed)
    keyTarget.addEventListener('keydown', (e) => this.onKey(e, true));
    keyTarget.addEventListener('keyup', (e) => this.onKey(e, false));
    keyTarget.addEventListener('blur', () => this.releaseAll());
    document.addEventListener('visibilitychange', () => { if (document.hidden) this.releaseAll(); });
    if (touchEl) this.setupTouch(touchEl, knobEl);
  }

  keyName(e) { return KEYS[e.code] || KEYS[e.key] || null; }

  onKey(e, down) {
    if (!this.enabled) return;
    const t = performance.now();
    if (e.key === 'Shift') {
      if (this.shift !== down) { this.shift = down; this.retarget(t); }
      return;
    }
    if (e.code === 'Space' || e.key === ' ') {
      e.preventDefault();
      // both axes to 0 at once; keys still held count again only when pressed again
      if (down && !e.repeat) { this.held.clear(); this.lin.zero(t); this.ang.zero(t); this.lastKeyTime = t; }
      return;
    }
    const k = this.keyName(e);
    if (!k) return;
    e.preventDefault();
    if (e.repeat) return;
    if (down) this.held.add(k); else this.held.delete(k);
    this.shift = e.shiftKey;
    this.retarget(t);
  }

  retarget(t) {
    const kv = this.shift ? KEY_VALUE_SHIFT : KEY_VALUE;
    const lin = (this.held.has('up') ? kv : 0) - (this.held.has('down') ? kv : 0);
    const ang = (this.held.has('left') ? kv : 0) - (this.held.has('right') ? kv : 0);
    let changed = false;
    if (lin !== this.lin.target || (lin !== 0 && this.lin.rate !== kv / RAMP_S)) { this.lin.setTarget(lin, t, kv); changed = true; }
    if (ang !== this.ang.target || (ang !== 0 && this.ang.rate !== kv / RAMP_S)) { this.ang.setTarget(ang, t, kv); changed = true; }
    if (changed) this.lastKeyTime = t;   // the time the stick's targets last changed
  }

  releaseAll() {
    const t = performance.now();
    this.held.clear();
    this.shift = false;
    this.retarget(t);
    this.touch = null;
  }

  setupTouch(el, knob) {
    const place = (lin, ang) => {
      const r = el.clientWidth / 2, kr = knob.clientWidth / 2;
      knob.style.left = (r - kr - ang * (r - kr)) + 'px';
      knob.style.top = (r - kr - lin * (r - kr)) + 'px';
    };
    const fromEvent = (e) => {
      const b = el.getBoundingClientRect();
      const r = b.width / 2;
      let dx = (e.clientX - b.left - r) / r, dy = (e.clientY - b.top - r) / r;
      const n = Math.hypot(dx, dy);
      if (n > 1) { dx /= n; dy /= n; }
      this.touch = { linear: clamp1(-dy), angular: clamp1(-dx) };
      place(this.touch.linear, this.touch.angular);
    };
    el.addEventListener('pointerdown', (e) => {
      if (!this.enabled) return;
      el.setPointerCapture(e.pointerId);
      fromEvent(e);
      e.preventDefault();
    });
    el.addEventListener('pointermove', (e) => { if (this.touch) fromEvent(e); });
    const end = () => { this.touch = null; place(0, 0); };
    el.addEventListener('pointerup', end);
    el.addEventListener('pointercancel', end);
    el.addEventListener('lostpointercapture', end);
  }

  pollGamepad() {
    this.pad = null;
    if (!navigator.getGamepads) return;
    for (const gp of navigator.getGamepads()) {
      if (!gp || !gp.connected || gp.axes.length < 2) continue;
      const lin = clamp1(-gp.axes[1]), ang = clamp1(-gp.axes[0]);
      if (Math.abs(lin) > DEADZONE || Math.abs(ang) > DEADZONE) this.pad = { linear: lin, angular: ang };
      return;
    }
  }

  /** The stick at time t (performance.now() time base). */
  value(t = performance.now()) {
    if (!this.enabled) { this.source = 'off'; return { linear: 0, angular: 0 }; }
    if (this.touch) { this.source = 'touch'; return { ...this.touch }; }
    if (this.pad) { this.source = 'gamepad'; return { ...this.pad }; }
    this.source = 'keys';
    return { linear: this.lin.value(t), angular: this.ang.value(t) };
  }

  disable() { this.releaseAll(); this.lin.zero(performance.now()); this.ang.zero(performance.now()); this.enabled = false; }
}
