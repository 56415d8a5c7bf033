// The page of `fulcrum view` in headless chromium (docs/viewer.md): a humanoid
// run and a pendulum run on the tilting floor, the pages of every scenario and
// shared robot, and a page in a chromium without WebGL. Exit 77 (ctest:
// skipped) only when chromium cannot start, and under CI=true not even then (exit 1).
//
//   node browser_test.mjs --fulcrum BIN --work DIR --repo SRC [--shared ROBOTS] [--screenshot FILE.png] [--part own|shared|all]
import fs from 'node:fs';
import path from 'node:path';
import { Tally, args, cannotRun, decodePng, logColumns, mustRun, run, sharedRobotScenarios, startBrowser, testPart } from './lib.mjs';

const a = args(process.argv);
const fulcrum = a.fulcrum, work = a.work, repo = a.repo, shared = a.shared;
const part = testPart(a, shared);
const BACKGROUND = [0x2a, 0x2f, 0x36];  // scene.background in scene.js

const { browser, why, profile } = await startBrowser();
if (!browser) cannotRun(why);
const T = new Tally();
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const measured = [];

// A run and its page.
function makeRun(name, scenario, duration) {
  const dir = path.join(work, name);
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios', scenario), '--out', dir, '--duration', String(duration), '--quiet']);
  const r = mustRun(fulcrum, ['view', dir]);
  T.check(`${name}: fulcrum view wrote view.html`, fs.existsSync(path.join(dir, 'view.html')), r.stdout.trim());
  return dir;
}

// Pixels of the 3D canvas in a screenshot.
function region(png, rect) {
  const x0 = Math.round(rect.left), y0 = Math.round(rect.top);
  const w = Math.round(rect.width), h = Math.round(rect.height);
  return { png, x0, y0, w, h, at(x, y) { const o = ((y0 + y) * png.width + x0 + x) * 4; return [png.px[o], png.px[o + 1], png.px[o + 2]]; } };
}

function nonBlank(r) {
  let off = 0;
  const colors = new Set();
  for (let y = 0; y < r.h; y += 2)
    for (let x = 0; x < r.w; x += 2) {
      const c = r.at(x, y);
      if (Math.abs(c[0] - BACKGROUND[0]) + Math.abs(c[1] - BACKGROUND[1]) + Math.abs(c[2] - BACKGROUND[2]) > 30) off += 1;
      colors.add((c[0] << 16) | (c[1] << 8) | c[2]);
    }
  return { fraction: off / ((r.w / 2) * (r.h / 2)), colors: colors.size };
}

function diffCount(r1, r2, box) {
  let n = 0;
  for (let y = Math.max(0, box.y0); y < Math.min(r1.h, box.y1); ++y)
    for (let x = Math.max(0, box.x0); x < Math.min(r1.w, box.x1); ++x) {
      const c1 = r1.at(x, y), c2 = r2.at(x, y);
      if (Math.abs(c1[0] - c2[0]) + Math.abs(c1[1] - c2[1]) + Math.abs(c1[2] - c2[2]) > 40) n += 1;
    }
  return n;
}

// Centroid of the magenta test marker (page pixels).
function magenta(r) {
  let sx = 0, sy = 0, n = 0;
  for (let y = 0; y < r.h; ++y)
    for (let x = 0; x < r.w; ++x) {
      const c = r.at(x, y);
      if (c[0] > 200 && c[1] < 80 && c[2] > 200) { sx += x; sy += y; n += 1; }
    }
  return n ? { x: r.x0 + sx / n + 0.5, y: r.y0 + sy / n + 0.5, n } : null;
}

async function shot(page) {
  await page.evaluate(() => window.fulcrumViewer.render());
  return decodePng(Buffer.from(await page.screenshot({ type: 'png' })));
}

async function open(file, hash = '', b = browser) {
  const page = await b.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e.message)));
  page.on('requestfailed', (q) => errors.push(`request failed: ${q.url().slice(0, 80)}`));
  // Self-contained: nothing is fetched but the file itself and its blob: modules.
  page.on('request', (q) => { if (!/^(file|blob|data):/.test(q.url())) errors.push(`network request: ${q.url().slice(0, 80)}`); });
  const t0 = Date.now();
  await page.goto('file://' + file + hash, { waitUntil: 'load', timeout: 60000 });
  await page.waitForFunction(() => (window.fulcrumViewer && window.fulcrumViewer.ready) || !document.getElementById('error').hidden, { timeout: 60000 });
  const failed = await page.evaluate(() => (document.getElementById('error').hidden ? '' : document.getElementById('error').textContent));
  if (failed) throw new Error(`${file}: the page failed: ${failed} ${errors.join(' | ')}`);
  const wall = Date.now() - t0;
  const readyAt = await page.evaluate(() => window.fulcrumViewer.readyAt);
  return { page, errors, wall, readyAt };
}

