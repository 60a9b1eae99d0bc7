// The report's 3D replays and its self-test. Each run's replay data is a
// small script (replay.js) that calls hexapodReplay(id, data) when it loads;
// it loads when the run's section opens. No framework, no network: a canvas
// and a perspective projection of a few dozen segments.
"use strict";

const hexapodState = { errors: [], replays: {} };

window.addEventListener(
  "error",
  (e) => {
    const what = e.message || (e.target && (e.target.src || e.target.href)) || "error";
    hexapodState.errors.push(String(what));
  },
  true
);
{
  const original = console.error.bind(console);
  console.error = (...args) => {
    hexapodState.errors.push(args.map(String).join(" "));
    original(...args);
  };
}

// R = Rz(yaw)·Ry(pitch)·Rx(roll), docs/conventions.md
function hexapodRotation(r, p, y) {
  const cr = Math.cos(r), sr = Math.sin(r), cp = Math.cos(p), sp = Math.sin(p);
  const cy = Math.cos(y), sy = Math.sin(y);
  return [
    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr],
  ];
}

function apply(m, v) {
  return [0, 1, 2].map((i) => m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2]);
}
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, k) => [a[0] * k, a[1] * k, a[2] * k];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => scale(a, 1 / Math.hypot(a[0], a[1], a[2]));

// The state at a fractional frame k, interpolated between the two frames
// around it.
function hexapodFrame(data, k) {
  const i = Math.max(0, Math.min(data.t.length - 1, Math.floor(k)));
  const j = Math.min(data.t.length - 1, i + 1);
  const a = k - i;
  const mix = (u, v) => u.map((x, n) => x + a * ((v[n] ?? x) - x));
  return {
    t: data.t[i] + a * (data.t[j] - data.t[i]),
    pose: mix(data.pose[i], data.pose[j]),
    q: mix(data.q[i], data.q[j]),
    force: mix(data.force[i].map((f) => f || 0), data.force[j].map((f) => f || 0)),
  };
}

// Everything the machine shows at frame k: per leg its lower joint (fixed,
// or where its slider has reached on its rail), its platform joint; the
// rails.
function hexapodGeometry(data, k) {
  const s = hexapodFrame(data, k);
  const [x, y, z, r, p, w] = s.pose;
  const R = hexapodRotation(r, p, w);
  const legs = data.machine.legs.map((leg, i) => {
    const top = add([x, y, z], apply(R, leg.platform));
    // the lower joint at q along its guide (a fixed base joint has none)
    const joint = add(leg.base, scale(leg.direction, s.q[i]));
    const rail = leg.guide > 0 ? [leg.base, add(leg.base, scale(leg.direction, leg.guide))] : null;
    return { from: joint, to: top, rail, joint };
  });
  return legs;
}

// The replay's time as a line across the plots of its run: each plot lists
// its panels' time axes (`[x_start, x_end, t_start, t_end]`, pixels of the
// plot as drawn, seconds), and the line crosses every panel whose axis holds
// the time.
function hexapodCursors(section, time) {
  section.dataset.cursor = String(time);
  for (const box of section.querySelectorAll(".plot[data-axes]")) {
    const img = box.querySelector("img");
    const width = img.naturalWidth;
    if (!width) continue;
    const axes = JSON.parse(box.dataset.axes);
    let lines = box.querySelectorAll(".cursor");
    if (lines.length !== axes.length) {
      lines.forEach((l) => l.remove());
      for (let c = 0; c < axes.length; c++) {
        const l = document.createElement("div");
        l.className = "cursor";
        box.appendChild(l);
      }
      lines = box.querySelectorAll(".cursor");
    }
    axes.forEach(([x0, x1, t0, t1], c) => {
      const inside = time >= t0 && time <= t1 && t1 > t0;
      lines[c].style.display = inside ? "" : "none";
      if (inside) lines[c].style.left = `${(100 * (x0 + ((time - t0) / (t1 - t0)) * (x1 - x0))) / width}%`;
    });
  }
}

// a plot that loads after the replay drew gets its cursor then
document.addEventListener(
  "load",
  (e) => {
    if (e.target.tagName !== "IMG") return;
    const section = e.target.closest("details");
    if (section && section.dataset.cursor) hexapodCursors(section, Number(section.dataset.cursor));
  },
  true
);

