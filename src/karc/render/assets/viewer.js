'use strict';
(function () {
const D = JSON.parse(document.getElementById('karc-data').textContent);
const $ = (id) => document.getElementById(id);
const DIM = D.dim;
const BAD = '#e00000'; // violations
const TRAIL_ALPHA = 0.75;

// Undo the delta encoding: rows of `dim` fixed-point integers, each relative to the row before.
function decode(a, dim) {
  const out = new Float64Array(a.length);
  const acc = new Float64Array(dim);
  for (let i = 0; i < a.length; i++) {
    const c = i % dim;
    acc[c] += a[i];
    out[i] = acc[c] / D.scale;
  }
  return out;
}
const wrap = (a) => a - 2 * Math.PI * Math.round(a / (2 * Math.PI));

const R = D.robots.map((r, i) => ({
  i, type: r.type, r: r.r, color: r.color, heading: r.heading, ang: r.ang, sd: r.sd, cd: r.cd,
  parts: r.parts || null,
  goal: r.goal, gh: r.gh, gs: r.gs, n: r.n,
  t: decode(r.t, 1), p: decode(r.p, DIM), h: r.heading ? decode(r.h, 1) : null,
  x: decode(r.x, r.sd), u: r.cd > 0 ? decode(r.u, r.cd) : new Float64Array(0),
  k: 0, s: 0, pos: [0, 0, 0], yaw: 0, bad: 0,
}));
const T = R.reduce((m, r) => Math.max(m, r.t[r.n - 1]), 0);
const V = D.violations.map((v, j) => Object.assign({ j }, v, { time: v.time ?? NaN })); // null: no instant

// Where a robot is at time t, exactly as the checker's Motion::at: step k = last knot
// with time <= t, linear inside it; before the first knot and after the last it stays put.
function locate(r, t) {
  const ts = r.t, n = r.n;
  let k = 0, s = 0;
  if (n > 1 && t > ts[0]) {
    if (t >= ts[n - 1]) k = n - 1;
    else {
      let lo = 0, hi = n - 1;
      while (hi - lo > 1) {
        const m = (lo + hi) >> 1;
        if (ts[m] <= t) lo = m; else hi = m;
      }
      const dt = ts[hi] - ts[lo];
      k = lo;
      s = dt > 0 ? (t - ts[lo]) / dt : 1;
    }
  }
  r.k = k;
  r.s = s;
  const a = k * DIM, b = Math.min(k + 1, n - 1) * DIM;
  for (let c = 0; c < DIM; c++) r.pos[c] = r.p[a + c] + s * (r.p[b + c] - r.p[a + c]);
  if (r.heading) r.yaw = r.h[k] + s * wrap(r.h[Math.min(k + 1, n - 1)] - r.h[k]);
}

// Angle component a of robot r at its current step: linear inside the step the shorter
// way, as the checker turns it.
function angleAt(r, a) {
  const k = r.k, b = Math.min(k + 1, r.n - 1), x0 = r.x[k * r.sd + a];
  return x0 + r.s * wrap(r.x[b * r.sd + a] - x0);
}

// The path of a footprint's parts (boxes turned by their angle, a trailer behind its car)
// at position pos with angle component a at angle(a), as the SVG draws them.
function footprintPath(g, v, r, pos, angle) {
  for (const p of r.parts) {
    const th = p.a >= 0 ? angle(p.a) : 0, c = Math.cos(th), s = Math.sin(th);
    const cx = pos[0] + c * p.o[0] - s * p.o[1], cy = pos[1] + s * p.o[0] + c * p.o[1];
    if (!p.b) {
      g.moveTo(X(v, [cx + p.r, cy, 0]), Y(v, [cx, cy, 0]));
      g.arc(X(v, [cx, cy, 0]), Y(v, [cx, cy, 0]), p.r * v.k, 0, 2 * Math.PI);
      continue;
    }
    [[1, 1], [-1, 1], [-1, -1], [1, -1]].forEach(([sx, sy], j) => {
      const px = cx + sx * p.b[0] * c - sy * p.b[1] * s, py = cy + sx * p.b[0] * s + sy * p.b[1] * c;
      if (j) g.lineTo(X(v, [px, py, 0]), Y(v, [px, py, 0]));
      else g.moveTo(X(v, [px, py, 0]), Y(v, [px, py, 0]));
    });
    g.closePath();
  }
}

// ---- views: one for planar problems, top and side for aerial ones ----
const VIEWS = (DIM === 3 ? [['top view (x, y)', 0, 1], ['side view (x, z)', 0, 2]] : [['', 0, 1]]).map(
  ([name, a, b]) => {
    const box = document.createElement('div');
    box.className = 'view';
    // Three stacked layers, each redrawn only when it changes: the still picture, the
    // trails (grown incrementally) and, on top, the robots of the current frame.
    const [still, trail, canvas] = [0, 1, 2].map(() => box.appendChild(document.createElement('canvas')));
    trail.style.opacity = TRAIL_ALPHA;
    if (name) {
      const l = document.createElement('div');
      l.className = 'label';
      l.textContent = name;
      box.appendChild(l);
    }
    $('views').appendChild(box);
    return { box, canvas, ctx: canvas.getContext('2d'), a, b, top: b === 1, still, trail, trailT: 0,
      k: 1, ox: 0, oy: 0, dpr: 1 };
  });

const X = (v, p) => v.ox + (p[v.a] - D.env.min[v.a]) * v.k;
const Y = (v, p) => v.oy + (D.env.max[v.b] - p[v.b]) * v.k;

function layout() {
  for (const v of VIEWS) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(v.box.clientWidth * dpr)), h = Math.max(1, Math.round(v.box.clientHeight * dpr));
    for (const c of [v.canvas, v.still, v.trail]) { c.width = w; c.height = h; }
    const m = 24 * dpr;
    const ew = Math.max(D.env.max[v.a] - D.env.min[v.a], 1e-9), eh = Math.max(D.env.max[v.b] - D.env.min[v.b], 1e-9);
    v.dpr = dpr;
    v.k = Math.max(1e-9, Math.min((w - 2 * m) / ew, (h - 2 * m) / eh));
    v.ox = (w - ew * v.k) / 2;
    v.oy = (h - eh * v.k) / 2;
    drawStill(v);
    v.trailT = -Infinity;
  }
}

