// Helpers of the viewer tests: running fulcrum, checks with a tally, PNG
// decoding (node's zlib) and starting Debian's chromium headless.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';

export function args(argv) {
  const out = {};
  for (let i = 2; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  return out;
}

export function run(bin, argv, opts = {}) {
  const r = spawnSync(bin, argv, { encoding: 'utf8', maxBuffer: 1 << 28, ...opts });
  if (r.error) throw r.error;
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

export function mustRun(bin, argv, opts = {}) {
  const r = run(bin, argv, opts);
  if (r.status !== 0) throw new Error(`${bin} ${argv.join(' ')}: exit ${r.status}\n${r.stderr}${r.stdout}`);
  return r;
}

export class Tally {
  constructor() { this.passed = 0; this.failed = 0; this.skipped = 0; }
  check(name, ok, detail = '') {
    if (ok) { this.passed += 1; console.log(`ok   ${name}${detail ? ' (' + detail + ')' : ''}`); }
    else { this.failed += 1; console.log(`FAIL ${name}${detail ? ': ' + detail : ''}`); }
    return ok;
  }
  skip(name, why) { this.skipped += 1; console.log(`skip ${name}: ${why}`); }
  finish() {
    console.log(`${this.passed} passed, ${this.failed} failed, ${this.skipped} skipped`);
    process.exit(this.failed ? 1 : 0);
  }
}

// The signals of a log as columns (fulcrum log-csv).
export function logColumns(fulcrum, flog, signals) {
  const r = mustRun(fulcrum, ['log-csv', flog, '--signals', signals.join(',')]);
  const lines = r.stdout.trim().split('\n');
  const names = lines[0].split(',');
  const cols = Object.fromEntries(names.map((n) => [n, []]));
  for (const line of lines.slice(1)) line.split(',').forEach((x, i) => cols[names[i]].push(Number(x)));
  return cols;
}

// 8-bit RGB / RGBA, non-interlaced PNG (what chromium's screenshots are).
export function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let off = 8, width = 0, height = 0, bitDepth = 0, colorType = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString('ascii', off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4);
      bitDepth = body[8]; colorType = body[9];
      if (body[12] !== 0) throw new Error('interlaced PNG');
    } else if (type === 'IDAT') idat.push(body);
    else if (type === 'IEND') break;
    off += 12 + len;
  }
  if (bitDepth !== 8 || (colorType !== 2 && colorType !== 6)) throw new Error(`PNG depth ${bitDepth} type ${colorType}`);
  const bpp = colorType === 6 ? 4 : 3;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const px = new Uint8Array(width * height * 4);
  let prev = new Uint8Array(stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = new Uint8Array(stride);
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? cur[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
      let v = line[x];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[x] = v & 255;
    }
    for (let x = 0; x < width; ++x) {
      const o = (y * width + x) * 4;
      px[o] = cur[x * bpp]; px[o + 1] = cur[x * bpp + 1]; px[o + 2] = cur[x * bpp + 2]; px[o + 3] = bpp === 4 ? cur[x * bpp + 3] : 255;
    }
    prev = cur;
  }
  return { width, height, px };
}

export const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  // WebGL without a GPU: ANGLE on SwiftShader.
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

export function findChromium() {
  if (process.env.CHROMIUM) return fs.existsSync(process.env.CHROMIUM) ? process.env.CHROMIUM : null;
  return ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((c) => fs.existsSync(c)) || null;
}

// Starts chromium through puppeteer-core; null (with the reason) when it cannot start.
// extra: more chromium flags (the no-WebGL check passes --disable-webgl --disable-3d-apis).
export async function startBrowser(extra = []) {
  const exe = findChromium();
  if (!exe) return { browser: null, why: 'no chromium (looked for $CHROMIUM, else /usr/bin/chromium and /usr/bin/chromium-browser; scripts/setup.sh installs Debian\'s chromium)' };
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch (e) {
    throw new Error(`puppeteer-core is not installed in viewer/node_modules (run 'npm ci' in viewer/, as scripts/setup.sh does): ${e.message}`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'fulcrum-chromium-'));
  try {
    const browser = await puppeteer.launch({
      executablePath: exe, headless: true, args: [...CHROMIUM_FLAGS, ...extra, `--user-data-dir=${profile}`],
      defaultViewport: { width: 1200, height: 720, deviceScaleFactor: 1 }, timeout: 60000,
    });
    return { browser, profile };
  } catch (e) {
    fs.rmSync(profile, { recursive: true, force: true });
    return { browser: null, why: `${exe} did not start: ${String(e.message).split('\n')[0]}` };
  }
}

// A 0.3 s fall under gravity of each robot in ../shared/robots, as scenario
// files written into `work`: soles on the feet (the foot link's frame) of the
// legged robots, resting on the ground at t = 0; the arm and the double
// pendulum hang from their fixed base. [{robot, scenario}] or {robot, why}.
const FEET = {
  atlas: ['l_foot', 'r_foot'], g1: ['left_ankle_roll_link', 'right_ankle_roll_link'], h1: ['left_ankle_link', 'right_ankle_link'],
  icub: ['l_sole', 'r_sole'], nao: ['l_sole', 'r_sole'], solo12: ['FL_FOOT', 'FR_FOOT', 'HL_FOOT', 'HR_FOOT'],
  double_pendulum: null, panda: null,
};
// Under CI=true a test that cannot run is a failure, not a skip.
export const IN_CI = process.env.CI === 'true';
export function cannotRun(why) {
  if (IN_CI) {
    console.log(`FAIL: ${why} (CI=true: the test must run)`);
    process.exit(1);
  }
  console.log(`SKIP: ${why}`);
  process.exit(77);
}

// The part of a viewer test to run (--part): "own" (the project's scenarios and
// files), "shared" (the robots of ../shared/robots: its own ctest entry, which
// reports skipped, exit 77, when that folder is absent), or "all" (both).
export function testPart(a, shared) {
  const part = a.part || 'all';
  if (!['own', 'shared', 'all'].includes(part)) throw new Error(`--part: expected own, shared or all, got '${part}'`);
  if (part === 'shared' && !(shared && fs.existsSync(shared))) {
    console.log(`SKIP: ${shared} is absent (the shared robots)`);
    process.exit(77);
  }
  return part;
}

export function sharedRobotScenarios(shared, work) {
  const out = [];
  for (const robot of fs.readdirSync(shared).filter((x) => fs.statSync(path.join(shared, x)).isDirectory()).sort()) {
    const urdf = fs.readdirSync(path.join(shared, robot)).find((x) => x.endsWith('.urdf'));
    if (!urdf) continue;
    if (!(robot in FEET)) { out.push({ robot, why: 'no feet listed for it in viewer/test/lib.mjs' }); continue; }
    const feet = FEET[robot];
    const small = robot === 'solo12' || robot === 'nao';
    const lines = [`name: fall_${robot}`, 'robot:', `  urdf: ${path.join(shared, robot, urdf)}`, `  floating: ${feet ? 'true' : 'false'}`,
      'physics: {dt: 0.0005, duration: 0.3}'];
    if (feet) {
      lines.push('contact:', '  soles:');
      for (const foot of feet) lines.push(`    - {frame: ${foot}, length: ${small ? 0.04 : 0.2}, width: ${small ? 0.03 : 0.1}}`);
      lines.push('initial: {settle: true}');
    }
    const scenario = path.join(work, `fall_${robot}.yaml`);
    fs.writeFileSync(scenario, lines.join('\n') + '\n');
    out.push({ robot, scenario });
  }
  return out;
}