function setupReplay(el, data) {
  const canvas = el.querySelector("canvas");
  const ctx = canvas.getContext("2d");
  const play = el.querySelector("button");
  const speed = el.querySelector("select");
  const scrub = el.querySelector("input[type=range]");
  const label = el.querySelector(".time");
  const n = data.t.length;
  scrub.max = String(n - 1);
  const peak =
    data.force.reduce((m, f) => Math.max(m, ...f.map((v) => Math.abs(v || 0))), 0) || 1;
  // the camera orbits the middle of everything the machine reaches
  const pts = [];
  for (let k = 0; k < n; k += Math.max(1, Math.floor(n / 20))) {
    for (const leg of hexapodGeometry(data, k)) {
      pts.push(leg.from, leg.to);
      if (leg.rail) pts.push(...leg.rail);
    }
  }
  const lo = [0, 1, 2].map((i) => Math.min(...pts.map((p) => p[i])));
  const hi = [0, 1, 2].map((i) => Math.max(...pts.map((p) => p[i])));
  const centre = scale(add(lo, hi), 0.5);
  const radius = Math.max(0.2, Math.hypot(...sub(hi, lo)) / 2);
  const view = { az: -0.9, el: 0.45, frame: 0, playing: false, last: null };

  function project(p) {
    const eye = add(centre, scale([Math.cos(view.el) * Math.cos(view.az), Math.cos(view.el) * Math.sin(view.az), Math.sin(view.el)], 3.2 * radius));
    const f = unit(sub(centre, eye));
    const right = unit(cross(f, [0, 0, 1]));
    const up = cross(right, f);
    const v = sub(p, eye);
    const depth = Math.max(1e-6, dot(v, f));
    const s = canvas.height * 1.6;
    return [canvas.width / 2 + (s * dot(v, right)) / depth, canvas.height / 2 - (s * dot(v, up)) / depth];
  }
  function line(a, b, colour, width) {
    const [p, q] = [project(a), project(b)];
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(p[0], p[1]);
    ctx.lineTo(q[0], q[1]);
    ctx.stroke();
  }
  function dotAt(a, colour, size) {
    const p = project(a);
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.arc(p[0], p[1], size, 0, 2 * Math.PI);
    ctx.fill();
  }
  function draw(k) {
    view.frame = k;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    // the ground grid under the machine
    const g = lo[2] - 0.05 * radius;
    for (let i = -4; i <= 4; i++) {
      const a = (i / 4) * radius * 1.2;
      line([centre[0] + a, centre[1] - 1.2 * radius, g], [centre[0] + a, centre[1] + 1.2 * radius, g], "#eee", 1);
      line([centre[0] - 1.2 * radius, centre[1] + a, g], [centre[0] + 1.2 * radius, centre[1] + a, g], "#eee", 1);
    }
    const legs = hexapodGeometry(data, k);
    const state = hexapodFrame(data, k);
    for (const leg of legs) if (leg.rail) line(leg.rail[0], leg.rail[1], "#999", 3);
    // the platform: its joints in order, filled
    ctx.fillStyle = "rgba(90,120,160,0.25)";
    ctx.beginPath();
    legs.forEach((leg, i) => {
      const p = project(leg.to);
      if (i === 0) ctx.moveTo(p[0], p[1]);
      else ctx.lineTo(p[0], p[1]);
    });
    ctx.closePath();
    ctx.fill();
    legs.forEach((leg, i) => {
      const f = Math.min(1, Math.abs(state.force[i]) / peak);
      line(leg.from, leg.to, `hsl(${Math.round(220 - 220 * f)},80%,45%)`, 4);
      dotAt(leg.joint, "#444", 3);
      dotAt(leg.to, "#222", 3);
    });
    scrub.value = String(Math.round(k));
    label.textContent = `t = ${state.t.toFixed(2)} s`;
    const section = el.closest("details");
    if (section) hexapodCursors(section, state.t);
  }
  // the fractional frame at simulated time `t`
  function frameOf(t) {
    let i = 0;
    while (i + 1 < n && data.t[i + 1] <= t) i++;
    if (i + 1 >= n) return n - 1;
    return i + (t - data.t[i]) / Math.max(1e-9, data.t[i + 1] - data.t[i]);
  }
  function tick(now) {
    if (!view.playing) return;
    if (view.last !== null) {
      const t = hexapodFrame(data, view.frame).t + ((now - view.last) / 1000) * Number(speed.value);
      const k = frameOf(t);
      if (k >= n - 1) {
        view.playing = false;
        play.textContent = "▶ play";
      }
      draw(k);
    }
    view.last = now;
    requestAnimationFrame(tick);
  }
  play.addEventListener("click", () => {
    view.playing = !view.playing;
    play.textContent = view.playing ? "❚❚ pause" : "▶ play";
    if (view.playing) {
      if (view.frame + 1 >= n) draw(0);
      view.last = null;
      requestAnimationFrame(tick);
    }
  });
  scrub.addEventListener("input", () => draw(Number(scrub.value)));
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => {
    drag = [e.clientX, e.clientY, view.az, view.el];
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    view.az = drag[2] - (e.clientX - drag[0]) * 0.01;
    view.el = Math.max(-1.4, Math.min(1.4, drag[3] + (e.clientY - drag[1]) * 0.01));
    draw(view.frame);
  });
  canvas.addEventListener("pointerup", () => (drag = null));
  draw(0);
  hexapodState.replays[el.dataset.id] = { draw, frames: n, canvas };
}