// Workspace, grid, obstacles, planned paths, goals and the places of all violations:
// everything that does not move, drawn once per layout.
function drawStill(v) {
  const g = v.still.getContext('2d'), dpr = v.dpr;
  const x0 = X(v, D.env.min), y0 = Y(v, D.env.max), x1 = X(v, D.env.max), y1 = Y(v, D.env.min);
  g.fillStyle = '#eef0f2';
  g.fillRect(0, 0, v.still.width, v.still.height);
  g.fillStyle = '#fff';
  g.fillRect(x0, y0, x1 - x0, y1 - y0);
  const span = Math.max(D.env.max[v.a] - D.env.min[v.a], D.env.max[v.b] - D.env.min[v.b]);
  const step = Math.pow(10, Math.floor(Math.log10(span / 4 || 1)));
  g.strokeStyle = '#e6e6e6';
  g.lineWidth = dpr;
  g.beginPath();
  for (let u = Math.ceil(D.env.min[v.a] / step) * step; u <= D.env.max[v.a]; u += step) {
    const px = v.ox + (u - D.env.min[v.a]) * v.k;
    g.moveTo(px, y0); g.lineTo(px, y1);
  }
  for (let u = Math.ceil(D.env.min[v.b] / step) * step; u <= D.env.max[v.b]; u += step) {
    const py = v.oy + (D.env.max[v.b] - u) * v.k;
    g.moveTo(x0, py); g.lineTo(x1, py);
  }
  g.stroke();
  g.strokeStyle = '#888';
  g.strokeRect(x0, y0, x1 - x0, y1 - y0);

  const hitObstacles = new Set(V.filter((w) => w.kind === 'obstacle').map((w) => w.other));
  D.env.obstacles.forEach((o, j) => {
    g.beginPath();
    if (o.h) {
      const hx = Math.max(o.h[v.a] * v.k, 0.5), hy = Math.max(o.h[v.b] * v.k, 0.5);
      g.rect(X(v, o.c) - hx, Y(v, o.c) - hy, 2 * hx, 2 * hy);
    } else {
      g.arc(X(v, o.c), Y(v, o.c), o.r * v.k, 0, 2 * Math.PI);
    }
    g.fillStyle = '#6b6f76';
    // Projections of 3D obstacles overlap: translucent, so that depth shows as darker grey.
    g.globalAlpha = DIM === 3 ? 0.6 : 1;
    g.fill();
    g.globalAlpha = 1;
    if (hitObstacles.has(j)) {
      g.strokeStyle = BAD;
      g.lineWidth = 3 * dpr;
      g.stroke();
    }
  });

  g.lineJoin = 'round';
  for (const r of R) {
    g.globalAlpha = 0.28;
    g.strokeStyle = r.color;
    g.lineWidth = dpr;
    g.beginPath();
    for (let k = 0; k < r.n; k++) {
      const p = [r.p[k * DIM], r.p[k * DIM + 1], r.p[k * DIM + 2]];
      if (k) g.lineTo(X(v, p), Y(v, p)); else g.moveTo(X(v, p), Y(v, p));
    }
    g.stroke();
    g.globalAlpha = 1;
    const gx = X(v, r.goal), gy = Y(v, r.goal), gr = r.r * v.k;
    g.setLineDash([4 * dpr, 3 * dpr]);
    g.lineWidth = 1.5 * dpr;
    g.beginPath();
    // The goal footprint: a box robot's boxes at the goal state's angles, a disc's ring.
    if (r.parts && v.top) footprintPath(g, v, r, r.goal, (a) => r.gs[a]);
    else g.arc(gx, gy, gr, 0, 2 * Math.PI);
    g.stroke();
    g.setLineDash([]);
    g.beginPath();
    g.moveTo(gx - 3 * dpr, gy); g.lineTo(gx + 3 * dpr, gy);
    g.moveTo(gx, gy - 3 * dpr); g.lineTo(gx, gy + 3 * dpr);
    if (r.heading && v.top) {
      g.moveTo(gx, gy);
      g.lineTo(gx + gr * Math.cos(r.gh), gy - gr * Math.sin(r.gh));
    }
    g.stroke();
  }

  // Violation places, numbered as in the list (nearby ones share a label). Red with a
  // white halo, so that they stand out from a red robot.
  const labels = [];
  for (const w of V) {
    if (!w.a) continue;
    const ax = X(v, w.a), ay = Y(v, w.a), d = 4 * dpr;
    g.beginPath();
    g.moveTo(ax - d, ay - d); g.lineTo(ax + d, ay + d);
    g.moveTo(ax - d, ay + d); g.lineTo(ax + d, ay - d);
    if (w.b) { g.moveTo(ax, ay); g.lineTo(X(v, w.b), Y(v, w.b)); }
    if (w.o) { g.moveTo(ax, ay); g.lineTo(X(v, w.o), Y(v, w.o)); }
    for (const [color, width] of [['#fff', 5], [BAD, 2]]) {
      g.strokeStyle = color;
      g.lineWidth = width * dpr;
      g.stroke();
    }
    const near = labels.find((l) => Math.hypot(l.x - ax, l.y - ay) < 12 * dpr);
    if (!near) labels.push({ x: ax, y: ay, ids: [w.j + 1] });
    else if (near.ids.length < 5) near.ids.push(w.j + 1);
    else near.more = true;
  }
  g.font = 'bold ' + 11 * dpr + 'px system-ui, sans-serif';
  g.textBaseline = 'bottom';
  g.lineWidth = 3 * dpr;
  for (const l of labels) {
    const text = '#' + l.ids.join(',') + (l.more ? '\u2026' : '');
    g.strokeStyle = '#fff';
    g.strokeText(text, l.x + 5 * dpr, l.y - 4 * dpr);
    g.fillStyle = BAD;
    g.fillText(text, l.x + 5 * dpr, l.y - 4 * dpr);
  }
  g.fillStyle = '#888';
  g.font = 11 * dpr + 'px system-ui, sans-serif';
  g.textBaseline = 'top';
  const corner = (p) => '(' + p[v.a] + ', ' + p[v.b] + ')';
  g.textAlign = 'right';
  g.fillText(corner(D.env.max), x1, y1 + 4 * dpr);
  g.textAlign = 'left';
  g.fillText(corner(D.env.min) + '   ' + step + ' m grid', x0, y1 + 4 * dpr);
}