// The world position of a link at a log record, from `fulcrum dynamics` of
// the logged q (the engine's FK, independent of the page).
function linkFromEngine(dir, record, link) {
  const header = mustRun(fulcrum, ['log-csv', path.join(dir, 'run.flog'), '--list']).stdout.trim().split('\n').map((l) => l.split(' ')[0]);
  const qnames = header.filter((n) => n.startsWith('q.'));
  const cols = logColumns(fulcrum, path.join(dir, 'run.flog'), qnames);
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const scenarioYaml = fs.readFileSync(summary.scenario_path, 'utf8');
  const urdfRel = /urdf:\s*(\S+)/.exec(scenarioYaml)[1];
  const urdf = path.resolve(path.dirname(summary.scenario_path), urdfRel);
  const sample = { q: {}, v: {}, tau: {} };
  let floating = false;
  for (const n of qnames) {
    if (n.startsWith('q.base.')) { floating = true; continue; }
    const j = n.slice(2);
    sample.q[j] = cols[n][record]; sample.v[j] = 0; sample.tau[j] = 0;
  }
  if (floating) {
    sample.base = {
      position: ['x', 'y', 'z'].map((c) => cols[`q.base.${c}`][record]),
      quaternion_wxyz: ['qw', 'qx', 'qy', 'qz'].map((c) => cols[`q.base.${c}`][record]),
      linear_velocity: [0, 0, 0], angular_velocity: [0, 0, 0],
    };
  }
  const input = path.join(work, 'state.json');
  fs.writeFileSync(input, JSON.stringify({ samples: [sample] }));
  const out = JSON.parse(mustRun(fulcrum, ['dynamics', urdf, '--input', input, '--compact', ...(floating ? ['--floating'] : [])]).stdout);
  return out.samples[0].links[link].position;
}

