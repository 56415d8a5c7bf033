// The replay page: decodes the data `fulcrum view` embedded, drives the 3D
// view and the plots from one clock, and exposes window.fulcrumViewer for
// tests and scripts (docs/viewer.md).
import { createScene } from '@fulcrum/scene.js';
import { createPlots } from '@fulcrum/plots.js';

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

function load() {
  const d = JSON.parse(document.getElementById('fulcrum-data').textContent);
  d.frame_t = decode(d.frame_t, Float64Array);
  d.frame_record = decode(d.frame_record, Int32Array);
  d.link_pose = decode(d.link_pose, Float32Array);
  d.ground.pose = decode(d.ground.pose, Float32Array);
  d.sole_pose = decode(d.sole_pose, Float32Array);
  d.contact = decode(d.contact, Uint8Array);
  d.force = decode(d.force, Float32Array);
  d.com = decode(d.com, Float32Array);
  d.zmp = decode(d.zmp, Float32Array);
  d.zmp_valid = decode(d.zmp_valid, Uint8Array);
  for (const m of d.meshes) {
    // Positions quantised to Uint16 over the mesh's box (origin + k * step).
    const q = decode(m.positions, Uint16Array);
    const p = new Float32Array(q.length);
    for (let i = 0; i < q.length; ++i) p[i] = m.origin[i % 3] + q[i] * m.step[i % 3];
    m.positions = p;
    m.indices = decode(m.indices, m.index_bits === 16 ? Uint16Array : Uint32Array);
  }
  for (const p of d.plots) {
    p.t = decode(p.t, Float32Array);
    p.y = p.y.map((y) => decode(y, Float32Array));
  }
  return d;
}

function metricText(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (v === null) return '—';
  return String(v);
}

function showInfo(d) {
  document.getElementById('scenario').textContent = d.scenario;
  document.getElementById('robot').textContent = `${d.robot} · ${d.ground.kind} ground · ${d.frames} frames at ${d.fps} fps`;
  document.title = `Fulcrum: ${d.scenario}`;
  const box = document.getElementById('metrics');
  const add = (k, v, cls) => {
    const s = document.createElement('span');
    if (cls) s.className = cls;
    s.innerHTML = '';
    s.append(`${k} `);
    const b = document.createElement('b');
    b.textContent = metricText(v);
    s.append(b);
    box.append(s);
  };
  const sum = d.summary;
  if (sum) {
    if ('fell' in sum) add('fell', sum.fell, sum.fell ? 'fell' : '');
    // The summary's scalar metrics (the paper metrics), as written.
    const metrics = sum.metrics && typeof sum.metrics === 'object' ? sum.metrics : {};
    for (const [k, v] of Object.entries(metrics)) {
      if (typeof v === 'number' || typeof v === 'boolean') add(k, v);
    }
  }
  if (!d.completed) add('stopped', d.error, 'fell');
  const warnings = d.warnings || [];
  if (warnings.length) {
    const box2 = document.getElementById('warnings-box');
    box2.hidden = false;
    box2.querySelector('summary').textContent = `${warnings.length} warning(s)`;
    const ul = document.getElementById('warnings');
    for (const w of warnings) {
      const li = document.createElement('li');
      li.textContent = w;
      ul.append(li);
    }
  }
}

function parseHashTime() {
  const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
  if (!m) return null;
  const t = Number(m[1]);
  return Number.isFinite(t) ? t : null;
}

// The 3D view, or, when WebGL cannot start (no GPU, WebGL disabled), a notice
// in its place and a view that draws nothing: the plots and the clock still work.
function createSceneOrNotice(container, d) {
  try {
    return createScene(container, d);
  } catch (e) {
    container.textContent = '';
    const box = document.createElement('div');
    box.id = 'no3d';
    box.textContent = `The 3D view is not available: WebGL could not start in this browser (${e && e.message ? e.message : e}). ` +
      'The plots, the clock and the controls work; open the page in a browser with WebGL enabled to see the robot.';
    container.append(box);
    const none = { x: NaN, y: NaN, depth: NaN };
    return {
      webgl: false, renders: 0,
      setFrame() {}, render() {}, resize() {}, setFollow() {}, markLink() {},
      project() { return none; }, linkPosition() { return [NaN, NaN, NaN]; },
    };
  }
}