// Travelled paths, drawn incrementally while time moves forward (redrawn on a jump back),
// so that long plans do not cost a full polyline per robot per frame.
function updateTrail(v, t) {
  const g = v.trail.getContext('2d');
  let from = v.trailT;
  if (t < from) {
    g.clearRect(0, 0, v.trail.width, v.trail.height);
    from = -Infinity;
  }
  g.lineWidth = 2.5 * v.dpr;
  g.lineJoin = 'round';
  g.lineCap = 'round';
  for (const r of R) {
    locate(r, from);
    const k0 = r.k, x0 = X(v, r.pos), y0 = Y(v, r.pos);
    locate(r, t);
    if (r.k === k0 && x0 === X(v, r.pos) && y0 === Y(v, r.pos)) continue;
    g.strokeStyle = r.color;
    g.beginPath();
    g.moveTo(x0, y0);
    for (let k = k0 + 1; k <= r.k; k++) {
      const p = [r.p[k * DIM], r.p[k * DIM + 1], r.p[k * DIM + 2]];
      g.lineTo(X(v, p), Y(v, p));
    }
    g.lineTo(X(v, r.pos), Y(v, r.pos));
    g.stroke();
  }
  v.trailT = t;
}

// ---- state ----
let now = 0, playing = false, speed = 1, hover = -1, selected = -1, lastFrame = 0;
let fpsFrames = 0, fpsSince = 0;
const NEAR = 0.3; // seconds around a violation during which it is highlighted