function hexapodReplay(id, data) {
  for (const el of document.querySelectorAll(".replay")) {
    if (el.dataset.id === id) setupReplay(el, data);
  }
}

// A run's replay data loads when its section is first opened.
function loadReplay(el) {
  if (el.dataset.loading) return el.loading;
  el.dataset.loading = "1";
  el.loading = new Promise((done) => {
    const s = document.createElement("script");
    s.src = el.dataset.src;
    s.onload = () => done(true);
    s.onerror = () => {
      hexapodState.errors.push("cannot load " + el.dataset.src);
      done(false);
    };
    document.head.appendChild(s);
  });
  return el.loading;
}

for (const d of document.querySelectorAll("details.run")) {
  d.addEventListener("toggle", () => {
    if (d.open) for (const el of d.querySelectorAll(".replay")) loadReplay(el);
  });
}

// #selftest: open everything, load every replay and plot, draw two frames of
// each replay, and write what happened into #selftest for a headless browser.
function canvasHash(canvas) {
  const px = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  let h = 0;
  for (let i = 0; i < px.length; i += 7) h = (h * 31 + px[i]) >>> 0;
  return h;
}

async function hexapodSelfTest() {
  const result = { replays: 0, drawn: 0, still: [], images: 0, loaded: 0, errors: [] };
  const els = [...document.querySelectorAll(".replay")];
  for (const d of document.querySelectorAll("details")) d.open = true;
  await Promise.all(els.map(loadReplay));
  for (const el of els) {
    result.replays++;
    const r = hexapodState.replays[el.dataset.id];
    if (!r) {
      result.still.push(el.dataset.id);
      continue;
    }
    // three frames at unrelated times (a periodic motion may repeat at
    // simple fractions of the run): the replay draws if they differ
    const hashes = [0, 0.37, 0.71].map((f) => {
      r.draw(f * (r.frames - 1));
      return canvasHash(r.canvas);
    });
    if (new Set(hashes).size > 1) result.drawn++;
    else result.still.push(el.dataset.id);
  }
  const imgs = [...document.querySelectorAll("img")];
  for (const img of imgs) img.loading = "eager";
  await Promise.all(
    imgs.map((img) =>
      img.complete
        ? Promise.resolve()
        : new Promise((done) => {
            img.addEventListener("load", done);
            img.addEventListener("error", done);
          })
    )
  );
  for (const img of imgs) {
    result.images++;
    if (img.naturalWidth > 0) result.loaded++;
    else hexapodState.errors.push("plot did not load: " + img.getAttribute("src"));
  }
  result.errors = hexapodState.errors;
  document.getElementById("selftest").textContent = JSON.stringify(result);
}

if (location.hash === "#selftest") hexapodSelfTest();

// #only=<run folder>: that run alone, open, its replay loaded (for a look
// at one run, and for screenshots of it)
if (location.hash.startsWith("#only=")) {
  const id = decodeURIComponent(location.hash.slice("#only=".length).split("@")[0]);
  const d = document.getElementById(id);
  if (d) {
    d.open = true;
    d.classList.add("chosen");
    document.body.classList.add("only");
    for (const el of d.querySelectorAll(".replay")) {
      loadReplay(el).then(() => {
        // at `#only=<run>@<fraction>`, the replay at that moment of the run
        const at = Number(location.hash.split("@")[1]);
        const r = hexapodState.replays[el.dataset.id];
        if (r && at > 0) r.draw(at * (r.frames - 1));
      });
    }
  }
}