async function checkPage(name, dir, opts) {
  const file = path.join(dir, 'view.html');
  const bytes = fs.statSync(file).size;
  const { page, errors, wall, readyAt } = await open(file);
  const V = await page.evaluate(() => ({
    frames: window.fulcrumViewer.frameCount, duration: window.fulcrumViewer.duration, tFirst: window.fulcrumViewer.tFirst,
    records: window.fulcrumViewer.records, links: window.fulcrumViewer.linkNames,
    lastTime: window.fulcrumViewer.frameTime(window.fulcrumViewer.frameCount - 1),
  }));
  measured.push({ name, bytes, frames: V.frames, wall_ms: wall, ready_ms: Math.round(readyAt) });

  // Frame count and duration against the log itself.
  const t = logColumns(fulcrum, path.join(dir, 'run.flog'), ['step', 't']);
  const n = t.t.length, tf = t.t[0], tl = t.t[n - 1];
  const onGrid = Math.floor((tl - tf) * 60 + 1e-6) + 1;
  const lastOnGrid = Math.abs(tf + (onGrid - 1) / 60 - tl) < 0.5 * 0.00025;
  T.check(`${name}: frame count matches the log at 60 fps`, V.frames === onGrid + (lastOnGrid ? 0 : 1), `${V.frames} frames, ${n} records`);
  T.check(`${name}: duration is the log's last t`, V.duration === tl && V.lastTime === tl, `${V.duration} s`);
  T.check(`${name}: first frame is the first record`, V.tFirst === tf && V.records === n);

  const canvasRect = await page.evaluate(() => { const r = document.querySelector('#view3d canvas').getBoundingClientRect(); return { left: r.left, top: r.top, width: r.width, height: r.height }; });
  const inside = async () => page.evaluate((rect) => {
    const v = window.fulcrumViewer;
    return v.linkNames.map((l) => v.project(v.linkPosition(l))).every((p) => p.x > rect.left + 2 && p.x < rect.left + rect.width - 2 && p.y > rect.top + 2 && p.y < rect.top + rect.height - 2 && p.depth < 1);
  }, canvasRect);
  const bbox = async () => page.evaluate((rect) => {
    const v = window.fulcrumViewer;
    const ps = v.linkNames.map((l) => v.project(v.linkPosition(l)));
    return { x0: Math.min(...ps.map((p) => p.x)) - rect.left, x1: Math.max(...ps.map((p) => p.x)) - rect.left, y0: Math.min(...ps.map((p) => p.y)) - rect.top, y1: Math.max(...ps.map((p) => p.y)) - rect.top };
  }, canvasRect);

  await page.evaluate(() => window.fulcrumViewer.seekFrame(0));
  const in0 = await inside();
  const b0 = await bbox();
  const s0 = region(await shot(page), canvasRect);
  const mid = tf + 0.5 * (tl - tf);
  await page.evaluate((x) => window.fulcrumViewer.seek(x), opts.midTime ?? mid);
  const in1 = await inside();
  const b1 = await bbox();
  const s1 = region(await shot(page), canvasRect);
  if (a.screenshot && opts.docShot) fs.writeFileSync(a.screenshot, Buffer.from(await page.screenshot({ type: 'png' })));
  const nb0 = nonBlank(s0), nb1 = nonBlank(s1);
  T.check(`${name}: screenshot at t0 is not blank`, nb0.fraction > 0.05 && nb0.colors > 50, `${(100 * nb0.fraction).toFixed(1)}% off background, ${nb0.colors} colours`);
  T.check(`${name}: screenshot at mid-run is not blank`, nb1.fraction > 0.05 && nb1.colors > 50, `${(100 * nb1.fraction).toFixed(1)}% off background, ${nb1.colors} colours`);
  T.check(`${name}: every link is inside the frame at t0 and mid-run`, in0 && in1);
  const box = { x0: Math.floor(Math.min(b0.x0, b1.x0)) - 20, x1: Math.ceil(Math.max(b0.x1, b1.x1)) + 20, y0: Math.floor(Math.min(b0.y0, b1.y0)) - 20, y1: Math.ceil(Math.max(b0.y1, b1.y1)) + 20 };
  const dRobot = diffCount(s0, s1, box);
  T.check(`${name}: t0 and mid-run differ where the robot is`, dRobot > 150, `${dRobot} pixels differ in the robot's box`);

  // Seeking moves the plot cursors; clicking a plot seeks.
  await page.evaluate((x) => window.fulcrumViewer.seek(x), tf + 0.25 * (tl - tf));
  const c1 = await page.evaluate(() => window.fulcrumViewer.plotCursors());
  await page.evaluate((x) => window.fulcrumViewer.seek(x), tf + 0.75 * (tl - tf));
  const c2 = await page.evaluate(() => window.fulcrumViewer.plotCursors());
  T.check(`${name}: seeking moves every plot's cursor`, c1.length > 0 && c1.every((x, i) => c2[i] - x > 20), `${c1.length} plots, ${c1.map((x, i) => (c2[i] - x).toFixed(0)).join(' ')} px`);
  const hash = await page.evaluate(() => window.location.hash);
  const tNow = await page.evaluate(() => window.fulcrumViewer.time);
  T.check(`${name}: the URL follows the seek`, Math.abs(Number(hash.replace('#t=', '')) - tNow) < 1e-4, hash);
  const rects = await page.evaluate(() => window.fulcrumViewer.plotRects());
  const r0 = rects[0];
  await page.mouse.click(r0.left + 0.2 * r0.width, r0.top + 0.5 * r0.height);
  const tClick = await page.evaluate(() => window.fulcrumViewer.time);
  T.check(`${name}: a click on a plot seeks there`, tClick < tNow && tClick > tf, `t = ${tClick.toFixed(3)} s (was ${tNow.toFixed(3)})`);

  // Keys: right arrow steps a frame, space plays.
  const f0 = await page.evaluate(() => window.fulcrumViewer.frame);
  await page.focus('#view3d');
  await page.keyboard.press('ArrowRight');
  const f1 = await page.evaluate(() => window.fulcrumViewer.frame);
  T.check(`${name}: right arrow steps one frame`, f1 === f0 + 1, `${f0} -> ${f1}`);
  await page.keyboard.press(' ');
  await new Promise((r) => setTimeout(r, 600));
  const playing = await page.evaluate(() => ({ p: window.fulcrumViewer.playing, f: window.fulcrumViewer.frame }));
  await page.keyboard.press(' ');
  T.check(`${name}: space plays`, playing.f > f1, `frame ${f1} -> ${playing.f}`);

  // A known link lands where the engine says (a few pixels).
  const k = Math.floor(V.frames / 2);
  const step = await page.evaluate((kk) => { window.fulcrumViewer.seekFrame(kk); return window.fulcrumViewer.frameStep(kk); }, k);
  const record = step - t.step[0];
  for (const link of opts.links) {
    const p = linkFromEngine(dir, record, link);
    await page.evaluate((l) => window.fulcrumViewer.markLink(l), link);
    const expect = await page.evaluate((pp) => window.fulcrumViewer.project(pp), p);
    const found = magenta(region(await shot(page), canvasRect));
    const dist = found ? Math.hypot(found.x - expect.x, found.y - expect.y) : Infinity;
    T.check(`${name}: link '${link}' rendered where the engine puts it`, dist < 3,
      found ? `${dist.toFixed(2)} px (marker at ${found.x.toFixed(1)}, ${found.y.toFixed(1)}; projected ${expect.x.toFixed(1)}, ${expect.y.toFixed(1)}; ${found.n} px)` : 'no marker found');
  }
  // Follow: the camera keeps its offset to the CoG, so the CoG stays on the same pixel.
  const kA = Math.floor(V.frames / 4), kB = V.frames - 1;
  await page.evaluate((kk) => window.fulcrumViewer.seekFrame(kk), kA);
  await page.click('#follow');
  const pA = await page.evaluate((kk) => window.fulcrumViewer.project(window.fulcrumViewer.comAt(kk)), kA);
  await page.evaluate((kk) => window.fulcrumViewer.seekFrame(kk), kB);
  const pB = await page.evaluate((kk) => window.fulcrumViewer.project(window.fulcrumViewer.comAt(kk)), kB);
  const moved = await page.evaluate((ka, kb) => { const v = window.fulcrumViewer, a = v.comAt(ka), b = v.comAt(kb); return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }, kA, kB);
  await page.click('#follow');
  T.check(`${name}: follow keeps the CoG on its pixel`, Math.hypot(pA.x - pB.x, pA.y - pB.y) < 0.5,
    `CoG moved ${(1000 * moved).toFixed(1)} mm, its pixel ${Math.hypot(pA.x - pB.x, pA.y - pB.y).toFixed(2)} px`);
  T.check(`${name}: no console errors, no network requests`, errors.length === 0, errors.slice(0, 3).join(' | '));
  await page.close();

  // #t= opens paused at that time.
  const at = tf + 0.3 * (tl - tf);
  const h = await open(file, `#t=${at}`);
  const st = await h.page.evaluate(() => ({ t: window.fulcrumViewer.time, p: window.fulcrumViewer.playing, slider: Number(document.getElementById('slider').value), f: window.fulcrumViewer.frame }));
  T.check(`${name}: #t=${at.toFixed(3)} opens paused there`, Math.abs(st.t - at) <= 0.5 / 60 + 1e-9 && !st.p && st.slider === st.f, `t = ${st.t}`);
  T.check(`${name}: no console errors with #t=`, h.errors.length === 0, h.errors.slice(0, 3).join(' | '));
  await h.page.close();
}