function drawFrame() {
  for (const v of VIEWS) updateTrail(v, now); // leaves every robot located at `now`
  for (const r of R) r.bad = 0;
  const active = V.filter((w) => Math.abs(now - w.time) <= NEAR);
  for (const w of active) {
    if (w.robot >= 0 && w.robot < R.length) R[w.robot].bad = 1;
    if (w.kind === 'collision' && w.other >= 0 && w.other < R.length) R[w.other].bad = 1;
  }
  for (const v of VIEWS) {
    const g = v.ctx, dpr = v.dpr;
    g.clearRect(0, 0, v.canvas.width, v.canvas.height);
    // Aerial robots: the nearer one on top (lower first from above, farther first from the side).
    const order = DIM === 3 ? R.slice().sort((p, q) => (v.top ? p.pos[2] - q.pos[2] : q.pos[1] - p.pos[1])) : R;
    g.lineWidth = dpr;
    for (const r of order) {
      const x = X(v, r.pos), y = Y(v, r.pos), rr = Math.max(r.r * v.k, 2 * dpr);
      g.beginPath();
      if (r.parts && v.top) footprintPath(g, v, r, r.pos, (a) => angleAt(r, a));
      else g.arc(x, y, rr, 0, 2 * Math.PI);
      g.fillStyle = r.color;
      g.fill();
      g.strokeStyle = r.bad ? BAD : 'rgba(0, 0, 0, .55)';
      g.lineWidth = (r.bad ? 3 : 1) * dpr;
      g.stroke();
      if (r.heading && v.top) {
        const c = Math.cos(r.yaw), s = Math.sin(r.yaw);
        g.strokeStyle = '#fff';
        g.lineWidth = Math.max(1.5 * dpr, 0.18 * rr);
        g.beginPath();
        g.moveTo(x + 0.35 * rr * c, y - 0.35 * rr * s);
        g.lineTo(x + 0.95 * rr * c, y - 0.95 * rr * s);
        g.stroke();
      }
      if (r.i === selected || r.i === hover) {
        g.strokeStyle = '#111';
        g.lineWidth = 2 * dpr;
        g.setLineDash(r.i === selected ? [] : [3 * dpr, 3 * dpr]);
        g.beginPath();
        g.arc(x, y, rr + 4 * dpr, 0, 2 * Math.PI);
        g.stroke();
        g.setLineDash([]);
      }
      if (rr >= 6 * dpr) {
        g.fillStyle = '#222';
        g.font = 11 * dpr + 'px system-ui, sans-serif';
        g.textBaseline = 'bottom';
        g.fillText(String(r.i), x + 0.75 * rr, y - 0.75 * rr);
      }
    }
    // Violations under way, drawn over the robots.
    for (const w of active) {
      if (!w.a) continue;
      const fade = 1 - Math.abs(now - w.time) / NEAR;
      const ra = R[w.robot].r * v.k + 6 * dpr, ax = X(v, w.a), ay = Y(v, w.a);
      g.beginPath();
      g.arc(ax, ay, ra, 0, 2 * Math.PI);
      if (w.o) {
        const ro = R[w.other].r * v.k + 6 * dpr;
        g.moveTo(X(v, w.o) + ro, Y(v, w.o));
        g.arc(X(v, w.o), Y(v, w.o), ro, 0, 2 * Math.PI);
      }
      g.globalAlpha = 0.4 + 0.6 * fade;
      g.setLineDash([]);
      g.strokeStyle = '#fff';
      g.lineWidth = 6 * dpr;
      g.stroke();
      g.setLineDash([5 * dpr, 3 * dpr]);
      g.strokeStyle = BAD;
      g.lineWidth = 3 * dpr;
      g.stroke();
      g.setLineDash([]);
      const label = '#' + (w.j + 1) + ' ' + w.kind + (w.o ? ': robots ' + w.robot + ', ' + w.other : ': robot ' + w.robot);
      g.font = 'bold ' + 12 * dpr + 'px system-ui, sans-serif';
      g.textBaseline = 'top';
      g.lineWidth = 3 * dpr;
      g.strokeStyle = '#fff';
      g.strokeText(label, ax + ra, ay + ra * 0.7);
      g.fillStyle = BAD;
      g.fillText(label, ax + ra, ay + ra * 0.7);
      g.globalAlpha = 1;
    }
  }
  $('time').textContent = 't = ' + now.toFixed(2) + ' s / ' + T.toFixed(2) + ' s';
  $('slider').value = String(now);
  for (const w of V) w.li.classList.toggle('now', Math.abs(now - w.time) <= NEAR);
  showInfo();
  if (!playing) probe();
}

