// The MRBP viewer: draws one run (a replay from `/data`, or a live run that goes on over
// `/live`) on a canvas, with a timeline and, for a selected robot, its beliefs as heat maps.
// `window.mrbpViewer` exposes what is drawn, so that a test can check the page against the
// run's files.
"use strict";

(() => {
  const viewer = { ready: false, errors: [], t: 0, selected: null, playing: false };
  window.mrbpViewer = viewer;
  window.addEventListener("error", (e) => viewer.errors.push(String(e.message)));

  const $ = (id) => document.getElementById(id);
  const canvas = $("map");
  const ctx = canvas.getContext("2d");
  const scrubber = $("scrubber");

  const CHAIN = "#1565c0";
  const RADIO = "rgba(120, 120, 120, 0.55)";
  const MARKS = { killed: "robot killed", chain_formed: "chain formed", chain_recovered: "chain re-formed", chain_lost: "chain lost" };

  let run = null;      // the document, its arrays growing in a live view
  let index = null;    // what is derived from it, rebuilt when it grows
  let mapImage = null; // the occupancy grid, one pixel a cell
  let scale = 1;       // canvas pixels per metre
  let ended = false;   // a live run is over
  let follow = true;   // a live view shows the newest frame until the user scrubs

  function decode(b64) {
    const s = atob(b64);
    const bytes = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
    return bytes;
  }

  // Metres to canvas pixels (y up in the world, down on the canvas).
  function toPx(x, y, sc = scale, height = canvas.height) {
    const [ox, oy] = run.map.origin;
    return [(x - ox) * sc, height - (y - oy) * sc];
  }

  const posePx = (pose) => toPx(pose[0], pose[1]);

  function buildMap() {
    const m = run.map;
    scale = Math.min(960 / (m.width * m.resolution), 640 / (m.height * m.resolution));
    canvas.width = Math.round(m.width * m.resolution * scale);
    canvas.height = Math.round(m.height * m.resolution * scale);
    const cells = decode(m.occupied);
    const image = document.createElement("canvas");
    image.width = m.width;
    image.height = m.height;
    const g = image.getContext("2d");
    const pixels = g.createImageData(m.width, m.height);
    for (let row = 0; row < m.height; row++) {
      for (let col = 0; col < m.width; col++) {
        const occupied = cells[row * m.width + col] !== 0;
        const p = ((m.height - 1 - row) * m.width + col) * 4;
        const v = occupied ? 55 : 255;
        pixels.data[p] = v;
        pixels.data[p + 1] = occupied ? 71 : 255;
        pixels.data[p + 2] = occupied ? 79 : 255;
        pixels.data[p + 3] = 255;
      }
    }
    g.putImageData(pixels, 0, 0);
    mapImage = image;
  }

  // The run's events and frames sorted into what each moment needs.
  function reindex() {
    const n = run.robots;
    const allocations = Array.from({ length: n }, () => []);
    const hearing = Array.from({ length: n }, () => []);
    const beliefs = Array.from({ length: n }, () => []);
    const marks = [];
    for (const e of run.events) {
      // A released robot holds no allocation: its entry has no `to`.
      if (e.event === "allocation" || e.event === "released") allocations[e.robot].push(e);
      else if (e.event === "neighbour_up" || e.event === "neighbour_down") hearing[e.robot].push(e);
      if (e.event in MARKS) marks.push({ t: e.t, kind: e.event, robot: e.robot });
    }
    let standing = false;
    for (const f of run.frames) {
      if (standing && !f.chain) marks.push({ t: f.t, kind: "chain_lost" });
      standing = !!f.chain;
    }
    for (const b of run.beliefs) beliefs[b.robot].push(b);
    // A networked run's robots report their events a little out of order.
    const byTime = (a, b) => a.t - b.t;
    for (const list of [...allocations, ...hearing, ...beliefs]) list.sort(byTime);
    marks.sort(byTime);
    const duration = run.live
      ? (run.frames.length ? run.frames[run.frames.length - 1].t : 0)
      : run.duration_s;
    index = { allocations, hearing, beliefs, marks, duration };
    scrubber.max = String(duration);
    drawMarks();
  }

  // The last element of a time-sorted list at or before t.
  function lastAt(list, t) {
    let lo = 0, hi = list.length - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (list[mid].t <= t + 1e-9) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found;
  }

  function hears(i, t) {
    const heard = new Set();
    for (const e of index.hearing[i]) {
      if (e.t > t + 1e-9) break;
      if (e.event === "neighbour_up") heard.add(e.neighbour); else heard.delete(e.neighbour);
    }
    return heard;
  }

  function drawMarks() {
    const box = $("marks");
    box.textContent = "";
    if (!index.duration) return;
    for (const m of index.marks) {
      const span = document.createElement("span");
      span.className = m.kind;
      span.style.left = `${(100 * m.t) / index.duration}%`;
      span.title = `${m.t.toFixed(1)} s: ${MARKS[m.kind]}${m.robot !== undefined ? ` (robot ${m.robot})` : ""}`;
      box.appendChild(span);
    }
  }

  function line(points, color, width, dash = []) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash);
    ctx.beginPath();
    points.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function draw() {
    const t = viewer.t;
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage, 0, 0, canvas.width, canvas.height);
    // Before the first sample, the first one: the robots are where they start.
    const k = Math.max(0, lastAt(run.frames, t));
    const frame = run.frames.length ? run.frames[k] : null;
    const start = toPx(...run.start), goals = run.goals.map((g) => toPx(...g));
    const sites = run.sites.map((s) => ({ at: s.at, robots: s.robots, px: toPx(...s.at) }));
    const drawn = [], rings = [];
    if (frame) {
      const n = run.robots;
      // Paths so far.
      for (let i = 0; i < n; i++) {
        const path = [];
        for (let j = 0; j <= k; j += Math.max(1, Math.floor(k / 600))) path.push(toPx(run.frames[j].poses[i][0], run.frames[j].poses[i][1]));
        path.push(toPx(frame.poses[i][0], frame.poses[i][1]));
        line(path, run.colors[i] + "80", 1.5);
      }
      // Who hears whom, by the robots' own neighbour tables.
      for (let i = 0; i < n; i++) {
        if (!frame.alive[i]) continue;
        for (const j of hears(i, t)) {
          if (j > i || !frame.alive[j]) continue;
          line([posePx(frame.poses[i]), posePx(frame.poses[j])], RADIO, 1, [4, 4]);
        }
      }
      // The chain of sight of the positions; with task sites, a ring round each robot
      // staffing them (clear of its body and heading), drawn last.
      if (frame.chain && sites.length) {
        for (const i of frame.chain) {
          const [px, py] = posePx(frame.poses[i]);
          rings.push({ id: i, px, py, r: 2.2 * robotRadius() });
        }
      } else if (frame.chain) {
        for (const links of chainLines(start, goals, frame.chain.map((i) => posePx(frame.poses[i])))) line(links, CHAIN, 4);
      }
      // Allocations.
      for (let i = 0; i < n; i++) {
        const a = index.allocations[i][lastAt(index.allocations[i], t)];
        if (!a || !a.to || !frame.alive[i]) continue;
        const [ax, ay] = toPx(...a.to);
        line([posePx(frame.poses[i]), [ax, ay]], run.colors[i], 1, [2, 3]);
        ctx.strokeStyle = run.colors[i];
        ctx.lineWidth = 2;
        ctx.strokeRect(ax - 5, ay - 5, 10, 10);
      }
      // Robots.
      for (let i = 0; i < n; i++) {
        const [x, y, theta] = frame.poses[i];
        const [px, py] = toPx(x, y);
        drawRobot(i, px, py, theta, frame.alive[i]);
        drawn.push({ id: i, x, y, theta, alive: frame.alive[i], px, py });
      }
    }
    drawPlace(start, "#2e7d32", "start");
    for (const goal of goals) drawPlace(goal, "#c62828", "goal");
    for (const site of sites) drawSite(site.px, site.robots);
    // Over the sites' marks, which a robot on staff stands beside.
    for (const { px, py, r } of rings) ring([px, py], r, CHAIN, 3);
    viewer.drawn = {
      t, frameT: frame ? frame.t : null, robots: drawn, chain: frame ? frame.chain : null,
      sites: sites.map((s) => ({ x: s.at[0], y: s.at[1], robots: s.robots, px: s.px[0], py: s.px[1] })),
      rings,
    };
    $("clock").textContent = `${t.toFixed(1)} s`;
    scrubber.value = String(t);
    drawRobotButtons(frame);
    drawMind(t, frame);
  }

  // One line per goal from the start through the chain's robots, as the pictures draw it:
  // with several goals the chain is a tree listed without its edges, so a robot links to the
  // nearest of the start and the robots before it, a goal to the nearest of them all.
  function chainLines(start, goals, robots) {
    const vertices = [start, ...robots];
    if (goals.length === 1) return [[...vertices, goals[0]]];
    const nearest = (p, count) => {
      let best = -1;
      for (let k = 0; k < count; k++) {
        if (best < 0 || Math.hypot(p[0] - vertices[k][0], p[1] - vertices[k][1]) < Math.hypot(p[0] - vertices[best][0], p[1] - vertices[best][1])) best = k;
      }
      return best;
    };
    const parent = vertices.map((v, k) => nearest(v, k));
    return goals.map((goal) => {
      const links = [goal];
      for (let at = nearest(goal, vertices.length); at >= 0; at = parent[at]) links.push(vertices[at]);
      return links.reverse();
    });
  }

  // A robot's body on the canvas: its 0.25 m, and never under 5 pixels.
  const robotRadius = () => Math.max(5, 0.25 * scale);

  function drawRobot(i, px, py, theta, alive) {
    const r = robotRadius();
    ctx.fillStyle = alive ? run.colors[i] : "#9e9e9e";
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = i === viewer.selected ? "#000" : "#fff";
    ctx.lineWidth = i === viewer.selected ? 3 : 1.5;
    ctx.stroke();
    if (alive) {
      line([[px, py], [px + 1.8 * r * Math.cos(theta), py - 1.8 * r * Math.sin(theta)]], "#000", 2);
    } else {
      line([[px - r, py - r], [px + r, py + r]], "#b71c1c", 2);
      line([[px - r, py + r], [px + r, py - r]], "#b71c1c", 2);
    }
    ctx.fillStyle = "#000";
    ctx.font = "bold 12px sans-serif";
    ctx.fillText(String(i), px + r + 2, py - r - 1);
  }

  function drawPlace([px, py], color, label) {
    ctx.fillStyle = color;
    ctx.fillRect(px - 6, py - 6, 12, 12);
    ctx.font = "12px sans-serif";
    ctx.fillText(label, px + 8, py + 4);
  }

  function ring([px, py], r, color, width) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.stroke();
  }

  // A task site as the pictures draw it: a hexagon marked T, with the robots it needs.
  function drawSite([px, py], robots) {
    ctx.fillStyle = "#c62828";
    ctx.beginPath();
    for (let k = 0; k < 6; k++) {
      const a = (Math.PI / 3) * k + Math.PI / 6;
      ctx.lineTo(px + 9 * Math.cos(a), py + 9 * Math.sin(a));
    }
    ctx.closePath();
    ctx.fill();
    ctx.fillStyle = "#ffffff";
    ctx.font = "bold 11px sans-serif";
    ctx.textAlign = "center";
    ctx.fillText("T", px, py + 4);
    ctx.textAlign = "start";
    ctx.fillStyle = "#c62828";
    ctx.font = "12px sans-serif";
    ctx.fillText(`needs ${robots}`, px + 11, py + 4);
  }

  // A run of task sites forms no chain: the legend and the timeline's marks say what its
  // `chain` means there.
  function nameTheTask() {
    if (!run.sites.length) return;
    MARKS.chain_formed = "every site staffed";
    MARKS.chain_recovered = "every site staffed again";
    MARKS.chain_lost = "a site left short";
    for (const item of document.querySelectorAll("#legend li")) {
      const swatch = item.querySelector(".chain, .chain_formed, .chain_recovered, .chain_lost");
      if (!swatch) continue;
      const kind = swatch.classList.contains("swatch") ? "staffing" : swatch.classList[1];
      item.lastChild.textContent = kind === "staffing" ? "staffing a site" : MARKS[kind];
      // The map rings the robots staffing sites: so does the legend.
      if (kind === "staffing") swatch.classList.replace("chain", "ring");
    }
  }

  function drawRobotButtons(frame) {
    const box = $("robots");
    if (box.childElementCount !== run.robots) {
      box.textContent = "";
      for (let i = 0; i < run.robots; i++) {
        const b = document.createElement("button");
        b.type = "button";
        b.textContent = String(i);
        b.dataset.robot = String(i);
        b.style.background = run.colors[i];
        b.addEventListener("click", () => select(i));
        box.appendChild(b);
      }
    }
    for (const b of box.children) {
      const i = Number(b.dataset.robot);
      b.classList.toggle("selected", i === viewer.selected);
      b.classList.toggle("dead", !!frame && !frame.alive[i]);
    }
  }

  // The selected robot's belief, local evidence and each advice, at the last sample.
  function drawMind(t, frame) {
    const box = $("heatmaps");
    const i = viewer.selected;
    viewer.heatmaps = [];
    if (i === null) { box.textContent = ""; return; }
    $("mind-title").textContent = `Robot ${i}`;
    const samples = index.beliefs[i];
    const b = samples[lastAt(samples, t)];
    if (!b) {
      box.textContent = run.beliefs.length
        ? "no belief sampled yet"
        : run.sites.length
          ? "a robot staffing sites believes over the sites, not over the floor's locations: nothing to draw on the map"
          : "this run recorded no beliefs (mrbp sim records them unless run with --no-render; over UDP they stay in the robots' processes)";
      $("mind-time").textContent = "";
      return;
    }
    $("mind-time").textContent = `sampled at ${b.t.toFixed(1)} s`;
    const maps = [["belief", b.belief], ["local evidence", b.evidence]];
    for (const j of Object.keys(b.advice).sort((a, c) => a - c)) maps.push([`advice from ${j}`, b.advice[j]]);
    if (box.firstChild && box.firstChild.nodeType !== Node.ELEMENT_NODE) box.textContent = "";
    while (box.childElementCount > maps.length) box.removeChild(box.lastChild);
    maps.forEach(([name, b64], k) => {
      let fig = box.children[k];
      if (!fig) {
        fig = document.createElement("figure");
        fig.className = "heat";
        fig.append(document.createElement("canvas"), document.createElement("figcaption"));
        box.appendChild(fig);
      }
      fig.lastChild.textContent = name;
      const nonzero = drawHeat(fig.firstChild, b64 ? decode(b64) : new Uint8Array(0), frame ? frame.poses[i] : null);
      viewer.heatmaps.push({ name, nonzero });
    });
  }

  let spacing = null;
  function latticeSpacing() {
    if (spacing !== null) return spacing;
    const locs = run.locations;
    let best = Infinity;
    for (let k = 1; k < locs.length && k < 4096; k++) {
      const d = Math.hypot(locs[k][0] - locs[0][0], locs[k][1] - locs[0][1]);
      if (d > 1e-6 && d < best) best = d;
    }
    spacing = Number.isFinite(best) ? best : run.map.resolution;
    return spacing;
  }

  // One heat map over the lattice on a faint copy of the map; the number of nonzero cells.
  function drawHeat(target, values, pose) {
    const m = run.map;
    const sc = 300 / (m.width * m.resolution);
    target.width = 300;
    target.height = Math.round(m.height * m.resolution * sc);
    const g = target.getContext("2d");
    g.globalAlpha = 0.35;
    g.drawImage(mapImage, 0, 0, target.width, target.height);
    g.globalAlpha = 1;
    const side = Math.max(2, latticeSpacing() * sc);
    let nonzero = 0;
    for (let l = 0; l < values.length && l < run.locations.length; l++) {
      const v = values[l];
      if (!v) continue;
      nonzero++;
      const [x, y] = toPx(run.locations[l][0], run.locations[l][1], sc, target.height);
      const a = v / 255;
      g.fillStyle = `rgba(${Math.round(255 - 75 * a)}, ${Math.round(220 * (1 - a))}, 0, ${0.25 + 0.75 * a})`;
      g.fillRect(x - side / 2, y - side / 2, side, side);
    }
    if (pose) {
      const [x, y] = toPx(pose[0], pose[1], sc, target.height);
      g.strokeStyle = "#000";
      g.lineWidth = 2;
      g.beginPath();
      g.arc(x, y, 4, 0, 2 * Math.PI);
      g.stroke();
    }
    return nonzero;
  }

  function select(i) {
    viewer.selected = i;
    draw();
  }

  function setTime(t) {
    viewer.t = Math.max(0, Math.min(t, index.duration));
    draw();
  }

  let lastTick = null;
  function tick(now) {
    if (viewer.playing && lastTick !== null) {
      const speed = Number($("speed").value);
      const t = viewer.t + ((now - lastTick) / 1000) * speed;
      if (t >= index.duration && (!run.live || ended)) {
        viewer.playing = false;
        $("play").textContent = "Play";
      }
      setTime(t);
    }
    lastTick = now;
    requestAnimationFrame(tick);
  }

  canvas.addEventListener("click", (e) => {
    const box = canvas.getBoundingClientRect();
    const x = ((e.clientX - box.left) * canvas.width) / box.width;
    const y = ((e.clientY - box.top) * canvas.height) / box.height;
    let best = null, bestD = 20;
    for (const r of (viewer.drawn || {}).robots || []) {
      const d = Math.hypot(r.px - x, r.py - y);
      if (d < bestD) { best = r.id; bestD = d; }
    }
    if (best !== null) select(best);
  });
  scrubber.addEventListener("input", () => {
    follow = Number(scrubber.value) >= index.duration;
    setTime(Number(scrubber.value));
  });
  $("play").addEventListener("click", () => {
    viewer.playing = !viewer.playing;
    if (viewer.playing && viewer.t >= index.duration && !run.live) viewer.t = 0;
    $("play").textContent = viewer.playing ? "Pause" : "Play";
  });

  function followLive() {
    const source = new EventSource("/live");
    source.onmessage = (e) => {
      const chunk = JSON.parse(e.data);
      run.frames.push(...chunk.frames);
      run.events.push(...chunk.events);
      run.beliefs.push(...chunk.beliefs);
      reindex();
      if (follow && !viewer.playing) setTime(index.duration);
      $("status").textContent = `live: ${index.duration.toFixed(1)} s simulated`;
    };
    source.addEventListener("end", () => {
      source.close();
      ended = true;
      $("status").textContent = `run over at ${index.duration.toFixed(1)} s`;
    });
  }

  // What a test reads: the time, the robots as drawn, the selection and its heat maps.
  viewer.state = () => ({
    t: viewer.t,
    duration: index ? index.duration : 0,
    frameT: viewer.drawn ? viewer.drawn.frameT : null,
    robots: viewer.drawn ? viewer.drawn.robots : [],
    chain: viewer.drawn ? viewer.drawn.chain : null,
    sites: viewer.drawn ? viewer.drawn.sites : [],
    rings: viewer.drawn ? viewer.drawn.rings : [],
    legend: [...document.querySelectorAll("#legend li")].map((li) => li.textContent),
    selected: viewer.selected,
    heatmaps: viewer.heatmaps || [],
    marks: index ? index.marks : [],
    errors: viewer.errors,
  });
  viewer.setTime = setTime;
  viewer.select = select;

  fetch("/data")
    .then((r) => {
      if (!r.ok) throw new Error(`/data: ${r.status}`);
      return r.json();
    })
    .then((doc) => {
      run = doc;
      document.title = `MRBP: ${run.title}`;
      $("title").textContent = run.title;
      $("status").textContent = run.live ? "live" : `${run.frames.length} frames, ${run.events.length} events, ${run.beliefs.length} belief samples`;
      buildMap();
      nameTheTask();
      $("map").setAttribute("aria-label", run.sites.length ? "the floor, the robots and the task sites" : "the floor, the robots and the chain");
      reindex();
      draw();
      if (run.live) followLive();
      viewer.ready = true;
      requestAnimationFrame(tick);
    })
    .catch((e) => {
      viewer.errors.push(String(e));
      $("status").textContent = `cannot load the run: ${e}`;
    });
})();
