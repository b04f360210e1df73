// The formation replay player: decodes the run embedded in the page and
// plays it on one canvas. No external resources; everything is drawn here.
(function () {
  'use strict';

  const errors = [];
  // The test hook; filled in once the data is decoded.
  const hook = { errors: errors, frameCount: 0 };
  window.replay = hook;
  window.addEventListener('error', function (e) {
    errors.push(String(e.message || e));
  });
  window.addEventListener('unhandledrejection', function (e) {
    errors.push(String(e.reason));
  });

  function bytesOf(b64) {
    const s = atob(b64 || '');
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }

  // LEB128 varints, zigzag for signed ones; values stay below 2^53, so they
  // are assembled with multiplications, not 32-bit bit operations.
  function Reader(bytes) {
    this.b = bytes;
    this.p = 0;
  }
  Reader.prototype.u = function () {
    const b = this.b;
    let x = b[this.p++];
    if (x < 128) return x;
    let v = x & 127;
    let m = 128;
    do {
      x = b[this.p++];
      v += (x & 127) * m;
      m *= 128;
    } while (x >= 128);
    return v;
  };
  Reader.prototype.s = function () {
    const v = this.u();
    return v % 2 === 1 ? -(v + 1) / 2 : v / 2;
  };
  Reader.prototype.byte = function () {
    return this.b[this.p++];
  };

  const data = JSON.parse(document.getElementById('replay-data').textContent);
  const world = data.world;
  const N = data.robots.count;
  const F = data.frames.count;

  const roleNames = data.robots.roleNames;
  const models = data.robots.models;
  const roles = new Array(N);
  const modelOf = new Array(N);
  const goalOf = new Array(N);
  // Per-robot indices come as (value, run length) pairs.
  function runs(b64, out, map) {
    const r = new Reader(bytesOf(b64));
    let i = 0;
    while (i < N && r.p < r.b.length) {
      const v = map(r.u());
      for (let end = Math.min(i + r.u(), N); i < end; i++) out[i] = v;
    }
  }
  runs(data.robots.roles, roles, function (k) { return roleNames[k]; });
  runs(data.robots.modelIds, modelOf, function (k) { return models[k]; });
  runs(data.robots.goalIds, goalOf, function (k) { return k - 1; });
  const names = data.robots.names || Array.from({ length: N }, function (_, i) { return 'robot' + (i + 1); });

  const times = new Float64Array(F);
  {
    const r = new Reader(bytesOf(data.frames.times));
    let t = 0;
    for (let f = 0; f < F; f++) {
      t += r.s();
      times[f] = t / data.frames.timeScale;
    }
  }

  // Poses, frame-major: robot i in frame f at [f * N + i].
  const X = new Float32Array(F * N);
  const Y = new Float32Array(F * N);
  const TH = new Float32Array(F * N);
  {
    const r = new Reader(bytesOf(data.frames.poses));
    const ps = data.frames.posScale;
    const ts = data.frames.thetaScale;
    const half = Math.round(Math.PI * ts);
    const turn = 2 * half;
    const st = new Float64Array(N * 6);  // x, dx, y, dy, theta, dtheta
    for (let f = 0; f < F; f++) {
      for (let i = 0; i < N; i++) {
        const o = i * 6;
        st[o + 1] += r.s();
        st[o] += st[o + 1];
        st[o + 3] += r.s();
        st[o + 2] += st[o + 3];
        st[o + 5] += r.s();
        let q = st[o + 4] + st[o + 5];
        if (q > half) q -= turn;
        if (q < -half) q += turn;
        st[o + 4] = q;
        const k = f * N + i;
        X[k] = st[o] / ps;
        Y[k] = st[o + 2] / ps;
        TH[k] = q / ts;
      }
    }
  }

  let V = null;
  let W = null;
  if (data.frames.twists !== null) {
    V = new Float32Array(F * N);
    W = new Float32Array(F * N);
    const r = new Reader(bytesOf(data.frames.twists));
    const sc = data.frames.twistScale;
    const st = new Float64Array(N * 2);
    for (let f = 0; f < F; f++) {
      for (let i = 0; i < N; i++) {
        st[2 * i] += r.s();
        st[2 * i + 1] += r.s();
        V[f * N + i] = st[2 * i] / sc;
        W[f * N + i] = st[2 * i + 1] / sc;
      }
    }
  }

  // Beams: one byte per sensor per frame, range / max_range * 255, 255 = nothing.
  const sensorOffset = new Int32Array(N + 1);
  for (let i = 0; i < N; i++) sensorOffset[i + 1] = sensorOffset[i] + modelOf[i].sensors.length;
  const S = sensorOffset[N];
  let B = null;
  if (data.frames.beams !== null && S > 0) {
    B = new Uint8Array(F * S);
    const r = new Reader(bytesOf(data.frames.beams));
    const last = new Uint8Array(S).fill(255);
    for (let f = 0; f < F; f++) {
      for (let i = 0; i < N; i++) {
        const first = sensorOffset[i];
        const count = sensorOffset[i + 1] - first;
        for (let chunk = 0; chunk < count; chunk += 63) {
          const end = Math.min(count, chunk + 63);
          let mask = r.u();
          for (let s = chunk; s < end; s++) {
            if (mask % 2 === 1) last[first + s] = r.byte();
            mask = Math.floor(mask / 2);
          }
        }
      }
      B.set(last, f * S);
    }
  }

  // Colours as final.png has them: leader red, followers blue, every other
  // robot from a palette, then hues a golden angle apart, one per robot.
  const PALETTE = ['#1a9933', '#f28000', '#0099b3', '#8c541f', '#804dbf'];
  function hsv(h, s, v) {
    const i = Math.floor(h * 6);
    const f = h * 6 - i;
    const p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const c = [[v, t, p], [q, v, p], [p, v, t], [p, q, v], [t, p, v], [v, p, q]][i % 6];
    return '#' + c.map(function (x) { return Math.round(x * 255).toString(16).padStart(2, '0'); }).join('');
  }
  const colours = new Array(N);
  {
    let k = 0;
    for (let i = 0; i < N; i++) {
      if (roles[i] === 'leader') colours[i] = '#d91a1a';
      else if (roles[i] === 'follower') colours[i] = '#2659d9';
      else if (k < PALETTE.length) colours[i] = PALETTE[k++];
      else colours[i] = hsv((0.13 + 0.6180339887498949 * k++) % 1, 0.75, 0.8);
    }
  }
  function darker(hex) {
    const n = parseInt(hex.slice(1), 16);
    const c = [(n >> 16) & 255, (n >> 8) & 255, n & 255].map(function (x) { return Math.round(x * 0.6); });
    return 'rgb(' + c.join(',') + ')';
  }
  const outlines = colours.map(darker);

  // Links: every follower to its leader (the nearest, should there be several).
  const leaders = [];
  const followers = [];
  for (let i = 0; i < N; i++) {
    if (roles[i] === 'leader') leaders.push(i);
    else if (roles[i] === 'follower') followers.push(i);
  }
  const hasLinks = leaders.length > 0 && followers.length > 0;

  const canvas = document.getElementById('view');
  const ctx = canvas.getContext('2d');
  const bar = document.getElementById('bar');
  const playButton = document.getElementById('play');
  const slider = document.getElementById('slider');
  const timeLabel = document.getElementById('time');
  const speedSelect = document.getElementById('speed');
  const tip = document.getElementById('tip');
  const toggles = {
    trails: document.getElementById('trails'),
    beams: document.getElementById('beams'),
    links: document.getElementById('links'),
  };

  document.getElementById('title').textContent = data.title;
  const duration = F > 0 ? times[F - 1] - times[0] : 0;
  document.getElementById('stats').textContent =
    N + (N === 1 ? ' robot, ' : ' robots, ') + F + (F === 1 ? ' frame' : ' frames') +
    (F > 1 ? ', ' + duration.toFixed(1) + ' s' : '') + ', dt ' + data.dt + ' s';
  const notesList = document.getElementById('notes');
  for (const note of data.notes) {
    const li = document.createElement('li');
    li.textContent = note;
    notesList.appendChild(li);
  }

  toggles.trails.checked = N <= 500;
  toggles.beams.checked = B !== null && N <= 8;
  toggles.beams.disabled = B === null;
  if (B === null) toggles.beams.parentElement.title = S > 0 ? 'Beams were left out of this replay' : 'These robots have no sensors';
  toggles.links.checked = hasLinks;
  if (!hasLinks) document.getElementById('links-label').classList.add('hidden');

  slider.max = String(Math.max(F - 1, 0));
  slider.disabled = F < 2;

  // The view: world [m] to screen [CSS px], y up.
  const view = { scale: 50, cx: 0, cy: 0, w: 1, h: 1, dpr: 1 };
  function sx(x) { return (x - view.cx) * view.scale + view.w / 2; }
  function sy(y) { return view.h / 2 - (y - view.cy) * view.scale; }
  function wx(px) { return (px - view.w / 2) / view.scale + view.cx; }
  function wy(py) { return view.cy - (py - view.h / 2) / view.scale; }

  // The box to show: the arena's walls, else everything there is.
  function contentBox() {
    const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
    function add(x, y, r) {
      if (!isFinite(x) || !isFinite(y)) return;
      box.x0 = Math.min(box.x0, x - r); box.y0 = Math.min(box.y0, y - r);
      box.x1 = Math.max(box.x1, x + r); box.y1 = Math.max(box.y1, y + r);
    }
    if (world.bounds) {
      add(world.bounds[0], world.bounds[1], 0);
      add(world.bounds[2], world.bounds[3], 0);
      return box;
    }
    for (const p of world.polygons) for (let k = 0; k < p.length; k += 2) add(p[k], p[k + 1], 0);
    for (const c of world.circles) add(c[0], c[1], c[2]);
    if (world.map) {
      add(world.map.origin[0], world.map.origin[1], 0);
      add(world.map.origin[0] + world.map.size[0], world.map.origin[1] + world.map.size[1], 0);
    }
    for (const g of data.goals) add(g[0], g[1], g[2]);
    for (let k = 0; k < F * N; k++) add(X[k], Y[k], modelOf[k % N].radius);
    if (!(box.x0 <= box.x1)) return { x0: -1, y0: -1, x1: 1, y1: 1 };
    return box;
  }
  const box = contentBox();

  // Shows the whole content box between the top and the bottom bar, clear
  // of the info panel too unless that would shrink it.
  function fit() {
    const margin = 0.5;
    const bw = Math.max(box.x1 - box.x0 + 2 * margin, 1e-3);
    const bh = Math.max(box.y1 - box.y0 + 2 * margin, 1e-3);
    const panel = document.getElementById('info');
    // Below the box: the scale bar, then the control bar.
    const bottom = bar.offsetHeight + 44;
    function place(top) {
      const aw = Math.max(view.w - 24, 50), ah = Math.max(view.h - top - bottom, 50);
      view.scale = Math.min(aw / bw, ah / bh);
      view.cx = (box.x0 + box.x1) / 2;
      view.cy = (box.y0 + box.y1) / 2 - (bottom - top) / 2 / view.scale;
    }
    place(12);
    const left = sx(box.x0 - margin), top = sy(box.y1 + margin);
    if (left < panel.offsetLeft + panel.offsetWidth + 8 && top < panel.offsetTop + panel.offsetHeight + 8) {
      place(panel.offsetTop + panel.offsetHeight + 12);
    }
    invalidate();
  }

  function resize() {
    view.dpr = window.devicePixelRatio || 1;
    view.w = Math.max(window.innerWidth, 1);
    view.h = Math.max(window.innerHeight, 1);
    canvas.width = Math.round(view.w * view.dpr);
    canvas.height = Math.round(view.h * view.dpr);
    invalidate();
  }

  // Both caches cover the viewport and a margin round it at the current scale,
  // so panning within the margin only moves them; zooming redraws them.
  const cache = { valid: false, stale: true, scale: 0, dpr: 1, x0: 0, y1: 0, wpx: 0, hpx: 0 };
  const worldCanvas = document.createElement('canvas');
  let trailCanvas = document.createElement('canvas');
  let trailSpare = document.createElement('canvas');
  let trailsUpTo = -1;
  let sharpenTimer = 0;
  let mapCanvas = null;

  // The view changed: the caches are drawn again before they are used.
  function invalidate() {
    cache.stale = true;
    dirty = true;
  }

  function cacheCovers() {
    if (!cache.valid || cache.stale || cache.scale !== view.scale) return false;
    const left = (wx(0) - cache.x0) * view.scale;
    const top = (cache.y1 - wy(0)) * view.scale;
    return left >= 0 && top >= 0 && left + view.w <= cache.wpx && top + view.h <= cache.hpx;
  }

  function buildMap() {
    const m = world.map;
    const c = document.createElement('canvas');
    c.width = m.cols;
    c.height = m.rows;
    const cx = c.getContext('2d');
    const img = cx.createImageData(m.cols, m.rows);
    const r = new Reader(bytesOf(m.rle));
    let k = 0, occupied = false;
    const total = m.cols * m.rows;
    while (k < total && r.p < r.b.length) {
      const run = r.u();
      if (occupied) {
        for (let j = k; j < k + run && j < total; j++) {
          const col = j % m.cols, row = Math.floor(j / m.cols);
          const o = ((m.rows - 1 - row) * m.cols + col) * 4;  // row 0 is the bottom
          img.data[o] = 128; img.data[o + 1] = 128; img.data[o + 2] = 128; img.data[o + 3] = 255;
        }
      }
      k += run;
      occupied = !occupied;
    }
    cx.putImageData(img, 0, 0);
    return c;
  }

  // The caches' own transform: world to cache pixels.
  function setCacheTransform(c) {
    const s = view.scale * view.dpr;
    c.setTransform(s, 0, 0, -s, -cache.x0 * s, cache.y1 * s);
  }

  function drawWorld() {
    const c = worldCanvas.getContext('2d');
    c.setTransform(1, 0, 0, 1, 0, 0);
    const px = 1 / view.scale;  // one CSS pixel in metres
    c.fillStyle = world.bounds ? '#e9e9e9' : '#ffffff';
    c.fillRect(0, 0, worldCanvas.width, worldCanvas.height);
    setCacheTransform(c);
    if (world.bounds) {
      const b = world.bounds;
      c.fillStyle = '#ffffff';
      c.fillRect(b[0], b[1], b[2] - b[0], b[3] - b[1]);
    }
    if (world.map) {
      if (mapCanvas === null) mapCanvas = buildMap();
      const m = world.map;
      c.save();
      c.imageSmoothingEnabled = false;
      // The bitmap's first line is the map's top: flip back to image order.
      c.translate(m.origin[0], m.origin[1] + m.size[1]);
      c.scale(m.size[0] / m.cols, -m.size[1] / m.rows);
      c.drawImage(mapCanvas, 0, 0);
      c.restore();
    }
    c.beginPath();
    for (const p of world.polygons) {
      c.moveTo(p[0], p[1]);
      for (let k = 2; k < p.length; k += 2) c.lineTo(p[k], p[k + 1]);
      c.closePath();
    }
    for (const ci of world.circles) {
      c.moveTo(ci[0] + ci[2], ci[1]);
      c.arc(ci[0], ci[1], ci[2], 0, 2 * Math.PI);
      c.closePath();
    }
    c.fillStyle = '#808080';
    c.fill();
    c.strokeStyle = '#4d4d4d';
    c.lineWidth = clampPx(0.02, 1, 2.5) * px;
    c.stroke();
    if (world.bounds) {
      const b = world.bounds;
      c.strokeStyle = '#333333';
      c.lineWidth = clampPx(0.04, 1.5, 4) * px;
      c.strokeRect(b[0], b[1], b[2] - b[0], b[3] - b[1]);
    }
    // Goals: a diamond at the position, a circle of the tolerance.
    for (const g of data.goals) {
      c.beginPath();
      c.arc(g[0], g[1], g[2], 0, 2 * Math.PI);
      c.strokeStyle = '#e600e6';
      c.lineWidth = 1.5 * px;
      c.stroke();
      const d = Math.max(0.12, 6 * px);
      c.beginPath();
      c.moveTo(g[0], g[1] + d); c.lineTo(g[0] + d, g[1]); c.lineTo(g[0], g[1] - d); c.lineTo(g[0] - d, g[1]);
      c.closePath();
      c.fillStyle = '#e600e6';
      c.fill();
      c.strokeStyle = '#ffffff';
      c.lineWidth = 1 * px;
      c.stroke();
    }
  }

  // A width given in metres, kept within a pixel range.
  function clampPx(m, lo, hi) { return Math.min(Math.max(m * view.scale, lo), hi); }

  function rebuildCaches() {
    const old = { x0: cache.x0, y1: cache.y1, scale: cache.scale, dpr: cache.dpr };
    const keepTrails = cache.valid && trailsUpTo >= 0 && trailsUpTo !== Infinity && toggles.trails.checked;
    const mx = Math.round(view.w * 0.25), my = Math.round(view.h * 0.25);
    cache.scale = view.scale;
    cache.dpr = view.dpr;
    cache.x0 = wx(-mx);
    cache.y1 = wy(-my);
    cache.wpx = view.w + 2 * mx;
    cache.hpx = view.h + 2 * my;
    const tmp = trailSpare;
    trailSpare = trailCanvas;
    trailCanvas = tmp;
    for (const c of [worldCanvas, trailCanvas]) {
      c.width = Math.round(cache.wpx * view.dpr);
      c.height = Math.round(cache.hpx * view.dpr);
    }
    cache.valid = true;
    cache.stale = false;
    drawWorld();
    if (keepTrails) {
      // Redrawing long trails takes a while: while the view keeps changing
      // (a zoom by the wheel, a drag) the old ones are moved and scaled
      // into place, and drawn afresh once the view rests.
      const c = trailCanvas.getContext('2d');
      const k = (view.scale * view.dpr) / (old.scale * old.dpr);
      c.setTransform(1, 0, 0, 1, 0, 0);
      c.drawImage(trailSpare, (old.x0 - cache.x0) * view.scale * view.dpr, (cache.y1 - old.y1) * view.scale * view.dpr,
        trailSpare.width * k, trailSpare.height * k);
      clearTimeout(sharpenTimer);
      sharpenTimer = setTimeout(function () {
        trailsUpTo = Infinity;
        dirty = true;
      }, 250);
    } else {
      trailsUpTo = -1;
    }
  }

  const crowded = N > 200;
  // Adds frames (trailsUpTo, upTo] of every trail to the trail cache.
  function drawTrails(upTo) {
    const c = trailCanvas.getContext('2d');
    if (upTo < trailsUpTo) {
      clearTimeout(sharpenTimer);
      c.setTransform(1, 0, 0, 1, 0, 0);
      c.clearRect(0, 0, trailCanvas.width, trailCanvas.height);
      trailsUpTo = -1;
    }
    if (upTo <= trailsUpTo || F === 0) return;
    const first = Math.max(trailsUpTo, 0);
    const s = view.dpr;
    c.setTransform(s, 0, 0, s, 0, 0);
    c.lineWidth = crowded ? clampPx(0.01, 0.6, 1.2) : clampPx(0.02, 1, 2.5);
    c.lineJoin = 'round';
    c.lineCap = 'round';
    c.globalAlpha = crowded ? 0.45 : 0.8;
    const ox = (cache.x0 - view.cx) * view.scale + view.w / 2;  // cache origin on screen now
    const oy = view.h / 2 - (cache.y1 - view.cy) * view.scale;
    for (let i = 0; i < N; i++) {
      c.beginPath();
      let lx = sx(X[first * N + i]) - ox, ly = sy(Y[first * N + i]) - oy;
      c.moveTo(lx, ly);
      let pending = false, px = 0, py = 0;
      for (let f = first + 1; f <= upTo; f++) {
        const k = f * N + i;
        const x = sx(X[k]) - ox, y = sy(Y[k]) - oy;
        // Steps under half a pixel add only path length.
        if (Math.abs(x - lx) + Math.abs(y - ly) >= 0.5) {
          c.lineTo(x, y);
          lx = x; ly = y;
          pending = false;
        } else {
          pending = true; px = x; py = y;
        }
      }
      if (pending) c.lineTo(px, py);
      c.strokeStyle = colours[i];
      c.stroke();
    }
    c.globalAlpha = 1;
    trailsUpTo = upTo;
  }

  // Time: the frame shown and the time played, which runs between frames.
  let frame = 0;        // the last kept frame at or before simTime
  let simTime = F > 0 ? times[0] : 0;
  let playing = false;
  let speed = 1;
  let dirty = true;
  let lastTick = 0;

  function frameAt(t) {
    let lo = 0, hi = F - 1;
    if (F === 0 || t <= times[0]) return 0;
    if (t >= times[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  function setFrame(i) {
    if (F === 0) return;
    frame = Math.min(Math.max(Math.round(Number(i)) || 0, 0), F - 1);
    simTime = times[frame];
    slider.value = String(frame);
    render();
  }

  function setPlaying(on) {
    if (on && F > 1 && frame >= F - 1) setFrame(0);
    playing = on && F > 1;
    playButton.innerHTML = playing ? '&#10073;&#10073; Pause' : '&#9654; Play';
    lastTick = performance.now();
    dirty = true;
  }

  // Where robot i is drawn now: between its frames while playing.
  const pose = { x: 0, y: 0, th: 0 };
  function poseAt(i) {
    const k = frame * N + i;
    pose.x = X[k]; pose.y = Y[k]; pose.th = TH[k];
    if (frame + 1 < F && simTime > times[frame]) {
      const a = Math.min((simTime - times[frame]) / (times[frame + 1] - times[frame]), 1);
      const k2 = k + N;
      pose.x += (X[k2] - pose.x) * a;
      pose.y += (Y[k2] - pose.y) * a;
      let d = TH[k2] - pose.th;
      if (d > Math.PI) d -= 2 * Math.PI;
      if (d < -Math.PI) d += 2 * Math.PI;
      pose.th += d * a;
    }
    return pose;
  }

  const drawnX = new Float32Array(N);
  const drawnY = new Float32Array(N);
  const drawnTh = new Float32Array(N);

  function niceLength(target) {
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const m = target / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
  }

  function drawScaleBar() {
    const len = niceLength(120 / view.scale);
    const lpx = len * view.scale;
    const x1 = view.w - 20, x0 = x1 - lpx, y = view.h - bar.offsetHeight - 18;
    const label = (len >= 1 ? String(len) : len.toPrecision(1)) + ' m';
    ctx.lineJoin = 'miter';
    ctx.lineCap = 'square';
    ctx.beginPath();
    ctx.moveTo(x0, y - 6); ctx.lineTo(x0, y); ctx.lineTo(x1, y); ctx.lineTo(x1, y - 6);
    ctx.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx.lineWidth = 6;
    ctx.stroke();
    ctx.strokeStyle = '#1a1a1a';
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.lineCap = 'butt';
    ctx.font = '12px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.lineWidth = 4;
    ctx.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx.strokeText(label, (x0 + x1) / 2, y - 6);
    ctx.fillStyle = '#1a1a1a';
    ctx.fillText(label, (x0 + x1) / 2, y - 6);
  }

  // Each sensor along its axis: to its full range, faint, when it sees
  // nothing; to the reading, in the robot's colour with a red circle, when it
  // does. A hit also shades the sensor's cone up to the reading, since the
  // nearest echo may have come from anywhere in the cone, not only the axis.
  function drawBeams() {
    const base = frame * S;
    const misses = new Path2D();
    const hitPoints = new Path2D();
    const perRobot = [];
    const hitR = clampPx(0.025, 1.5, 3.5);
    for (let i = 0; i < N; i++) {
      const sensors = modelOf[i].sensors;
      if (sensors.length === 0) continue;
      const x = drawnX[i], y = drawnY[i], th = drawnTh[i];
      if (!isFinite(x) || !isFinite(y)) continue;
      const c = Math.cos(th), s = Math.sin(th);
      let lines = null, cones = null;
      for (let j = 0; j < sensors.length; j++) {
        const m = sensors[j];
        const ox = sx(x + c * m[0] - s * m[1]), oy = sy(y + s * m[0] + c * m[1]);
        const a = th + m[2];
        const q = B[base + sensorOffset[i] + j];
        const r = (q === 255 ? m[5] : q / 255 * m[5]) * view.scale;
        // Screen y runs down: angles turn the other way.
        const ex = ox + Math.cos(a) * r, ey = oy - Math.sin(a) * r;
        if (q === 255) {
          misses.moveTo(ox, oy);
          misses.lineTo(ex, ey);
          continue;
        }
        if (lines === null) { lines = new Path2D(); cones = new Path2D(); }
        lines.moveTo(ox, oy);
        lines.lineTo(ex, ey);
        if (m[3] > 0 && r > 2) {
          cones.moveTo(ox, oy);
          cones.arc(ox, oy, r, -a - m[3] / 2, -a + m[3] / 2);
          cones.closePath();
        }
        hitPoints.moveTo(ex + hitR, ey);
        hitPoints.arc(ex, ey, hitR, 0, 2 * Math.PI);
      }
      if (lines !== null) perRobot.push([i, lines, cones]);
    }
    ctx.lineWidth = clampPx(0.008, 0.6, 1.2);
    ctx.globalAlpha = N > 10 ? 0.07 : 0.12;
    ctx.strokeStyle = '#666666';
    ctx.stroke(misses);
    for (const [i, lines, cones] of perRobot) {
      ctx.fillStyle = colours[i];
      ctx.globalAlpha = 0.12;
      ctx.fill(cones);
      ctx.strokeStyle = colours[i];
      ctx.globalAlpha = 0.7;
      ctx.stroke(lines);
    }
    ctx.globalAlpha = 1;
    ctx.strokeStyle = '#e61a1a';
    ctx.lineWidth = clampPx(0.008, 0.8, 1.5);
    ctx.stroke(hitPoints);
  }

  function drawLinks() {
    ctx.beginPath();
    for (const fo of followers) {
      let best = -1, bestD = Infinity;
      for (const l of leaders) {
        const d = Math.hypot(drawnX[l] - drawnX[fo], drawnY[l] - drawnY[fo]);
        if (d < bestD) { bestD = d; best = l; }
      }
      if (best < 0 || !isFinite(bestD)) continue;
      ctx.moveTo(sx(drawnX[best]), sy(drawnY[best]));
      ctx.lineTo(sx(drawnX[fo]), sy(drawnY[fo]));
    }
    ctx.strokeStyle = 'rgba(26,166,51,0.9)';
    ctx.lineWidth = clampPx(0.02, 1, 2.5);
    ctx.setLineDash([6, 4]);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // Robots as dots written straight into a bitmap: a big swarm zoomed out
  // is tens of thousands of discs a few pixels wide, and pixel writes are
  // far cheaper than as many antialiased arcs.
  const dotColours = new Uint32Array(N);
  for (let i = 0; i < N; i++) {
    const c = parseInt(colours[i].slice(1), 16);
    // RGBA bytes in memory: a little-endian 32-bit word reads them as ABGR.
    dotColours[i] = ((255 << 24) | ((c & 255) << 16) | (c & 0xff00) | ((c >> 16) & 255)) >>> 0;
  }
  const dots = { canvas: null, image: null, words: null, radius: -1, offsets: [] };
  function drawDots(rDevice) {
    const w = canvas.width, h = canvas.height;
    if (dots.image === null || dots.image.width !== w || dots.image.height !== h) {
      dots.canvas = document.createElement('canvas');
      dots.canvas.width = w;
      dots.canvas.height = h;
      dots.image = new ImageData(w, h);
      dots.words = new Uint32Array(dots.image.data.buffer);
    }
    if (dots.radius !== rDevice) {
      dots.radius = rDevice;
      dots.offsets = [];
      const R = Math.ceil(rDevice);
      for (let dy = -R; dy <= R; dy++) {
        for (let dx = -R; dx <= R; dx++) if (dx * dx + dy * dy <= (rDevice + 0.3) * (rDevice + 0.3)) dots.offsets.push(dx, dy);
      }
    }
    const words = dots.words, off = dots.offsets, R = Math.ceil(rDevice), d = view.dpr;
    words.fill(0);
    for (let i = 0; i < N; i++) {
      const x = Math.round(sx(drawnX[i]) * d), y = Math.round(sy(drawnY[i]) * d);
      if (!(x >= -R && y >= -R && x < w + R && y < h + R)) continue;
      const c = dotColours[i];
      if (x >= R && y >= R && x < w - R && y < h - R) {
        for (let k = 0; k < off.length; k += 2) words[(y + off[k + 1]) * w + x + off[k]] = c;
      } else {
        for (let k = 0; k < off.length; k += 2) {
          const px = x + off[k], py = y + off[k + 1];
          if (px >= 0 && py >= 0 && px < w && py < h) words[py * w + px] = c;
        }
      }
    }
    dots.canvas.getContext('2d').putImageData(dots.image, 0, 0);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(dots.canvas, 0, 0);
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
  }

  function drawRobots() {
    const minR = crowded ? 1.5 : 2.5;
    if (N > 2000) {
      const r = Math.max(modelOf[0].radius * view.scale, minR);
      if (r * view.dpr <= 4) {
        drawDots(r * view.dpr);
        drawHovered(minR);
        return;
      }
    }
    const outline = clampPx(0.01, crowded ? 0.5 : 1, 1.5);
    // A crowd's outlines and heading lines go in one path each: thousands of
    // separate strokes would cost more than the discs themselves.
    const rims = crowded ? new Path2D() : null;
    const heads = crowded ? new Path2D() : null;
    for (let i = 0; i < N; i++) {
      const x = sx(drawnX[i]), y = sy(drawnY[i]);
      if (!isFinite(x) || !isFinite(y)) continue;
      const r = Math.max(modelOf[i].radius * view.scale, minR);
      if (x < -r || y < -r || x > view.w + r || y > view.h + r) continue;
      ctx.beginPath();
      ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fillStyle = colours[i];
      ctx.fill();
      const reach = r - 0.5 * outline;
      const hx = x + reach * Math.cos(drawnTh[i]), hy = y - reach * Math.sin(drawnTh[i]);
      if (crowded) {
        rims.moveTo(x + r, y);
        rims.arc(x, y, r, 0, 2 * Math.PI);
        if (r >= 3) {
          heads.moveTo(x, y);
          heads.lineTo(hx, hy);
        }
        continue;
      }
      ctx.lineWidth = outline;
      ctx.strokeStyle = outlines[i];
      ctx.stroke();
      if (r < 3) continue;
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(hx, hy);
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = Math.min(Math.max(0.18 * r, 1), 4);
      ctx.stroke();
    }
    if (crowded) {
      ctx.lineWidth = outline;
      ctx.strokeStyle = 'rgba(0,0,0,0.45)';
      ctx.stroke(rims);
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = Math.min(Math.max(0.18 * modelOf[0].radius * view.scale, 1), 4);
      ctx.stroke(heads);
    }
    drawHovered(minR);
  }

  // The robot under the mouse, ringed.
  function drawHovered(minR) {
    if (hovered < 0) return;
    const x = sx(drawnX[hovered]), y = sy(drawnY[hovered]);
    const r = Math.max(modelOf[hovered].radius * view.scale, minR);
    ctx.beginPath();
    ctx.arc(x, y, r + 1.5, 0, 2 * Math.PI);
    ctx.strokeStyle = '#000000';
    ctx.lineWidth = 2;
    ctx.stroke();
  }

  let lastDrawMs = 0;
  function render() {
    const t0 = performance.now();
    dirty = false;
    if (!cacheCovers()) rebuildCaches();
    // Where the caches sit on screen now, in device pixels.
    const ox = Math.round(((cache.x0 - view.cx) * view.scale + view.w / 2) * view.dpr);
    const oy = Math.round((view.h / 2 - (cache.y1 - view.cy) * view.scale) * view.dpr);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(worldCanvas, ox, oy);
    if (toggles.trails.checked && F > 0) {
      drawTrails(frame);
      ctx.drawImage(trailCanvas, ox, oy);
    }
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    if (F > 0) {
      for (let i = 0; i < N; i++) {
        const p = poseAt(i);
        drawnX[i] = p.x; drawnY[i] = p.y; drawnTh[i] = p.th;
      }
      pick();
      if (toggles.beams.checked && B !== null) drawBeams();
      if (toggles.links.checked && hasLinks) drawLinks();
      drawRobots();
    }
    drawScaleBar();
    updateLabels();
    lastDrawMs = performance.now() - t0;
  }

  function fmtTime(t) { return t.toFixed(t < 100 ? 2 : 1); }
  function updateLabels() {
    if (F === 0) {
      timeLabel.textContent = 'no frames';
      return;
    }
    timeLabel.textContent = 't = ' + fmtTime(simTime) + ' / ' + fmtTime(times[F - 1]) + ' s';
    if (playing) slider.value = String(frame);
    updateTip();
  }

  // Hover.
  let mouse = null;  // CSS px, or null when off the canvas
  let hovered = -1;

  // The robot under the mouse, the nearest if discs overlap.
  function pick() {
    hovered = -1;
    if (mouse === null || dragging) return;
    let best = Infinity;
    for (let i = 0; i < N; i++) {
      const dx = sx(drawnX[i]) - mouse.x, dy = sy(drawnY[i]) - mouse.y;
      const r = Math.max(modelOf[i].radius * view.scale, 6);
      const d = dx * dx + dy * dy;
      if (d <= r * r && d < best) { best = d; hovered = i; }
    }
  }

  function esc(s) {
    return String(s).replace(/[&<>"]/g, function (c) {
      return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c];
    });
  }

  function updateTip() {
    if (hovered < 0) {
      tip.hidden = true;
      return;
    }
    const i = hovered, k = frame * N + i;
    const th = drawnTh[i];
    const rows = [
      ['x', drawnX[i].toFixed(3), 'm'],
      ['y', drawnY[i].toFixed(3), 'm'],
      ['&theta;', (th * 180 / Math.PI).toFixed(1) + '&deg;', th.toFixed(3) + ' rad'],
    ];
    if (V !== null) {
      rows.push(['v', V[k].toFixed(3), 'm/s']);
      rows.push(['&omega;', W[k].toFixed(3), 'rad/s']);
    }
    if (goalOf[i] >= 0) {
      const g = data.goals[goalOf[i]];
      const d = Math.hypot(g[0] - drawnX[i], g[1] - drawnY[i]);
      rows.push(['goal', d.toFixed(2), 'm away, at (' + g[0] + ', ' + g[1] + ')']);
    }
    tip.innerHTML = '<span class="swatch" style="background:' + colours[i] + '"></span><b>' + esc(names[i]) +
      '</b> (id ' + i + ', ' + esc(roles[i]) + ')<table>' +
      rows.map(function (r) { return '<tr><td>' + r[0] + '</td><td class="v">' + r[1] + '</td><td>' + r[2] + '</td></tr>'; }).join('') +
      '</table>';
    tip.hidden = false;
    const pad = 14;
    let left = mouse.x + pad, top = mouse.y + pad;
    if (left + tip.offsetWidth > view.w - 4) left = mouse.x - pad - tip.offsetWidth;
    if (top + tip.offsetHeight > view.h - 4) top = mouse.y - pad - tip.offsetHeight;
    tip.style.left = Math.max(left, 4) + 'px';
    tip.style.top = Math.max(top, 4) + 'px';
  }

  // Input: drag to pan, wheel to zoom, the controls and the keyboard.
  let dragging = null;
  canvas.addEventListener('pointerdown', function (e) {
    dragging = { x: e.clientX, y: e.clientY, cx: view.cx, cy: view.cy };
    canvas.setPointerCapture(e.pointerId);
    canvas.classList.add('dragging');
    dirty = true;
  });
  canvas.addEventListener('pointermove', function (e) {
    mouse = { x: e.clientX, y: e.clientY };
    if (dragging) {
      view.cx = dragging.cx - (e.clientX - dragging.x) / view.scale;
      view.cy = dragging.cy + (e.clientY - dragging.y) / view.scale;
    }
    dirty = true;
  });
  function endDrag(e) {
    if (!dragging) return;
    dragging = null;
    canvas.classList.remove('dragging');
    if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
    dirty = true;
  }
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('pointerleave', function () {
    mouse = null;
    dirty = true;
  });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    const dy = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY;
    zoomAt(e.clientX, e.clientY, Math.exp(-dy * 0.0015));
  }, { passive: false });
  canvas.addEventListener('dblclick', fit);

  function zoomAt(px, py, factor) {
    const x = wx(px), y = wy(py);
    view.scale = Math.min(Math.max(view.scale * factor, 1e-4), 1e5);
    view.cx = x - (px - view.w / 2) / view.scale;
    view.cy = y + (py - view.h / 2) / view.scale;
    invalidate();
  }

  // Controls hand the keyboard back once used, so space always plays.
  function release(el) { el.blur(); }
  playButton.addEventListener('click', function () { setPlaying(!playing); release(playButton); });
  document.getElementById('fit').addEventListener('click', function (e) { fit(); release(e.currentTarget); });
  slider.addEventListener('input', function () { setFrame(slider.value); });
  slider.addEventListener('change', function () { release(slider); });
  speedSelect.addEventListener('change', function () {
    speed = Number(speedSelect.value);
    release(speedSelect);
  });
  for (const name in toggles) {
    toggles[name].addEventListener('change', function () {
      if (name === 'trails') trailsUpTo = Infinity;  // redraw from the start
      dirty = true;
      release(toggles[name]);
    });
  }
  function toggle(name) {
    const el = toggles[name];
    if (el.disabled || (name === 'links' && !hasLinks)) return;
    el.checked = !el.checked;
    el.dispatchEvent(new Event('change'));
  }
  window.addEventListener('keydown', function (e) {
    if (e.target === speedSelect || e.ctrlKey || e.metaKey || e.altKey) return;
    const onSlider = e.target === slider;
    switch (e.key) {
      case ' ': e.preventDefault(); setPlaying(!playing); break;
      case 'ArrowRight': if (!onSlider) { e.preventDefault(); setFrame(frame + 1); } break;
      case 'ArrowLeft': if (!onSlider) { e.preventDefault(); setFrame(frame - 1); } break;
      case 'Home': e.preventDefault(); setFrame(0); break;
      case 'End': e.preventDefault(); setFrame(F - 1); break;
      case '+': case '=': zoomAt(view.w / 2, view.h / 2, 1.25); break;
      case '-': zoomAt(view.w / 2, view.h / 2, 0.8); break;
      case 'f': fit(); break;
      case 't': toggle('trails'); break;
      case 'b': toggle('beams'); break;
      case 'l': toggle('links'); break;
      default: return;
    }
  });
  window.addEventListener('resize', function () {
    resize();
    dirty = true;
  });

  function tick(now) {
    if (playing) {
      simTime += (now - lastTick) / 1000 * speed;
      if (simTime >= times[F - 1]) {
        simTime = times[F - 1];
        frame = F - 1;
        setPlaying(false);
        slider.value = String(frame);
      } else {
        frame = frameAt(simTime);
      }
      dirty = true;
    }
    lastTick = now;
    if (dirty) render();
    requestAnimationFrame(tick);
  }

  resize();
  fit();
  render();
  requestAnimationFrame(tick);

  // The test hook, for the browser test and for anyone scripting the page.
  hook.frameCount = F;
  hook.robotCount = N;
  hook.notes = data.notes.slice();
  hook.setFrame = setFrame;
  hook.frame = function () { return frame; };
  hook.time = function () { return simTime; };
  hook.play = function () { setPlaying(true); };
  hook.pause = function () { setPlaying(false); };
  hook.isPlaying = function () { return playing; };
  hook.setSpeed = function (s) { speed = Number(s); speedSelect.value = String(s); };
  hook.setLayer = function (name, on) {
    if (toggles[name].checked !== Boolean(on)) toggle(name);
    render();
  };
  hook.layers = function () {
    return { trails: toggles.trails.checked, beams: toggles.beams.checked, links: toggles.links.checked };
  };
  // Robot id's centre on the page [CSS px] in the current frame.
  hook.robotScreenPosition = function (id) {
    if (id < 0 || id >= N || F === 0) return null;
    const p = poseAt(id);
    return { x: sx(p.x), y: sy(p.y) };
  };
  hook.lastDrawMs = function () { return lastDrawMs; };
  // Draws frames first .. first + count - 1 (wrapping) and returns the mean
  // time of one draw [ms], for performance checks.
  // With flush, each draw also waits for the pixels (reading one back), so
  // the time includes rasterizing, not only issuing the drawing commands.
  hook.timeDraw = function (count, first, flush) {
    const n = Math.max(1, count | 0);
    let total = 0;
    for (let j = 0; j < n; j++) {
      const t0 = performance.now();
      setFrame(((first | 0) + j) % Math.max(F, 1));
      if (flush) ctx.getImageData(0, 0, 1, 1);
      total += performance.now() - t0;
    }
    return total / n;
  };
  hook.ready = true;
})();