// Test hook (docs/viewer.md): the pixel under robot 0's first position, as shown (the
// three layers composited like the page does).
const probeCanvas = document.createElement('canvas');
probeCanvas.width = probeCanvas.height = 1;
function probe() {
  if (!R.length) return;
  const v = VIEWS[0], r = R[0];
  const p = [r.p[0], r.p[1], r.p[2]];
  const x = Math.round(X(v, p)), y = Math.round(Y(v, p));
  const g = probeCanvas.getContext('2d', { willReadFrequently: true });
  g.globalAlpha = 1;
  g.drawImage(v.still, x, y, 1, 1, 0, 0, 1, 1);
  g.globalAlpha = TRAIL_ALPHA;
  g.drawImage(v.trail, x, y, 1, 1, 0, 0, 1, 1);
  g.globalAlpha = 1;
  g.drawImage(v.canvas, x, y, 1, 1, 0, 0, 1, 1);
  $('probe').textContent = JSON.stringify({ t: now, x, y, rgba: Array.from(g.getImageData(0, 0, 1, 1).data) });
}

const fmt = (a) => '[' + Array.from(a, (z) => z.toFixed(3)).join(', ') + ']';
function showInfo() {
  const i = hover >= 0 ? hover : selected;
  if (i < 0) {
    $('info').textContent = 'hover over or click a robot to see\nits state and control at this instant';
    return;
  }
  const r = R[i];
  const last = r.n - 1, k = r.k, s = r.s;
  // The state moves linearly inside an Euler step too (angles along the short way).
  const x = new Float64Array(r.sd);
  for (let c = 0; c < r.sd; c++) {
    const a = r.x[k * r.sd + c], b = r.x[Math.min(k + 1, last) * r.sd + c];
    x[c] = a + s * (r.ang.includes(c) ? wrap(b - a) : b - a);
  }
  const lines = ['robot ' + i + ': ' + r.type + ', radius ' + r.r];
  if (k < last) {
    lines.push('step ' + k + ' of ' + last + '  [' + r.t[k].toFixed(3) + ', ' + r.t[k + 1].toFixed(3) + '] s');
    lines.push('x = ' + fmt(x));
    lines.push('u = ' + fmt(r.u.subarray(k * r.cd, (k + 1) * r.cd)));
  } else {
    lines.push((now >= r.t[last] && last > 0 ? 'finished at ' : 'at rest, t = ') + r.t[last].toFixed(3) + ' s');
    lines.push('x = ' + fmt(x));
    lines.push('u = none (holds its last state)');
  }
  const mine = V.filter((w) => w.robot === i || (w.kind === 'collision' && w.other === i));
  if (mine.length) lines.push(mine.length + ' violation' + (mine.length > 1 ? 's' : '') + ' (see the list)');
  $('info').textContent = lines.join('\n');
}

