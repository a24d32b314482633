// The top-down view: Canvas 2D, x to the right and y up, as the overhead snapshots
// (docs/formats.md, "Overhead snapshots"): walls, goal, trail, laser, fiducials, the robot's
// footprint in its colours, behavior vectors from the outline's edge, a scale bar.

const MARGIN_M = 0.5;
const FOLLOW_PX_PER_M = 110;     // CSS pixels a metre when following the robot
const VECTOR_MAX_M = 1.5;        // the longest vector drawn, as in the snapshots

export function wrapAngle(a) {
  while (a > Math.PI) a -= 2 * Math.PI;
  while (a < -Math.PI) a += 2 * Math.PI;
  return a;
}

/** Pose between two ticks: a, b are [x, y, yaw]; alpha in [0, 1]. */
export function lerpPose(a, b, alpha) {
  if (!a) return b;
  return [a[0] + (b[0] - a[0]) * alpha, a[1] + (b[1] - a[1]) * alpha, a[2] + wrapAngle(b[2] - a[2]) * alpha];
}

function niceBar(pxPerM, minPx) {
  for (const m of [1, 2, 5, 10, 20, 50, 100]) if (m * pxPerM >= minPx) return m;
  return 100;
}

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.dpr = 1;
    this.follow = false;
    this.s = 50;       // backing pixels a metre
    this.ox = 0;       // backing pixel column of x = 0
    this.oy = 0;       // backing pixel row of y = 0
    this.drawnPose = null;
  }

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) { this.canvas.width = w; this.canvas.height = h; }
    this.dpr = dpr;
  }

  /** Sets the transform: the whole world (bounds and a margin), or the robot at the centre. */
  place(geometry, pose) {
    const W = this.canvas.width, H = this.canvas.height;
    if (this.follow && pose) {
      this.s = FOLLOW_PX_PER_M * this.dpr;
      this.ox = W / 2 - pose[0] * this.s;
      this.oy = H / 2 + pose[1] * this.s;
      return;
    }
    const b = geometry ? geometry.bounds : [-5, -5, 5, 5];
    const x0 = b[0] - MARGIN_M, y0 = b[1] - MARGIN_M, x1 = b[2] + MARGIN_M, y1 = b[3] + MARGIN_M;
    this.s = Math.min(W / (x1 - x0), H / (y1 - y0));
    this.ox = (W - (x1 - x0) * this.s) / 2 - x0 * this.s;
    this.oy = (H - (y1 - y0) * this.s) / 2 + y1 * this.s;
  }

  /** World (m) → canvas backing pixel [column, row]. */
  px(x, y) { return [this.ox + x * this.s, this.oy - y * this.s]; }

  /** World (m) → viewport CSS pixel [x, y] (what a screenshot at device scale 1 shows). */
  client(x, y) {
    const r = this.canvas.getBoundingClientRect();
    const [c, w] = this.px(x, y);
    return [r.left + c / this.dpr, r.top + w / this.dpr];
  }

  /**
   * Draws a frame. m: {geometry, hello, pose, state, trail, pastRuns, colors}.
   */
  draw(m) {
    const ctx = this.ctx, W = this.canvas.width, H = this.canvas.height, dpr = this.dpr;
    this.place(m.geometry, m.pose);
    this.drawnPose = m.pose;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#f7f7f5';
    ctx.fillRect(0, 0, W, H);
    if (!m.geometry) {
      ctx.fillStyle = '#666';
      ctx.font = `${14 * dpr}px system-ui, sans-serif`;
      ctx.fillText('waiting for the world…', 20 * dpr, 30 * dpr);
      return;
    }
    this.grid();
    this.walls(m.geometry.walls);
    if (m.goal) this.goal(m.goal);
    if (m.demoTrail) this.path(m.demoTrail, '#1f5fbf', 2, 0.3);
    for (const run of m.pastRuns || []) this.path(run.points, run.success ? '#3a9a4a' : '#c0392b', 1.5, 0.7);
    this.path(m.trail, '#1f5fbf', 2.5, 1);
    const st = m.state;
    if (m.pose) {
      if (st && st.ranges && m.geometry.laser) this.laser(m.pose, st.ranges, m.geometry.laser);
      if (st && st.fiducials) this.fiducials(m.pose, st.fiducials);
      this.robot(m.pose, m.geometry);
      if (st) this.vectors(m.pose, st, m.colors, m.behaviors);
    }
    this.scaleBar();
    this.legend(m.colors, m.behaviors);
  }

  grid() {
    const ctx = this.ctx, W = this.canvas.width, H = this.canvas.height;
    const xa = Math.floor((0 - this.ox) / this.s), xb = Math.ceil((W - this.ox) / this.s);
    const ya = Math.floor((this.oy - H) / this.s), yb = Math.ceil(this.oy / this.s);
    ctx.strokeStyle = '#e2e2de';
    ctx.lineWidth = 1 * this.dpr;
    ctx.beginPath();
    for (let x = xa; x <= xb; x++) { const [c] = this.px(x, 0); ctx.moveTo(c, 0); ctx.lineTo(c, H); }
    for (let y = ya; y <= yb; y++) { const [, r] = this.px(0, y); ctx.moveTo(0, r); ctx.lineTo(W, r); }
    ctx.stroke();
  }

  walls(walls) {
    const ctx = this.ctx;
    ctx.fillStyle = '#8c8c88';
    ctx.strokeStyle = '#4a4a46';
    ctx.lineWidth = 1 * this.dpr;
    for (const poly of walls || []) {
      if (!poly.length) continue;
      ctx.beginPath();
      poly.forEach(([x, y], i) => { const [c, r] = this.px(x, y); if (i) ctx.lineTo(c, r); else ctx.moveTo(c, r); });
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    }
  }

  goal(g) {
    const ctx = this.ctx, [c, r] = this.px(g.x, g.y), rad = g.radius_m * this.s;
    ctx.beginPath();
    ctx.arc(c, r, rad, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgba(46, 160, 67, 0.25)';
    ctx.fill();
    ctx.strokeStyle = '#2ea043';
    ctx.lineWidth = 2 * this.dpr;
    ctx.stroke();
    ctx.fillStyle = '#1b6e2c';
    ctx.font = `bold ${12 * this.dpr}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.fillText('GOAL', c, r - rad - 4 * this.dpr);
    ctx.textAlign = 'start';
  }

  path(points, colour, width, alpha) {
    if (!points || points.length < 2) return;
    const ctx = this.ctx;
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width * this.dpr;
    ctx.lineJoin = 'round';
    ctx.beginPath();
    points.forEach(([x, y], i) => { const [c, r] = this.px(x, y); if (i) ctx.lineTo(c, r); else ctx.moveTo(c, r); });
    ctx.stroke();
    ctx.globalAlpha = 1;
  }

  outlineRadius(geometry) {
    let r = 0;
    for (const [x, y] of geometry.footprint || []) r = Math.max(r, Math.hypot(x, y));
    return r || 0.25;
  }

  laser(pose, ranges, laser) {
    const ctx = this.ctx, [x, y, yaw] = pose, n = Math.min(ranges.length, laser.angles_rad.length);
    const [c0, r0] = this.px(x, y);
    ctx.strokeStyle = 'rgba(220, 60, 40, 0.18)';
    ctx.lineWidth = 1 * this.dpr;
    ctx.beginPath();
    for (let i = 0; i < n; i++) {
      const a = yaw + laser.angles_rad[i], d = ranges[i];
      const [c, r] = this.px(x + d * Math.cos(a), y + d * Math.sin(a));
      ctx.moveTo(c0, r0); ctx.lineTo(c, r);
    }
    ctx.stroke();
    ctx.fillStyle = 'rgba(200, 40, 30, 0.9)';
    const dot = 2 * this.dpr;
    for (let i = 0; i < n; i++) {
      const d = ranges[i];
      if (!(d < laser.max_range_m)) continue;
      const a = yaw + laser.angles_rad[i];
      const [c, r] = this.px(x + d * Math.cos(a), y + d * Math.sin(a));
      ctx.fillRect(c - dot / 2, r - dot / 2, dot, dot);
    }
  }

  fiducials(pose, fids) {
    const ctx = this.ctx, [x, y, yaw] = pose;
    ctx.font = `bold ${12 * this.dpr}px system-ui, sans-serif`;
    for (const f of fids) {
      const a = yaw + f.bearing_rad;
      const [c, r] = this.px(x + f.range_m * Math.cos(a), y + f.range_m * Math.sin(a));
      ctx.beginPath();
      ctx.arc(c, r, 6 * this.dpr, 0, 2 * Math.PI);
      ctx.fillStyle = '#f0b400';
      ctx.fill();
      ctx.strokeStyle = '#6b5000';
      ctx.lineWidth = 1.5 * this.dpr;
      ctx.stroke();
      ctx.fillStyle = '#222';
      ctx.fillText(String(f.id), c + 8 * this.dpr, r - 6 * this.dpr);
    }
  }

  /**
   * The footprint in the body colour, and the parts whose colours the geometry names, schematically
   * (the protocol gives colours, not shapes): the chassis as the outline, the wheels at the sides, the
   * caster at the back, the laser and the camera ahead of the axle. Nothing covers the axle midpoint
   * (the pose), which shows the body colour.
   */
  robot(pose, g) {
    const ctx = this.ctx, [x, y, yaw] = pose, cs = Math.cos(yaw), sn = Math.sin(yaw);
    const toW = (px, py) => this.px(x + cs * px - sn * py, y + sn * px + cs * py);
    const path = (pts) => {
      ctx.beginPath();
      pts.forEach(([a, b], i) => { const [c, r] = toW(a, b); if (i) ctx.lineTo(c, r); else ctx.moveTo(c, r); });
      ctx.closePath();
    };
    const rect = (x0, x1, y0, y1, fill) => {
      if (!fill || !(x1 > x0) || !(y1 > y0)) return;
      path([[x1, y1], [x0, y1], [x0, y0], [x1, y0]]);
      ctx.fillStyle = fill;
      ctx.fill();
    };
    const colors = g.robot_colors || {};
    const fp = g.footprint && g.footprint.length ? g.footprint : [[0.2, 0.19], [-0.26, 0.19], [-0.26, -0.19], [0.2, -0.19]];
    let xmin = Infinity, xmax = -Infinity, ymax = 0;
    for (const [a, b] of fp) { xmin = Math.min(xmin, a); xmax = Math.max(xmax, a); ymax = Math.max(ymax, Math.abs(b)); }
    path(fp);
    ctx.fillStyle = colors.body || '#1a1a1a';
    ctx.fill();
    const wheel = 0.05, clear = 0.06;  // wheel width; nothing nearer the axle midpoint than this
    for (const [k, side] of [['left_wheel', 1], ['right_wheel', -1]]) {
      if (colors[k]) rect(-0.1, 0.1, side > 0 ? ymax - wheel : -ymax, side > 0 ? ymax : -ymax + wheel, colors[k]);
    }
    if (colors.caster_wheel) rect(xmin + 0.03, Math.min(xmin + 0.09, -clear), -0.025, 0.025, colors.caster_wheel);
    if (colors.laser) rect(Math.max(clear, xmax - 0.12), xmax - 0.01, -0.075, 0.075, colors.laser);
    const cam = colors.ptz_tilt || colors.camera;
    if (cam) rect(Math.max(clear + 0.02, xmax - 0.09), xmax - 0.04, -0.03, 0.03, cam);
    path(fp);
    ctx.strokeStyle = colors.chassis || '#000';
    ctx.lineWidth = 2 * this.dpr;
    ctx.stroke();
    // heading tick from the outline's edge
    const R = this.outlineRadius(g);
    const [a0, b0] = toW(R, 0), [a1, b1] = toW(R + 0.15, 0);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath(); ctx.moveTo(a0, b0); ctx.lineTo(a1, b1); ctx.stroke();
    this.outlineR = R;
  }

  vectors(pose, st, colors, behaviors) {
    if (!st.vectors && !st.fused) return;
    const ctx = this.ctx, [x, y, yaw] = pose, cs = Math.cos(yaw), sn = Math.sin(yaw);
    const list = [];
    for (const b of behaviors || Object.keys(st.vectors || {})) {
      const v = st.vectors && st.vectors[b];
      if (v) list.push([v, (colors && colors[b]) || '#555']);
    }
    if (st.fused) list.push([st.fused, (colors && colors.fused) || '#000']);
    let longest = 0;
    for (const [v] of list) longest = Math.max(longest, Math.hypot(v[0], v[1]));
    if (!(longest > 0)) return;
    const k = VECTOR_MAX_M / longest, R = this.outlineR || 0.3;
    for (const [v, colour] of list) {
      const n = Math.hypot(v[0], v[1]);
      if (!(n > 0)) continue;
      const ux = (cs * v[0] - sn * v[1]) / n, uy = (sn * v[0] + cs * v[1]) / n;
      const L = n * k;
      const [c0, r0] = this.px(x + ux * R, y + uy * R), [c1, r1] = this.px(x + ux * (R + L), y + uy * (R + L));
      ctx.strokeStyle = colour;
      ctx.fillStyle = colour;
      ctx.lineWidth = 2.5 * this.dpr;
      ctx.beginPath(); ctx.moveTo(c0, r0); ctx.lineTo(c1, r1); ctx.stroke();
      const ah = 8 * this.dpr, ang = Math.atan2(r1 - r0, c1 - c0);
      ctx.beginPath();
      ctx.moveTo(c1, r1);
      ctx.lineTo(c1 - ah * Math.cos(ang - 0.4), r1 - ah * Math.sin(ang - 0.4));
      ctx.lineTo(c1 - ah * Math.cos(ang + 0.4), r1 - ah * Math.sin(ang + 0.4));
      ctx.closePath();
      ctx.fill();
    }
  }

  scaleBar() {
    const ctx = this.ctx, W = this.canvas.width, H = this.canvas.height, d = this.dpr;
    const m = niceBar(this.s / d, 40), L = m * this.s;
    const x1 = W - 16 * d, x0 = x1 - L, yb = H - 40 * d;
    ctx.fillStyle = '#000';
    ctx.fillRect(x0, yb, L, 4 * d);
    ctx.fillRect(x0, yb - 6 * d, 2 * d, 10 * d);
    ctx.fillRect(x1 - 2 * d, yb - 6 * d, 2 * d, 10 * d);
    ctx.font = `${12 * d}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.fillText(`${m} m`, (x0 + x1) / 2, yb - 8 * d);
    ctx.textAlign = 'start';
  }

  /** The vectors' legend, bottom right above the scale bar (the run label and the camera take the top). */
  legend(colors, behaviors) {
    if (!colors) return;
    const ctx = this.ctx, d = this.dpr, W = this.canvas.width, H = this.canvas.height;
    const shown = [...(behaviors || []), 'fused'].filter((n) => colors[n]);
    ctx.font = `${12 * d}px system-ui, sans-serif`;
    const wmax = Math.max(0, ...shown.map((n) => ctx.measureText(n).width));
    const boxW = 36 * d + wmax + 6 * d, boxH = shown.length * 16 * d + 4 * d;
    const x0 = W - 16 * d - boxW, y0 = H - 64 * d - boxH;
    ctx.fillStyle = 'rgba(255, 255, 255, 0.85)';
    ctx.fillRect(x0, y0, boxW, boxH);
    let y = y0 + 14 * d;
    for (const n of shown) {
      ctx.fillStyle = colors[n];
      ctx.fillRect(x0 + 6 * d, y - 6 * d, 18 * d, 4 * d);
      ctx.fillStyle = '#222';
      ctx.fillText(n, x0 + 30 * d, y);
      y += 16 * d;
    }
  }
}