try {
  // Every scenario and a fall of each shared robot: the page loads without
  // errors, draws something and keeps the robot in the frame.
  const pages = [];
  let kick = null;
  if (part !== 'shared') {
    kick = makeRun('kick', 'humanoid_kick.yaml', 2.0);
    await checkPage('humanoid_kick', kick, { links: ['l_foot', 'torso'], midTime: 1.6, docShot: true });
    const pend = makeRun('pendulum', 'pendulum_moving_floor_1dof.yaml', 2.0);
    await checkPage('pendulum_moving_floor_1dof', pend, { links: ['upper'] });
    for (const file of fs.readdirSync(path.join(repo, 'scenarios')).filter((x) => x.endsWith('.yaml')).sort()) {
      const dir = path.join(work, 'all', path.basename(file, '.yaml'));
      mustRun(fulcrum, ['run', path.join(repo, 'scenarios', file), '--out', dir, '--duration', '0.3', '--quiet', '--view']);
      pages.push({ name: `scenario ${file}`, file: path.join(dir, 'view.html') });
    }
    const dir = path.join(work, 'all', 'diverged');
    run(fulcrum, ['run', path.join(repo, 'tests/data/sim/diverge.yaml'), '--out', dir, '--quiet', '--view']);  // exits 1: it diverges
    pages.push({ name: 'a run that diverged', file: path.join(dir, 'view.html') });
  }
  if (part === 'own') {
    // the shared robots are viewer.browser_shared_robots
  } else if (shared && fs.existsSync(shared)) {
    for (const { robot, scenario, why } of sharedRobotScenarios(shared, work)) {
      if (!scenario) { T.skip(`robot ${robot}`, why); continue; }
      const dir = path.join(work, 'robots', robot);
      mustRun(fulcrum, ['run', scenario, '--out', dir, '--quiet', '--view']);
      pages.push({ name: `robot ${robot}`, file: path.join(dir, 'view.html') });
    }
  } else {
    T.skip('shared robots', `${shared} is absent`);
  }
  for (const { name, file } of pages) {
    const { page, errors, readyAt } = await open(file);
    const rect = await page.evaluate(() => { const r = document.querySelector('#view3d canvas').getBoundingClientRect(); return { left: r.left, top: r.top, width: r.width, height: r.height }; });
    await page.evaluate(() => window.fulcrumViewer.seekFrame(window.fulcrumViewer.frameCount - 1));
    const inFrame = await page.evaluate((r) => {
      const v = window.fulcrumViewer;
      return v.linkNames.map((l) => v.project(v.linkPosition(l))).every((p) => p.x > r.left && p.x < r.left + r.width && p.y > r.top && p.y < r.top + r.height);
    }, rect);
    const nb = nonBlank(region(await shot(page), rect));
    T.check(`${name}: loads without errors, draws, the robot in the frame`, errors.length === 0 && nb.colors > 50 && inFrame,
      `ready ${Math.round(readyAt)} ms, ${nb.colors} colours${errors.length ? ', ' + errors[0] : ''}${inFrame ? '' : ', a link outside the frame'}`);
    await page.close();
  }
  // Without WebGL (chromium --disable-webgl --disable-3d-apis): the page says
  // the 3D view is not available, and the plots, the clock and seeking work.
  const noGl = part === 'shared' ? { skipped: true } : await startBrowser(['--disable-webgl', '--disable-3d-apis']);
  if (noGl.skipped) {
    // the project's own page: in viewer.browser
  } else if (!noGl.browser) {
    T.check('no WebGL: chromium starts with --disable-webgl --disable-3d-apis', false, noGl.why);
  } else {
    try {
      const { page, errors } = await open(path.join(kick, 'view.html'), '', noGl.browser);
      const st = await page.evaluate(() => {
        const n = document.getElementById('no3d');
        const r = n ? n.getBoundingClientRect() : null;
        return { webgl: window.fulcrumViewer.webgl, notice: n ? n.textContent : '', visible: Boolean(r && r.width > 100 && r.height > 10),
          canvases: document.querySelectorAll('#view3d canvas').length, plots: document.querySelectorAll('#plots .plot').length };
      });
      T.check('no WebGL: the page says the 3D view is not available', st.webgl === false && st.visible && /WebGL could not start/.test(st.notice) && st.canvases === 0,
        st.notice.slice(0, 90));
      const t = logColumns(fulcrum, path.join(kick, 'run.flog'), ['t']).t;
      const tf = t[0], tl = t[t.length - 1];
      await page.evaluate((x) => window.fulcrumViewer.seek(x), tf + 0.25 * (tl - tf));
      const c1 = await page.evaluate(() => window.fulcrumViewer.plotCursors());
      await page.evaluate((x) => window.fulcrumViewer.seek(x), tf + 0.75 * (tl - tf));
      const c2 = await page.evaluate(() => window.fulcrumViewer.plotCursors());
      const clock = await page.evaluate(() => document.getElementById('time').textContent);
      T.check('no WebGL: the plots are drawn and follow the clock', st.plots === 4 && c1.length === 4 && c1.every((x, i) => c2[i] - x > 20) && /^t = /.test(clock),
        `${st.plots} plots, cursors moved ${c1.map((x, i) => (c2[i] - x).toFixed(0)).join(' ')} px, ${clock}`);
      // Only three.js's own report of the missing context reaches the console.
      const others = errors.filter((e) => !/WebGL/.test(e));
      T.check('no WebGL: no page errors', others.length === 0, others.slice(0, 3).join(' | '));
      await page.close();
    } finally {
      await noGl.browser.close();
      fs.rmSync(noGl.profile, { recursive: true, force: true });
    }
  }
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
for (const m of measured)
  console.log(`measured ${m.name}: ${m.bytes} bytes, ${m.frames} frames, ready ${m.ready_ms} ms after navigation (${m.wall_ms} ms wall from goto)`);
T.finish();