export function start() {
  const d = load();
  showInfo(d);
  const F = d.frames;
  const tFirst = d.frame_t[0], tLast = d.frame_t[F - 1];
  const view = createSceneOrNotice(document.getElementById('view3d'), d);
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const follow = document.getElementById('follow');
  const timeLabel = document.getElementById('time');
  const stepLabel = document.getElementById('step');
  const frameLabel = document.getElementById('frame');
  slider.max = String(F - 1);

  let frame = 0, time = tFirst, playing = false, speed = 1, lastWall = null, lastHash = 0;

  // The frame nearest to t.
  function frameAt(t) {
    let lo = 0, hi = F - 1;
    if (t <= d.frame_t[0]) return 0;
    if (t >= d.frame_t[hi]) return hi;
    while (lo < hi) {  // the last frame at or before t
      const mid = (lo + hi + 1) >> 1;
      if (d.frame_t[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo + 1 < F && d.frame_t[lo + 1] - t < t - d.frame_t[lo] ? lo + 1 : lo;
  }

  function writeHash() {
    const h = `#t=${d.frame_t[frame].toFixed(4).replace(/\.?0+$/, '')}`;
    if (window.location.hash !== h) history.replaceState(null, '', h);
  }

  const plots = createPlots(document.getElementById('plots'), d.plots, (t) => { pause(); seek(t); });

  function show(k) {
    frame = k;
    view.setFrame(k);
    slider.value = String(k);
    const t = d.frame_t[k];
    timeLabel.textContent = `t = ${t.toFixed(3)} s`;
    stepLabel.textContent = `step ${d.first_step + d.frame_record[k]}`;
    frameLabel.textContent = `frame ${k + 1} / ${F}`;
    plots.setTime(t);
  }

  function seek(t) {
    time = Math.min(Math.max(t, tFirst), tLast);
    show(frameAt(time));
    if (!playing) writeHash();
    view.render(true);
  }
  function seekFrame(k) {
    const kk = Math.min(Math.max(Math.round(k), 0), F - 1);
    time = d.frame_t[kk];
    show(kk);
    if (!playing) writeHash();
    view.render(true);
  }
  function play() {
    if (frame >= F - 1) seekFrame(0);
    playing = true;
    lastWall = null;
    playButton.innerHTML = '&#10074;&#10074;';
  }
  function pause() {
    playing = false;
    playButton.innerHTML = '&#9654;';
    writeHash();
  }

  playButton.addEventListener('click', () => (playing ? pause() : play()));
  document.getElementById('prev').addEventListener('click', () => { pause(); seekFrame(frame - 1); });
  document.getElementById('next').addEventListener('click', () => { pause(); seekFrame(frame + 1); });
  slider.addEventListener('input', () => { pause(); seekFrame(Number(slider.value)); });
  speedSelect.addEventListener('change', () => { speed = Number(speedSelect.value); });
  follow.addEventListener('change', () => { view.setFollow(follow.checked); });
  window.addEventListener('keydown', (ev) => {
    if (ev.target && ev.target.tagName === 'SELECT') return;
    if (ev.key === ' ') { ev.preventDefault(); playing ? pause() : play(); }
    else if (ev.key === 'ArrowRight') { ev.preventDefault(); pause(); ev.shiftKey ? seek(time + 1) : seekFrame(frame + 1); }
    else if (ev.key === 'ArrowLeft') { ev.preventDefault(); pause(); ev.shiftKey ? seek(time - 1) : seekFrame(frame - 1); }
    else if (ev.key === 'ArrowUp' || ev.key === 'ArrowDown') {
      ev.preventDefault();
      const i = speedSelect.selectedIndex + (ev.key === 'ArrowUp' ? 1 : -1);
      speedSelect.selectedIndex = Math.min(Math.max(i, 0), speedSelect.options.length - 1);
      speed = Number(speedSelect.value);
    } else if (ev.key === 'Home') { pause(); seekFrame(0); }
    else if (ev.key === 'End') { pause(); seekFrame(F - 1); }
    else if (ev.key === 'f') { follow.checked = !follow.checked; view.setFollow(follow.checked); }
  });
  window.addEventListener('hashchange', () => {
    const t = parseHashTime();
    if (t !== null && Math.abs(t - d.frame_t[frame]) > 1e-4) { pause(); seek(t); }
  });

  function resize() {
    view.resize();
    plots.resize();
    plots.setTime(d.frame_t[frame]);
    view.render(true);
  }
  window.addEventListener('resize', resize);

  function tick(now) {
    if (playing) {
      if (lastWall !== null) {
        time += (now - lastWall) / 1000 * speed;
        if (time >= tLast) { time = tLast; show(F - 1); pause(); }
        else {
          const k = frameAt(time);
          if (k !== frame) show(k);
        }
        if (now - lastHash > 250) { lastHash = now; const h = `#t=${d.frame_t[frame].toFixed(4).replace(/\.?0+$/, '')}`; history.replaceState(null, '', h); }
      }
      lastWall = now;
    }
    view.render(false);
    requestAnimationFrame(tick);
  }

  view.resize();
  const t0 = parseHashTime();
  seek(t0 === null ? tFirst : t0);

  window.fulcrumViewer = {
    frameCount: F,
    duration: d.t_last,
    tFirst: d.t_first,
    records: d.records,
    scenario: d.scenario,
    linkNames: d.links.map((l) => l.name),
    readyAt: performance.now(),
    get time() { return d.frame_t[frame]; },
    get frame() { return frame; },
    get playing() { return playing; },
    get renders() { return view.renders; },
    frameTime(k) { return d.frame_t[k]; },
    frameStep(k) { return d.first_step + d.frame_record[k]; },
    comAt(k) { return [d.com[3 * k], d.com[3 * k + 1], d.com[3 * k + 2]]; },
    seek(t) { pause(); seek(t); return d.frame_t[frame]; },
    seekFrame(k) { pause(); seekFrame(k); return frame; },
    play, pause,
    setSpeed(s) { speed = s; },
    project: (p) => view.project(p),
    linkPosition: (name) => view.linkPosition(name),
    markLink(name) { view.markLink(name); view.render(true); },
    render() { view.render(true); },
    plotCursors() { return plots.items.map((it) => parseFloat(it.line.style.left)); },
    plotRects() { return plots.items.map((it) => { const r = it.u.over.getBoundingClientRect(); return { left: r.left, top: r.top, width: r.width, height: r.height }; }); },
    webgl: view.webgl !== false,
    ready: true,
  };
  requestAnimationFrame(tick);
}
