// braitenberg viewer: draws the world, the robot, its sonars and trail; sends commands.
// Plain JavaScript, no libraries. The state the page works from is window.viewerState;
// window.viewer holds the coordinate helpers (used by the browser tests too).
(() => {
  "use strict";

  const $ = (id) => document.getElementById(id);
  const COLORS = ["#2f6fdf", "#d9480f", "#2b8a3e", "#ae3ec9", "#e67700", "#0c8599", "#c2255c", "#5c940d"];
  const HISTORY_S = 30;          // live plots show the last 30 s of simulated time
  const HISTORY_MAX = 3000;      // samples kept per series
  const HANDLE_GAP_PX = 22;      // heading handle distance beyond the footprint

  const S = {
    info: null,        // /api/info
    mode: null,        // "live" | "replay"
    world: null,       // current world geometry
    worldVersion: -1,
    frame: null,       // latest frame: t_s, posture, steer_rad, sonar, gains, emotions, behaviors, ...
    frames: 0,         // frames received (live) or drawn (replay)
    trail: [],         // [x, y] or null (a break)
    trailPoints: 0,
    trailEpoch: -1,
    showTrails: true,
    connected: false,
    lastError: null,
    history: { t: [], series: {} },
    replay: null,      // the recorded columns
    replayIndex: 0,
    playing: false,
    drag: null,        // {kind: "robot"|"rotate"|"goal"|"obstacle", index, preview}
    commandsSent: 0,
    zoom: { factor: 1, pan: [0, 0] },
  };
  window.viewerState = S;

  // ------------------------------------------------------------------ view transform

  const canvas = $("world");
  const ctx = canvas.getContext("2d");
  let view = { scale: 1, ox: 0, oy: 0, w: 1, h: 1 };

  function fit() {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(r.width));
    const h = Math.max(1, Math.round(r.height));
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const b = bounds();
    const margin = 0.5;
    const bw = b[2] - b[0] + 2 * margin;
    const bh = b[3] - b[1] + 2 * margin;
    const base = Math.min(w / bw, h / bh);
    const z = S.zoom.factor, pan = S.zoom.pan;
    view = {
      scale: z * base,
      ox: pan[0] + z * ((w - base * (b[2] - b[0])) / 2 - base * b[0]),
      oy: pan[1] + z * ((h + base * (b[3] - b[1])) / 2 + base * b[1]),
      w, h, dpr,
    };
  }

  // Mouse wheel zooms about the pointer; dragging empty space pans; double-click resets.
  function zoomAt(cx, cy, f) {
    const z = Math.min(40, Math.max(0.5, S.zoom.factor * f));
    const g = z / S.zoom.factor;
    S.zoom.pan = [cx - (cx - S.zoom.pan[0]) * g, cy - (cy - S.zoom.pan[1]) * g];
    S.zoom.factor = z;
    requestDraw();
  }

  function bounds() {
    const b = S.world && S.world.bounds;
    if (b && b.length === 4 && b.every(Number.isFinite) && b[2] > b[0] && b[3] > b[1]) return b;
    return [0, 0, 20, 20];
  }

  function worldToCanvas(x, y) { return [view.ox + view.scale * x, view.oy - view.scale * y]; }
  function canvasToWorld(px, py) { return [(px - view.ox) / view.scale, (view.oy - py) / view.scale]; }
  function body(p, bx, by) {
    const c = Math.cos(p[2]), s = Math.sin(p[2]);
    return [p[0] + c * bx - s * by, p[1] + s * bx + c * by];
  }

  // ------------------------------------------------------------------ drawing

  function shownPosture() {
    const d = S.drag;
    if (d && (d.kind === "robot" || d.kind === "rotate") && d.preview) return d.preview;
    return S.frame ? S.frame.posture : null;
  }

  function robotRadius() { return S.info ? S.info.robot.radius_m : 0.35; }
  function handlePoint(p) { return body(p, robotRadius() + HANDLE_GAP_PX / view.scale, 0); }
  function editable() { return S.mode === "live" && S.frame && S.frame.run !== "running"; }

  function draw() {
    if (!S.info) return;
    fit();
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    ctx.fillStyle = "#fbfbf8";
    ctx.fillRect(0, 0, view.w, view.h);
    // world transform: metres, y up
    ctx.save();
    ctx.translate(view.ox, view.oy);
    ctx.scale(view.scale, -view.scale);
    const px = 1 / view.scale;   // one CSS pixel in metres
    drawGrid(px);
    drawWorld(px);
    drawCurrentGoal(px);
    if (S.showTrails) drawTrail(px);
    const p = shownPosture();
    if (p && S.frame) {
      drawSonars(p, px);
      drawRobot(p, px);
    }
    ctx.restore();
    drawScaleBar();
  }

  function drawGrid(px) {
    const b = bounds();
    ctx.lineWidth = px;
    ctx.strokeStyle = "#ecebe4";
    ctx.beginPath();
    for (let x = Math.ceil(b[0]); x <= b[2]; x += 1) { ctx.moveTo(x, b[1]); ctx.lineTo(x, b[3]); }
    for (let y = Math.ceil(b[1]); y <= b[3]; y += 1) { ctx.moveTo(b[0], y); ctx.lineTo(b[2], y); }
    ctx.stroke();
  }

  function obstaclePosition(o, i) {
    const d = S.drag;
    if (d && d.kind === "obstacle" && d.index === i && d.preview) return d.preview;
    return o.center;
  }

  function goalPosition(g, i) {
    const d = S.drag;
    if (d && d.kind === "goal" && d.index === i && d.preview) return d.preview;
    return g.at;
  }

  function drawWorld(px) {
    const w = S.world || {};
    ctx.lineCap = "round";
    ctx.strokeStyle = "#344054";
    ctx.lineWidth = 3 * px;
    ctx.beginPath();
    for (const seg of w.walls || []) {
      ctx.moveTo(seg[0][0], seg[0][1]);
      ctx.lineTo(seg[1][0], seg[1][1]);
    }
    ctx.stroke();
    (w.obstacles || []).forEach((o, i) => {
      const c = obstaclePosition(o, i);
      const dx = c[0] - o.center[0], dy = c[1] - o.center[1];
      ctx.fillStyle = "#7a5c3e";
      ctx.strokeStyle = "#4a3826";
      ctx.lineWidth = px;
      ctx.beginPath();
      if (o.kind === "polygon" && o.points && o.points.length > 2) {
        o.points.forEach((q, k) => (k ? ctx.lineTo(q[0] + dx, q[1] + dy) : ctx.moveTo(q[0] + dx, q[1] + dy)));
        ctx.closePath();
      } else {
        ctx.arc(c[0], c[1], Math.max(o.radius || 0, 4 * px), 0, 2 * Math.PI);
      }
      ctx.fill();
      ctx.stroke();
      if (o.kind === "point") {   // the thesis's point obstacle: mark the point itself
        ctx.strokeStyle = "#fff";
        ctx.beginPath();
        ctx.moveTo(c[0] - 3 * px, c[1]); ctx.lineTo(c[0] + 3 * px, c[1]);
        ctx.moveTo(c[0], c[1] - 3 * px); ctx.lineTo(c[0], c[1] + 3 * px);
        ctx.stroke();
      }
    });
    const current = S.frame && Number.isFinite(S.frame.goal_index) ? S.frame.goal_index : 0;
    (w.goals || []).forEach((g, i) => {
      const c = goalPosition(g, i);
      const r = Math.max(g.radius || 0.5, 5 * px);
      ctx.fillStyle = i === current ? "rgba(43,138,62,0.22)" : "rgba(43,138,62,0.08)";
      ctx.strokeStyle = "#2b8a3e";
      ctx.lineWidth = (i === current ? 2 : 1) * px;
      ctx.setLineDash([4 * px, 3 * px]);
      ctx.beginPath();
      ctx.arc(c[0], c[1], r, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.beginPath();
      ctx.moveTo(c[0] - 6 * px, c[1]); ctx.lineTo(c[0] + 6 * px, c[1]);
      ctx.moveTo(c[0], c[1] - 6 * px); ctx.lineTo(c[0], c[1] + 6 * px);
      ctx.stroke();
    });
  }

  function drawCurrentGoal(px) {   // where the robot is heading (a moving target too)
    const g = S.frame && S.frame.goal;
    if (!g || !Number.isFinite(g[0]) || !Number.isFinite(g[1])) return;
    const r = 5 * px;
    ctx.fillStyle = "#2b8a3e";
    ctx.beginPath();
    ctx.moveTo(g[0], g[1] + r); ctx.lineTo(g[0] + r, g[1]); ctx.lineTo(g[0], g[1] - r); ctx.lineTo(g[0] - r, g[1]);
    ctx.closePath();
    ctx.fill();
  }

  function drawTrail(px) {
    let pts = S.trail;
    if (S.mode === "replay" && S.replay) pts = replayTrail();
    if (!pts.length) return;
    ctx.strokeStyle = "rgba(47,111,223,0.75)";
    ctx.lineWidth = 1.5 * px;
    ctx.lineJoin = "round";
    ctx.beginPath();
    let pen = false;
    for (const q of pts) {
      if (!q) { pen = false; continue; }
      if (pen) ctx.lineTo(q[0], q[1]); else { ctx.moveTo(q[0], q[1]); pen = true; }
    }
    ctx.stroke();
  }

  function drawSonars(p, px) {
    const layout = S.info.sensors || {};
    const sonar = S.frame.sonar || {};
    for (const [key, color] of [["wall", "43,138,62"], ["obstacle", "217,72,15"]]) {
      const specs = layout[key] || [];
      const ranges = sonar[key] || [];
      specs.forEach((s, i) => {
        const r = ranges[i];
        const o = body(p, s.x_m, s.y_m);
        const a = p[2] + s.angle_rad;
        const half = (s.beam_rad || 0) / 2;
        const max = s.max_range_m;
        const echo = Number.isFinite(r) && r < max - 1e-9;
        const len = Number.isFinite(r) ? Math.min(r, max) : max;
        ctx.beginPath();
        ctx.moveTo(o[0], o[1]);
        ctx.arc(o[0], o[1], len, a - half, a + half);
        ctx.closePath();
        ctx.fillStyle = `rgba(${color},${echo ? 0.18 : 0.05})`;
        ctx.fill();
        ctx.strokeStyle = `rgba(${color},${echo ? 0.8 : 0.25})`;
        ctx.lineWidth = px;
        ctx.stroke();
        if (echo) {  // the echo: the arc at the measured range
          ctx.lineWidth = 2.5 * px;
          ctx.beginPath();
          ctx.arc(o[0], o[1], len, a - half, a + half);
          ctx.stroke();
        }
      });
    }
  }

  function footprintPath(p) {
    const f = S.info.robot.footprint || {};
    ctx.beginPath();
    if (f.kind === "rectangle") {
      const l = f.length_m / 2, w = f.width_m / 2, ox = f.offset_x_m || 0;
      [[ox + l, w], [ox - l, w], [ox - l, -w], [ox + l, -w]].forEach((q, k) => {
        const c = body(p, q[0], q[1]);
        k ? ctx.lineTo(c[0], c[1]) : ctx.moveTo(c[0], c[1]);
      });
      ctx.closePath();
    } else if (f.kind === "polygon" && f.points_m && f.points_m.length > 2) {
      f.points_m.forEach((q, k) => {
        const c = body(p, q[0], q[1]);
        k ? ctx.lineTo(c[0], c[1]) : ctx.moveTo(c[0], c[1]);
      });
      ctx.closePath();
    } else {
      ctx.arc(p[0], p[1], f.radius_m || robotRadius(), 0, 2 * Math.PI);
    }
  }

  function drawRobot(p, px) {
    const robot = S.info.robot;
    const ghost = S.drag && (S.drag.kind === "robot" || S.drag.kind === "rotate");
    footprintPath(p);
    ctx.fillStyle = ghost ? "rgba(47,111,223,0.15)" : "rgba(52,64,84,0.12)";
    ctx.fill();
    ctx.strokeStyle = "#344054";
    ctx.lineWidth = 1.5 * px;
    ctx.stroke();
    // wheels, rotated by their steer angles
    const steer = S.frame.steer_rad || [];
    const len = Math.min(2 * robot.wheel_radius_m, robot.radius_m) * 0.8;
    const wid = Math.max(0.05, len * 0.25);
    robot.wheels_m.forEach((wpos, i) => {
      const c = body(p, wpos[0], wpos[1]);
      const a = p[2] + (Number.isFinite(steer[i]) ? steer[i] : 0);
      ctx.save();
      ctx.translate(c[0], c[1]);
      ctx.rotate(a);
      ctx.fillStyle = "#1f2328";
      ctx.fillRect(-len / 2, -wid / 2, len, wid);
      ctx.restore();
    });
    // heading
    const nose = body(p, robot.radius_m, 0);
    ctx.strokeStyle = "#c0362c";
    ctx.lineWidth = 2 * px;
    ctx.beginPath();
    ctx.moveTo(p[0], p[1]);
    ctx.lineTo(nose[0], nose[1]);
    ctx.stroke();
    if (editable()) {   // the rotation handle
      const h = handlePoint(p);
      ctx.strokeStyle = "#2f6fdf";
      ctx.lineWidth = px;
      ctx.setLineDash([3 * px, 3 * px]);
      ctx.beginPath();
      ctx.moveTo(nose[0], nose[1]);
      ctx.lineTo(h[0], h[1]);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = "#2f6fdf";
      ctx.beginPath();
      ctx.arc(h[0], h[1], 6 * px, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  function drawScaleBar() {
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    const m = view.scale >= 40 ? 1 : 5;
    const x = view.w - 12 - m * view.scale, y = 18;
    ctx.strokeStyle = "#667085";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y); ctx.lineTo(x + m * view.scale, y);
    ctx.stroke();
    ctx.fillStyle = "#667085";
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillText(`${m} m`, x, y + 13);
  }

  // ------------------------------------------------------------------ plots

  function plot(cv, series, cursor) {
    const r = cv.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(r.width)), h = Math.max(1, Math.round(r.height));
    if (cv.width !== w * dpr || cv.height !== h * dpr) { cv.width = w * dpr; cv.height = h * dpr; }
    const c = cv.getContext("2d");
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.fillStyle = "#fff";
    c.fillRect(0, 0, w, h);
    let t0 = Infinity, t1 = -Infinity, lo = Infinity, hi = -Infinity;
    for (const s of series) {
      for (let i = 0; i < s.t.length; i++) {
        const v = s.v[i];
        if (!Number.isFinite(v) || !Number.isFinite(s.t[i])) continue;
        if (s.t[i] < t0) t0 = s.t[i];
        if (s.t[i] > t1) t1 = s.t[i];
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    c.font = "10px system-ui, sans-serif";
    if (!(t1 > t0) || !Number.isFinite(lo)) {
      c.fillStyle = "#98a2b3";
      c.fillText(series.length ? "no data yet" : "none in this scenario", 6, 14);
      return;
    }
    if (hi - lo < 1e-9) { hi += 0.5; lo -= 0.5; }
    const pad = (hi - lo) * 0.08;
    lo -= pad; hi += pad;
    const L = 30, R = 4, T = 4, B = 14;
    const X = (t) => L + ((t - t0) / (t1 - t0)) * (w - L - R);
    const Y = (v) => T + (1 - (v - lo) / (hi - lo)) * (h - T - B);
    c.strokeStyle = "#eaecf0";
    c.lineWidth = 1;
    c.beginPath();
    if (lo < 0 && hi > 0) { c.moveTo(L, Y(0)); c.lineTo(w - R, Y(0)); }
    c.stroke();
    c.fillStyle = "#667085";
    c.fillText(hi.toFixed(2), 2, T + 8);
    c.fillText(lo.toFixed(2), 2, h - B);
    c.fillText(`${t0.toFixed(1)} s`, L, h - 2);
    const endLabel = `${t1.toFixed(1)} s`;
    c.fillText(endLabel, w - R - c.measureText(endLabel).width, h - 2);
    series.forEach((s, k) => {
      c.strokeStyle = COLORS[k % COLORS.length];
      c.lineWidth = 1.3;
      c.beginPath();
      let pen = false;
      const stride = Math.max(1, Math.floor(s.t.length / (2 * w)));
      for (let i = 0; i < s.t.length; i += stride) {
        const v = s.v[i];
        if (!Number.isFinite(v)) { pen = false; continue; }
        const x = X(s.t[i]), y = Y(v);
        if (pen) c.lineTo(x, y); else { c.moveTo(x, y); pen = true; }
      }
      c.stroke();
      c.fillStyle = COLORS[k % COLORS.length];
      c.fillText(s.name, L + 4 + (k % 3) * ((w - L) / 3), T + 10 + Math.floor(k / 3) * 11);
    });
    if (Number.isFinite(cursor)) {
      c.strokeStyle = "#c0362c";
      c.beginPath();
      c.moveTo(X(cursor), T); c.lineTo(X(cursor), h - B);
      c.stroke();
    }
  }

  // One plot sample from the server: {t_s, gains, emotions, steer_rad}.
  function historyPush(f) {
    const H = S.history;
    const t = f.t_s;
    if (H.t.length && t < H.t[H.t.length - 1]) { H.t = []; H.series = {}; }   // a reset
    if (H.t.length && t === H.t[H.t.length - 1]) return;
    H.t.push(t);
    const add = (key, v) => {
      if (!H.series[key]) H.series[key] = new Array(H.t.length - 1).fill(null);
      H.series[key].push(Number.isFinite(v) ? v : null);
    };
    for (const [k, v] of Object.entries(f.emotions || {})) add(`emotion.${k}`, v);
    for (const [k, v] of Object.entries(f.gains || {})) add(`gain.${k}`, v);
    for (const [k, v] of Object.entries(f.steer_rad || {})) add(`steer.${k}`, v);
    for (const arr of Object.values(H.series)) while (arr.length < H.t.length) arr.push(null);
    let cut = 0;
    while (cut < H.t.length - 1 && (t - H.t[cut] > HISTORY_S || H.t.length - cut > HISTORY_MAX)) cut++;
    if (cut > 0) {
      H.t.splice(0, cut);
      for (const arr of Object.values(H.series)) arr.splice(0, cut);
    }
  }

  function drawPlots() {
    if (!S.info) return;
    const groups = [
      ["plot-emotions", "emotion.", S.info.emotions],
      ["plot-gains", "gain.", S.info.behaviors],
      ["plot-behaviors", "steer.", S.info.behaviors],
    ];
    for (const [id, prefix, names] of groups) {
      let series;
      let cursor;
      if (S.mode === "replay" && S.replay) {
        const R = S.replay;
        const src = prefix === "emotion." ? R.emotions : prefix === "gain." ? R.gains : null;
        series = names.map((n) => ({
          name: n,
          t: R.t_s,
          v: (src ? src[n] : (R.behaviors[n] || {}).steer_rad) || [],
        }));
        cursor = R.t_s[S.replayIndex];
      } else {
        const H = S.history;
        series = names.map((n) => ({ name: n, t: H.t, v: H.series[prefix + n] || [] }));
      }
      plot($(id), series, cursor);
    }
  }

  // ------------------------------------------------------------------ side panel

  const sliders = {};   // behaviour -> {input, out, busyUntil}

  function buildSliders() {
    const box = $("gain-sliders");
    box.textContent = "";
    const gains = (S.frame && S.frame.gains) || {};
    for (const name of S.info.behaviors) {
      const row = document.createElement("div");
      row.className = "gain";
      const label = document.createElement("label");
      label.textContent = name;
      label.htmlFor = `gain-${name}`;
      label.title = name;
      const input = document.createElement("input");
      input.type = "range";
      input.id = `gain-${name}`;
      input.dataset.behavior = name;
      input.min = "0";
      const g = Number.isFinite(gains[name]) ? gains[name] : 1;
      input.max = String(Math.max(5, Math.ceil(2 * g)));
      input.step = "0.05";
      input.value = String(g);
      const out = document.createElement("span");
      out.textContent = g.toFixed(2);
      row.append(label, input, out);
      box.append(row);
      const entry = { input, out, busyUntil: 0, timer: null };
      sliders[name] = entry;
      if (S.mode !== "live" || !S.info.gains_settable) {
        input.disabled = true;
        input.title = S.mode === "live" ? "the emotions set the gains in this scenario" : "recorded gains";
        continue;
      }
      const sendGain = () => {
        entry.timer = null;
        send({ type: "set_gain", name, value: Number(input.value) });
      };
      input.addEventListener("input", () => {
        entry.busyUntil = performance.now() + 1500;
        out.textContent = Number(input.value).toFixed(2);
        if (!entry.timer) entry.timer = setTimeout(sendGain, 60);
      });
      input.addEventListener("change", () => {
        entry.busyUntil = performance.now() + 1500;
        if (entry.timer) { clearTimeout(entry.timer); }
        sendGain();
      });
    }
  }

  function gainNote() {
    if (S.mode === "live" && !S.info.gains_settable && S.info.behaviors.length) {
      const p = document.createElement("p");
      p.id = "gain-note";
      p.textContent = "The emotions set the gains in this scenario; the sliders follow them.";
      $("gain-sliders").append(p);
    }
  }

  function updateSliders(gains) {
    const now = performance.now();
    for (const [name, e] of Object.entries(sliders)) {
      const g = gains ? gains[name] : undefined;
      if (!Number.isFinite(g) || now < e.busyUntil || document.activeElement === e.input && e.timer) continue;
      if (g > Number(e.input.max)) e.input.max = String(Math.ceil(g));
      e.input.value = String(g);
      e.out.textContent = g.toFixed(2);
    }
  }

  function fmt(v, d = 3) { return Number.isFinite(v) ? v.toFixed(d) : "-"; }

  function updatePanel() {
    const f = S.frame;
    if (!f) return;
    const p = f.posture;
    let status;
    if (S.mode === "live") {
      status = `${f.run}${f.end ? ` (${f.end})` : ""} · t = ${fmt(f.t_s, 2)} s · tick ${f.ticks}` +
        ` · ${f.speed}${S.connected ? "" : " · reconnecting..."}`;
      if (f.error) status += ` · error: ${f.error}`;
    } else {
      status = `replay · t = ${fmt(f.t_s, 2)} s · row ${S.replayIndex + 1} of ${S.info.rows}` +
        ` · ended: ${S.info.end}`;
    }
    $("status").textContent = status;
    const lines = [
      `x ${fmt(p[0])} m   y ${fmt(p[1])} m   heading ${fmt((p[2] * 180) / Math.PI, 1)} deg`,
      `steer [deg] ${(f.steer_rad || []).map((a) => fmt((a * 180) / Math.PI, 1)).join("  ")}`,
    ];
    if (f.cmd && Object.keys(f.cmd).length) {
      lines.push(`command ${Object.entries(f.cmd).map(([k, v]) => `${k} ${fmt(v)}`).join("  ")}`);
    }
    const son = (f.sonar && f.sonar.obstacle) || [];
    if (son.length) lines.push(`sonars [m] ${son.map((r) => fmt(r, 2)).join("  ")}`);
    lines.push(`trail ${S.trailPoints} points`);
    $("readout").textContent = lines.join("\n");
    if (S.mode === "live") {
      const running = f.run === "running";
      $("btn-start").disabled = running;
      $("btn-pause").disabled = !running;
      const canStep = f.run === "stopped" || f.run === "paused";
      $("btn-step").disabled = !canStep;
      $("btn-step-n").disabled = !canStep;
      if (document.activeElement !== $("speed")) $("speed").value = f.speed;
      canvas.style.cursor = running ? "default" : "grab";
    }
    updateSliders(f.gains);
  }

  let lastEventsKey = "";
  function updateEvents(events) {
    const key = events.length ? `${events.length}:${events[events.length - 1].t_s}:${events[events.length - 1].id}` : "";
    if (key === lastEventsKey) return;
    lastEventsKey = key;
    const ol = $("events");
    ol.textContent = "";
    for (const e of events.slice(-50).reverse()) {
      const li = document.createElement("li");
      let what = e.kind;
      if (e.kind === "collision" && e.at_m) what = `collision at (${fmt(e.at_m[0], 2)}, ${fmt(e.at_m[1], 2)})`;
      if (e.kind === "goal_reached") what = `goal ${e.goal} reached`;
      if (e.kind === "emotion_switch") {
        const name = S.info.emotions[e.emotion];
        what = `emotion ${name !== undefined ? name : e.emotion} dominant`;
      }
      li.textContent = `${fmt(e.t_s, 2)} s: ${what}`;
      ol.append(li);
    }
  }

  let messageTimer = null;
  function showMessage(text) {
    S.lastError = text;
    $("message").textContent = text || "";
    if (messageTimer) clearTimeout(messageTimer);
    if (text) messageTimer = setTimeout(() => { $("message").textContent = ""; }, 6000);
  }

  // ------------------------------------------------------------------ render loop

  let needsDraw = true;
  function requestDraw() { needsDraw = true; }
  let lastPlot = 0;
  function frameLoop(now) {
    if (S.mode === "replay" && S.playing) replayAdvance(now);
    if (needsDraw) {
      needsDraw = false;
      draw();
      updatePanel();
      if (now - lastPlot > 100) { drawPlots(); lastPlot = now; } else needsDraw = true;
    }
    requestAnimationFrame(frameLoop);
  }
  window.addEventListener("resize", requestDraw);

  // ------------------------------------------------------------------ server

  async function getJSON(url) {
    const r = await fetch(url, { cache: "no-store" });
    const body = await r.json();
    if (!r.ok) throw new Error(body.error || `${url}: HTTP ${r.status}`);
    return body;
  }

  // Commands go out one at a time, in order (the server answers concurrent requests in any
  // order); a gain that changes again before its command went out is sent once, at its
  // latest value.
  let chain = Promise.resolve();
  const queuedGains = {};
  function send(cmd) {
    if (cmd.type === "set_gain" && queuedGains[cmd.name]) {
      queuedGains[cmd.name].cmd.value = cmd.value;
      return queuedGains[cmd.name].promise;
    }
    const promise = chain.then(() => {
      if (cmd.type === "set_gain") delete queuedGains[cmd.name];
      return sendNow(cmd);
    });
    if (cmd.type === "set_gain") queuedGains[cmd.name] = { cmd, promise };
    chain = promise.catch(() => null);
    return promise;
  }

  async function sendNow(cmd) {
    S.commandsSent += 1;
    try {
      const r = await fetch("/api/command", {
        method: "POST",
        headers: { "Content-Type": "application/json" },
        body: JSON.stringify(cmd),
      });
      const body = await r.json();
      if (!r.ok || !body.ok) {
        showMessage(body.error || `HTTP ${r.status}`);
        return null;
      }
      showMessage("");
      if (body.status) onFrame(body.status);
      return body;
    } catch (e) {
      showMessage(`the viewer's server does not answer (${e.message})`);
      return null;
    }
  }

  async function refreshWorld() {
    try {
      S.world = await getJSON("/api/world");
      requestDraw();
    } catch (e) {
      showMessage(e.message);
    }
  }

  function onFrame(f) {
    if (!f || !f.posture) return;
    const prev = S.frame;
    S.frame = f;
    S.frames += 1;
    if (f.world_version !== S.worldVersion) {
      S.worldVersion = f.world_version;
      if (prev) refreshWorld();
    }
    updateEvents(f.events || []);
    requestDraw();
  }

  function onSamples(d) {
    if (d.reset) S.history = { t: [], series: {} };
    for (const q of d.items) historyPush(q);
    S.samples = S.history.t.length;
    requestDraw();
  }

  function onTrail(d) {
    if (d.reset) S.trail = [];
    S.trailEpoch = d.epoch;
    for (const q of d.items) S.trail.push(q);
    S.trailPoints = S.trail.reduce((n, q) => n + (q ? 1 : 0), 0);
    requestDraw();
  }

  function connect() {
    const es = new EventSource("/events");
    es.addEventListener("open", () => { S.connected = true; requestDraw(); });
    es.addEventListener("error", () => { S.connected = false; requestDraw(); });
    es.addEventListener("state", (e) => { S.connected = true; onFrame(JSON.parse(e.data)); });
    es.addEventListener("trail", (e) => onTrail(JSON.parse(e.data)));
    es.addEventListener("samples", (e) => onSamples(JSON.parse(e.data)));
    S.eventSource = es;
  }

  // ------------------------------------------------------------------ dragging

  function eventWorld(ev) {
    const r = canvas.getBoundingClientRect();
    return canvasToWorld(ev.clientX - r.left, ev.clientY - r.top);
  }

  function hitTest(w) {
    const px = 1 / view.scale;
    const p = S.frame ? S.frame.posture : null;
    const near = (a, b, r) => Math.hypot(a[0] - b[0], a[1] - b[1]) <= r;
    if (p && editable() && near(w, handlePoint(p), 10 * px)) return { kind: "rotate" };
    if (p && near(w, p, robotRadius())) return { kind: "robot" };
    const world = S.world || {};
    const goals = world.goals || [];
    for (let i = 0; i < goals.length; i++) {
      if (near(w, goals[i].at, Math.max(goals[i].radius || 0.5, 10 * px))) return { kind: "goal", index: i };
    }
    const obs = world.obstacles || [];
    for (let i = 0; i < obs.length; i++) {
      const o = obs[i];
      let r = Math.max(o.radius || 0, 10 * px);
      if (o.kind === "polygon" && o.points) {
        r = Math.max(r, ...o.points.map((q) => Math.hypot(q[0] - o.center[0], q[1] - o.center[1])));
      }
      if (near(w, o.center, r)) return { kind: "obstacle", index: i };
    }
    return null;
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (!S.frame || ev.button !== 0) return;
    if (S.mode !== "live") {
      S.drag = { kind: "pan", start: [ev.clientX, ev.clientY], pan: S.zoom.pan.slice(), moved: false };
      canvas.setPointerCapture(ev.pointerId);
      return;
    }
    const w = eventWorld(ev);
    const hit = hitTest(w);
    if (!hit) {
      S.drag = { kind: "pan", start: [ev.clientX, ev.clientY], pan: S.zoom.pan.slice(), moved: false };
      canvas.setPointerCapture(ev.pointerId);
      return;
    }
    if ((hit.kind === "robot" || hit.kind === "rotate") && !editable()) {
      showMessage("stop (or pause) the simulation to move the robot to a new initial posture");
      return;
    }
    if (hit.kind === "robot" && ev.shiftKey) hit.kind = "rotate";
    const p = S.frame.posture;
    hit.grab = w;
    hit.origin = hit.kind === "goal" ? S.world.goals[hit.index].at
      : hit.kind === "obstacle" ? S.world.obstacles[hit.index].center : [p[0], p[1]];
    hit.preview = hit.kind === "robot" || hit.kind === "rotate" ? p.slice() : hit.origin.slice();
    hit.moved = false;
    S.drag = hit;
    canvas.setPointerCapture(ev.pointerId);
    canvas.style.cursor = "grabbing";
    ev.preventDefault();
  });

  canvas.addEventListener("pointermove", (ev) => {
    const d = S.drag;
    if (!d) return;
    if (d.kind === "pan") {
      S.zoom.pan = [d.pan[0] + ev.clientX - d.start[0], d.pan[1] + ev.clientY - d.start[1]];
      requestDraw();
      return;
    }
    const w = eventWorld(ev);
    const dx = w[0] - d.grab[0], dy = w[1] - d.grab[1];
    if (Math.hypot(dx, dy) * view.scale >= 2) d.moved = true;
    if (d.kind === "rotate") {
      const p = S.frame.posture;
      d.preview = [p[0], p[1], Math.atan2(w[1] - p[1], w[0] - p[0])];
    } else if (d.kind === "robot") {
      d.preview = [d.origin[0] + dx, d.origin[1] + dy, S.frame.posture[2]];
    } else {
      d.preview = [d.origin[0] + dx, d.origin[1] + dy];
    }
    requestDraw();
  });

  async function endDrag(ev, cancelled) {
    const d = S.drag;
    if (!d) return;
    try { canvas.releasePointerCapture(ev.pointerId); } catch (e) { /* already released */ }
    if (d.kind === "pan") {
      S.drag = null;
      requestDraw();
      return;
    }
    if (!cancelled && d.moved) {
      const q = d.preview;
      if (d.kind === "robot" || d.kind === "rotate") {
        await send({ type: "set_posture", x_m: q[0], y_m: q[1], heading_rad: q[2] });
      } else if (d.kind === "goal") {
        await send({ type: "move_goal", index: d.index, x_m: q[0], y_m: q[1] });
      } else {
        await send({ type: "move_obstacle", index: d.index, x_m: q[0], y_m: q[1] });
      }
      if (d.kind === "goal" || d.kind === "obstacle") await refreshWorld();
    }
    S.drag = null;
    requestDraw();
  }
  canvas.addEventListener("wheel", (ev) => {
    const r = canvas.getBoundingClientRect();
    zoomAt(ev.clientX - r.left, ev.clientY - r.top, Math.exp(-ev.deltaY * 0.0015));
    ev.preventDefault();
  }, { passive: false });
  canvas.addEventListener("dblclick", () => { S.zoom = { factor: 1, pan: [0, 0] }; requestDraw(); });
  canvas.addEventListener("pointerup", (ev) => endDrag(ev, false));
  canvas.addEventListener("pointercancel", (ev) => endDrag(ev, true));

  // ------------------------------------------------------------------ replay

  let replayTrailCache = null;
  function replayTrail() {
    const R = S.replay;
    if (!replayTrailCache) {   // positions thinned to ~1 cm, with their row index
      const pts = [];
      let last = null;
      for (let i = 0; i < R.x_m.length; i++) {
        const x = R.x_m[i], y = R.y_m[i];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        if (last && Math.hypot(x - last[0], y - last[1]) < 0.01) continue;
        last = [x, y, i];
        pts.push(last);
      }
      replayTrailCache = pts;
    }
    const out = [];
    for (const q of replayTrailCache) {
      if (q[2] > S.replayIndex) break;
      out.push(q);
    }
    S.trailPoints = out.length;
    return out;
  }

  function replayFrame(i) {
    const R = S.replay;
    const n = R.t_s.length;
    i = Math.max(0, Math.min(n - 1, i | 0));
    S.replayIndex = i;
    const pick = (obj) => {
      const out = {};
      for (const [k, arr] of Object.entries(obj || {})) out[k] = arr ? arr[i] : null;
      return out;
    };
    const behaviors = {};
    for (const [k, v] of Object.entries(R.behaviors || {})) behaviors[k] = { steer_rad: v.steer_rad ? v.steer_rad[i] : null };
    S.frame = {
      mode: "replay",
      run: "replay",
      t_s: R.t_s[i],
      ticks: i + 1,
      posture: [R.x_m[i], R.y_m[i], R.heading_rad[i]],
      steer_rad: R.steer_rad.map((a) => (a ? a[i] : 0)),
      sonar: {
        obstacle: R.sonar.obstacle.map((a) => (a ? a[i] : null)),
        wall: R.sonar.wall.map((a) => (a ? a[i] : null)),
      },
      goal_index: R.goal_index ? R.goal_index[i] : 0,
      gains: pick(R.gains),
      emotions: pick(R.emotions),
      behaviors,
    };
    S.frames += 1;
    replayTrail();
    updateEvents((R.events || []).filter((e) => e.t_s <= R.t_s[i]));
    const slider = $("replay-slider");
    if (Number(slider.value) !== i) slider.value = String(i);
    $("replay-time").textContent = `${fmt(R.t_s[i], 2)} s`;
    requestDraw();
  }

  let playAnchor = null;
  function replayAdvance(now) {
    const R = S.replay;
    const speed = Number($("replay-speed").value) || 1;
    if (!playAnchor) playAnchor = { wall: now, t: R.t_s[S.replayIndex] };
    const t = playAnchor.t + ((now - playAnchor.wall) / 1000) * speed;
    let i = S.replayIndex;
    while (i + 1 < R.t_s.length && R.t_s[i + 1] <= t) i++;
    if (i !== S.replayIndex) replayFrame(i);
    if (i >= R.t_s.length - 1) setPlaying(false);
  }

  function setPlaying(on) {
    S.playing = on;
    playAnchor = null;
    $("btn-play").textContent = on ? "Pause" : "Play";
    if (on && S.replayIndex >= S.replay.t_s.length - 1) replayFrame(0);
  }

  // ------------------------------------------------------------------ start-up

  function wireLive() {
    $("live-controls").hidden = false;
    $("btn-start").addEventListener("click", () => send({ type: "start" }));
    $("btn-stop").addEventListener("click", () => send({ type: "stop" }));
    $("btn-pause").addEventListener("click", () => send({ type: "pause" }));
    $("btn-step").addEventListener("click", () => send({ type: "step", n: 1 }));
    $("btn-step-n").addEventListener("click", () => {
      const n = Number($("step-n").value);
      if (!Number.isInteger(n) || n < 1 || n > 100000) {
        showMessage("N must be a whole number from 1 to 100000");
        return;
      }
      send({ type: "step", n });
    });
    $("speed").addEventListener("change", (e) => send({ type: "speed", value: e.target.value }));
    $("show-trails").addEventListener("change", (e) => { S.showTrails = e.target.checked; requestDraw(); });
    $("btn-clear-trails").addEventListener("click", () => send({ type: "clear_trail" }));
    // Keys: space start/pause, "s" one step, "n" N steps, Escape stop (not while typing).
    document.addEventListener("keydown", (ev) => {
      const t = ev.target;
      if (ev.ctrlKey || ev.metaKey || ev.altKey || (t && /^(INPUT|SELECT|TEXTAREA|BUTTON)$/.test(t.tagName))) return;
      const run = S.frame ? S.frame.run : "stopped";
      if (ev.key === " ") send({ type: run === "running" ? "pause" : "start" });
      else if (ev.key === "s") $("btn-step").click();
      else if (ev.key === "n") $("btn-step-n").click();
      else if (ev.key === "Escape") send({ type: "stop" });
      else return;
      ev.preventDefault();
    });
    connect();
  }

  async function wireReplay() {
    $("replay-controls").hidden = false;
    $("hint").hidden = true;
    $("status").textContent = "loading the recording...";
    S.replay = await getJSON("/api/recording");
    const slider = $("replay-slider");
    slider.max = String(S.replay.t_s.length - 1);
    slider.addEventListener("input", () => { setPlaying(false); replayFrame(Number(slider.value)); });
    $("btn-play").addEventListener("click", () => setPlaying(!S.playing));
    $("replay-speed").addEventListener("change", () => { playAnchor = null; });
    $("replay-show-trails").addEventListener("change", (e) => { S.showTrails = e.target.checked; requestDraw(); });
    replayFrame(0);
  }

  async function main() {
    try {
      S.info = await getJSON("/api/info");
    } catch (e) {
      $("status").textContent = `cannot load the viewer: ${e.message}`;
      return;
    }
    S.mode = S.info.mode;
    S.world = S.info.world;
    S.worldVersion = S.info.world_version;
    $("scenario-name").textContent = S.info.name || "";
    $("mode").textContent = S.mode;
    document.title = `braitenberg · ${S.info.name || S.mode}`;
    try {
      if (S.mode === "live") {
        S.frame = await getJSON("/api/state");
        wireLive();
      } else {
        await wireReplay();
      }
    } catch (e) {
      showMessage(e.message);
    }
    buildSliders();
    gainNote();
    S.ready = true;
    requestDraw();
    requestAnimationFrame(frameLoop);
  }

  window.viewer = { worldToCanvas, canvasToWorld, handlePoint, send, state: S, redraw: requestDraw };
  main();
})();