function request() {
  if (!playing) drawFrame();
}
function seek(t) {
  now = Math.min(Math.max(Number.isFinite(t) ? t : 0, 0), T);
  request();
}
function setPlaying(on) {
  if (on && now >= T) now = 0;
  playing = on && T > 0;
  $('play').innerHTML = playing ? '&#10074;&#10074;' : '&#9654;';
  $('fps').textContent = '';
  if (playing) {
    lastFrame = fpsSince = performance.now();
    fpsFrames = 0;
    requestAnimationFrame(tick);
  } else drawFrame();
}
function tick(ts) {
  if (!playing) return;
  now += Math.max(0, ts - lastFrame) / 1000 * speed;
  lastFrame = ts;
  if (now >= T) {
    now = T;
    setPlaying(false);
    return;
  }
  drawFrame();
  fpsFrames++;
  if (ts - fpsSince >= 1000) {
    $('fps').textContent = Math.round(fpsFrames * 1000 / (ts - fpsSince)) + ' fps';
    fpsFrames = 0;
    fpsSince = ts;
  }
  requestAnimationFrame(tick);
}

// ---- page furniture ----
$('title').textContent = D.name || 'karc solution';
document.title = 'karc: ' + (D.name || 'solution');
const n = R.length;
const sum = [n + ' robot' + (n === 1 ? '' : 's'), 'planner ' + (D.planner || '?'),
  'makespan ' + (D.makespan ?? '?') + ' s', 'cost ' + (D.cost ?? '?') + ' s'];
$('summary').textContent = sum.join(' · ') + ' · ';
const verdict = document.createElement('span');
verdict.className = D.valid ? 'ok' : 'bad';
verdict.textContent = D.valid ? 'valid' : 'INVALID: ' + V.length + ' violation' + (V.length === 1 ? '' : 's');
$('summary').appendChild(verdict);
$('vhead').textContent = V.length ? 'Violations (click to jump)' : 'No violations: the checker accepts this solution.';
for (const w of V) {
  const li = document.createElement('li');
  li.textContent = w.msg;
  li.addEventListener('click', () => {
    setPlaying(false);
    if (w.robot >= 0 && w.robot < R.length) selected = w.robot;
    seek(w.time);
  });
  $('violations').appendChild(li);
  w.li = li;
}
$('slider').max = String(T);
$('slider').addEventListener('input', () => seek(parseFloat($('slider').value)));
$('play').addEventListener('click', () => setPlaying(!playing));
$('speed').addEventListener('change', () => { speed = parseFloat($('speed').value); });
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'SELECT') return;
  const dt = e.shiftKey ? 1 : 0.1;
  if (e.key === ' ') setPlaying(!playing);
  else if (e.key === 'ArrowRight') seek(now + dt);
  else if (e.key === 'ArrowLeft') seek(now - dt);
  else if (e.key === 'Home') seek(0);
  else if (e.key === 'End') seek(T);
  else return;
  e.preventDefault();
});

// The robot under the pointer: nearest footprint within a few pixels.
function pick(v, e) {
  const rect = v.canvas.getBoundingClientRect();
  const mx = (e.clientX - rect.left) * v.dpr, my = (e.clientY - rect.top) * v.dpr;
  let best = -1, bestD = Infinity;
  for (const r of R) {
    const d = Math.hypot(X(v, r.pos) - mx, Y(v, r.pos) - my) - Math.max(r.r * v.k, 2 * v.dpr);
    if (d < 4 * v.dpr && d < bestD) { best = r.i; bestD = d; }
  }
  return best;
}
for (const v of VIEWS) {
  v.canvas.addEventListener('mousemove', (e) => {
    const h = pick(v, e);
    const tip = $('tip');
    if (h >= 0) {
      tip.style.display = 'block';
      tip.style.left = e.clientX + 14 + 'px';
      tip.style.top = e.clientY + 10 + 'px';
      tip.textContent = 'robot ' + h;
    } else tip.style.display = 'none';
    if (h !== hover) { hover = h; request(); }
  });
  v.canvas.addEventListener('mouseleave', () => {
    $('tip').style.display = 'none';
    if (hover >= 0) { hover = -1; request(); }
  });
  v.canvas.addEventListener('click', (e) => { selected = pick(v, e); request(); });
}

// "#t=3.5" opens paused at that instant; without it the page plays from the start.
function fromHash() {
  const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(location.hash);
  if (m) { setPlaying(false); seek(parseFloat(m[1])); return true; }
  return false;
}
window.addEventListener('hashchange', fromHash);
window.addEventListener('resize', () => { layout(); request(); });
layout();
if (!fromHash()) setPlaying(true);
})();
