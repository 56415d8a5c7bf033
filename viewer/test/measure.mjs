// Page sizes and load times of `fulcrum view` for the full-length paper
// scenarios, in headless chromium (the numbers in docs/viewer.md).
//
//   node viewer/test/measure.mjs --fulcrum BIN --work DIR --repo SRC [--loads 3]
import fs from 'node:fs';
import path from 'node:path';
import { args, mustRun, startBrowser } from './lib.mjs';

const a = args(process.argv);
const loads = Number(a.loads || 3);
const { browser, why, profile } = await startBrowser();
if (!browser) { console.log(`SKIP: ${why}`); process.exit(77); }
fs.mkdirSync(a.work, { recursive: true });
const runs = fs.readdirSync(path.join(a.repo, 'scenarios')).filter((x) => x.endsWith('.yaml')).sort()
  .map((f) => ({ name: path.basename(f, '.yaml'), argv: [] }));
runs.push({ name: 'humanoid_kick', label: 'humanoid_kick (10 s)', argv: ['--duration', '10'] });
console.log('| run | simulated [s] | frames (60 fps) | page [bytes] | view [s] | ready after navigation [ms], median of ' + loads + ' |');
console.log('| --- | --- | --- | --- | --- | --- |');
try {
  for (const r of runs) {
    const dir = path.join(a.work, (r.label || r.name).replace(/[^a-z0-9_]+/gi, '_'));
    mustRun(a.fulcrum, ['run', path.join(a.repo, 'scenarios', r.name + '.yaml'), '--out', dir, '--quiet', ...r.argv]);
    const t0 = process.hrtime.bigint();
    mustRun(a.fulcrum, ['view', dir, '--quiet']);
    const viewS = Number(process.hrtime.bigint() - t0) / 1e9;
    const file = path.join(dir, 'view.html');
    const times = [];
    let info = null;
    for (let i = 0; i < loads; ++i) {
      const page = await browser.newPage();
      await page.goto('file://' + file, { waitUntil: 'load', timeout: 60000 });
      await page.waitForFunction(() => window.fulcrumViewer && window.fulcrumViewer.ready, { timeout: 60000 });
      info = await page.evaluate(() => ({ ready: window.fulcrumViewer.readyAt, frames: window.fulcrumViewer.frameCount, duration: window.fulcrumViewer.duration }));
      times.push(info.ready);
      await page.close();
    }
    times.sort((x, y) => x - y);
    console.log(`| ${r.label || r.name} | ${info.duration} | ${info.frames} | ${fs.statSync(file).size} | ${viewS.toFixed(2)} | ${Math.round(times[Math.floor(times.length / 2)])} |`);
  }
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
