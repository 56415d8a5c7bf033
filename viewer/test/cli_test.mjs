// `fulcrum view` without a browser (docs/viewer.md): bad input (one clear
// line, exit 1, no page written), meshes found and not found, --signals, the
// page size of 10 s of the humanoid, every scenario in scenarios/ and a short
// fall of each robot in ../shared/robots (skipped, saying so, when absent).
//
//   node cli_test.mjs --fulcrum BIN --work DIR --repo SRC --shared ROBOTS [--part own|shared|all]
import fs from 'node:fs';
import path from 'node:path';
import { Tally, args, logColumns, mustRun, run, sharedRobotScenarios, testPart } from './lib.mjs';

const a = args(process.argv);
const fulcrum = a.fulcrum, work = a.work, repo = a.repo, shared = a.shared;
const part = testPart(a, shared);
const T = new Tally();
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
if (part === 'shared') {
  sharedRobots();
  T.finish();
}

function pageData(file) {
  const html = fs.readFileSync(file, 'utf8');
  const open = '<script type="application/json" id="fulcrum-data">';
  const i = html.indexOf(open);
  const j = html.indexOf('</script>', i);
  return JSON.parse(html.slice(i + open.length, j));
}

function leftovers(dir) {
  return fs.existsSync(dir) ? fs.readdirSync(dir).filter((f) => f.includes('.html')) : [];
}

// One clear line on stderr, exit 1, no page (nor its .tmp) left.
function bad(name, argv, pattern, outDir) {
  const r = run(fulcrum, argv);
  const lines = r.stderr.trim().split('\n').filter((l) => l.startsWith('fulcrum: error:'));
  const left = outDir ? leftovers(outDir) : [];
  T.check(`${name}: exit 1 with one error line`, r.status === 1 && lines.length === 1 && pattern.test(lines[0]),
    `exit ${r.status}: ${r.stderr.trim().split('\n').slice(-1)[0]}`);
  if (outDir) T.check(`${name}: no page written`, left.length === 0, left.join(' '));
}

// A small run of the humanoid (its signals.csv, summary.json, run.flog).
const kick = path.join(work, 'kick');
mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_kick.yaml'), '--out', kick, '--duration', '0.5', '--quiet']);

// ---- bad input ---------------------------------------------------------------
const empty = path.join(work, 'empty');
fs.mkdirSync(empty);
bad('missing log', ['view', path.join(work, 'nowhere.flog'), '--out', path.join(empty, 'v.html')], /nowhere\.flog: cannot open log: no such file/, empty);
bad('folder without run.flog', ['view', empty], /empty: no run\.flog in this folder/, empty);
const trunc = path.join(work, 'truncated');
fs.mkdirSync(trunc);
const logBytes = fs.readFileSync(path.join(kick, 'run.flog'));
fs.writeFileSync(path.join(trunc, 'run.flog'), logBytes.subarray(0, Math.floor(logBytes.length / 2)));
bad('truncated log', ['view', trunc], /truncated[\\/]run\.flog: /, trunc);
const garbage = path.join(work, 'garbage');
fs.mkdirSync(garbage);
fs.writeFileSync(path.join(garbage, 'run.flog'), 'this is not a log\n');
bad('not a log', ['view', garbage], /garbage[\\/]run\.flog: not a Fulcrum log/, garbage);
const flipped = path.join(work, 'flipped');
fs.mkdirSync(flipped);
const f = Buffer.from(logBytes);
f[f.length - 48 - 1] ^= 0xff;  // the last record's state hash: the whole-run hash no longer matches
fs.writeFileSync(path.join(flipped, 'run.flog'), f);
bad('corrupt record', ['view', flipped], /flipped[\\/]run\.flog: /, flipped);

// An unknown signal: nothing written, an existing page left as it was.
const good = path.join(work, 'good.html');
mustRun(fulcrum, ['view', kick, '--out', good, '--quiet']);
const before = fs.readFileSync(good);
bad('unknown signal', ['view', kick, '--signals', 'com_x,no_such_signal', '--out', good], /signals\.csv: no signal 'no_such_signal'/);
T.check('unknown signal: the existing page is unchanged', Buffer.compare(before, fs.readFileSync(good)) === 0 && !fs.existsSync(good + '.tmp'));
bad('unknown log signal (a bare .flog)', ['view', path.join(trunc, '..', 'kick', 'run.flog'), '--signals', 'nope', '--out', path.join(empty, 'x.html')], /signals\.csv: no signal 'nope'/, empty);
const bare = path.join(work, 'bare');
fs.mkdirSync(bare);
fs.copyFileSync(path.join(kick, 'run.flog'), path.join(bare, 'k.flog'));
bad('unknown signal of a log without signals.csv', ['view', path.join(bare, 'k.flog'), '--signals', 'q.nope'], /k\.flog: no signal 'q\.nope'/, bare);
bad('missing viewer files', ['view', kick, '--viewer-dir', path.join(work, 'no-viewer'), '--out', path.join(empty, 'y.html')], /no-viewer[\\/]src[\\/]index\.html: missing/, empty);
const usage = run(fulcrum, ['view', kick, '--fps', '0']);
T.check('--fps 0: exit 2 (bad command line)', usage.status === 2 && /--fps/.test(usage.stderr), usage.stderr.trim());

// ---- good input ----------------------------------------------------------------
{
  const d = pageData(good);
  T.check('default plots: torque, ZMP, CoG, angular momentum', d.plots.length === 4 && d.plots[0].series.includes('tau_d_y.r_sole') && d.plots[0].series.includes('tau_y.r_sole') && d.plots[3].series.includes('L_y'), d.plots.map((p) => p.title).join(' | '));
  T.check('summary metrics embedded', d.summary && d.summary.fell === false && typeof d.summary.metrics.torque_rms_error === 'number');
  const sel = path.join(work, 'sel.html');
  mustRun(fulcrum, ['view', kick, '--signals', 'com_x, L_y', '--out', sel, '--fps', '30']);
  const s = pageData(sel);
  T.check('--signals: one plot of those signals', s.plots.length === 1 && s.plots[0].series.join(',') === 'com_x,L_y');
  T.check('--fps 30: frames at 30 fps', s.frames === Math.floor((s.t_last - s.t_first) * 30 + 1e-6) + 1 + (Math.abs(s.t_first + Math.floor((s.t_last - s.t_first) * 30 + 1e-6) / 30 - s.t_last) < 1e-9 ? 0 : 1), `${s.frames} frames`);
  const b = mustRun(fulcrum, ['view', path.join(bare, 'k.flog')]);
  const bd = pageData(path.join(bare, 'view.html'));
  T.check('a bare .flog: plots from the log', bd.plots.length >= 2 && bd.plots[0].series[0].startsWith('ft.') && bd.summary === null, b.stdout.trim());
}

// ---- contact point statuses ---------------------------------------------------------
// From a replay of the run: at every frame, per sole, the touching and the
// sliding points agree with the log's counts. A resumed run is not replayed:
// the statuses are estimated from the counts, with a warning.
function statusesAgree(dir, page) {
  const d = pageData(page);
  const dec = (b64, T) => { const b = Buffer.from(b64, 'base64'); return new T(b.buffer.slice(b.byteOffset, b.byteOffset + b.length)); };
  const st = dec(d.contact, Uint8Array), recs = dec(d.frame_record, Int32Array);
  const names = d.soles.flatMap((so) => [`contact.${so.name}.points`, `contact.${so.name}.sliding`]);
  const cols = logColumns(fulcrum, path.join(dir, 'run.flog'), names);
  const P = d.soles.reduce((n, so) => n + so.points.length, 0);
  let bad = 0, touching = 0;
  for (let k = 0; k < d.frames; ++k) {
    let first = 0;
    for (const so of d.soles) {
      const pts = Array.from(st.subarray(k * P + first, k * P + first + so.points.length));
      first += so.points.length;
      const t = pts.filter((x) => x > 0).length, sl = pts.filter((x) => x === 2).length;
      touching += t;
      if (t !== cols[`contact.${so.name}.points`][recs[k]] || sl !== cols[`contact.${so.name}.sliding`][recs[k]]) bad += 1;
    }
  }
  return { bad, touching, frames: d.frames };
}
{
  const r = run(fulcrum, ['view', kick, '--out', path.join(work, 'status.html')]);
  const a1 = statusesAgree(kick, path.join(work, 'status.html'));
  T.check('contact statuses from the replay agree with the logged counts at every frame', r.status === 0 && !/estimated/.test(r.stderr) && a1.bad === 0 && a1.touching > 0,
    `${a1.frames} frames, ${a1.touching} touching points in all, ${a1.bad} disagreeing`);
  const ck = path.join(work, 'kick.ck');
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_kick.yaml'), '--out', path.join(work, 'kick_ck'), '--duration', '0.5', '--quiet', '--checkpoint-at', '800', '--checkpoint', ck]);
  const resumed = path.join(work, 'resumed');
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_kick.yaml'), '--out', resumed, '--duration', '0.5', '--quiet', '--resume', ck]);
  const r2 = run(fulcrum, ['view', resumed]);
  const a2 = statusesAgree(resumed, path.join(resumed, 'view.html'));
  T.check('a resumed run: replayed from its start checkpoint', r2.status === 0 && !/estimated/.test(r2.stderr) && a2.bad === 0,
    `${a2.frames} frames, ${a2.touching} touching points, ${a2.bad} disagreeing`);
  // A log whose recorded push no longer gives its steps (an external wrench
  // edited in record 0: the reader's checks do not cover input fields): the
  // statuses are estimated from the counts, with a warning naming the step.
  const push = path.join(work, 'push_edited');
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_push_one_leg.yaml'), '--out', push, '--duration', '0.2', '--quiet']);
  const names = mustRun(fulcrum, ['log-csv', path.join(push, 'run.flog'), '--list']).stdout.trim().split('\n').map((l) => l.split(' ')[0]);
  const flog = fs.readFileSync(path.join(push, 'run.flog'));
  const H = Number(flog.readBigUInt64LE(16));
  flog.writeDoubleLE(200.0, 40 + H + 8 * names.indexOf('ext.torso.fx'));
  fs.writeFileSync(path.join(push, 'run.flog'), flog);
  const r3 = run(fulcrum, ['view', push]);
  const a3 = statusesAgree(push, path.join(push, 'view.html'));
  T.check('a log this build does not replay: statuses estimated from the counts, with a warning', r3.status === 0 &&
    /contact point statuses estimated from the logged counts \(this build's replay differs from the log at step \d+: q\[/.test(r3.stderr) && a3.bad === 0,
    r3.stderr.trim().split('\n').slice(-1)[0]);
}

// ---- a run that diverged ----------------------------------------------------------
{
  const dir = path.join(work, 'diverged');
  const r = run(fulcrum, ['run', path.join(repo, 'tests/data/sim/diverge.yaml'), '--out', dir, '--quiet', '--view']);
  const page = path.join(dir, 'view.html');
  const d = fs.existsSync(page) ? pageData(page) : null;
  T.check('a diverged run: run --view exits 1 with the divergence and still writes the page of the steps before',
    r.status === 1 && /simulation diverged/.test(r.stderr) && d && d.completed === false && /diverged/.test(d.error) && d.records === 8,
    d ? `${d.records} records, error: ${d.error}` : r.stderr.trim());
}

// ---- summary.json and signals.csv of another run ---------------------------------
{
  // The kick's 0.5 s run (above) and a 0.3 s run: the 0.5 s run's files beside
  // the 0.3 s log are another run's. The page leaves them out, and says so.
  const other = path.join(work, 'other_run');
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_kick.yaml'), '--out', other, '--duration', '0.3', '--quiet']);
  const own = JSON.parse(fs.readFileSync(path.join(other, 'summary.json'), 'utf8')).run_hash;
  const theirs = JSON.parse(fs.readFileSync(path.join(kick, 'summary.json'), 'utf8')).run_hash;
  fs.copyFileSync(path.join(kick, 'summary.json'), path.join(other, 'summary.json'));
  fs.copyFileSync(path.join(kick, 'signals.csv'), path.join(other, 'signals.csv'));
  const r = run(fulcrum, ['view', other]);
  const warn = r.stderr.split('\n').filter((l) => l.startsWith('fulcrum: warning:'));
  const hashWarn = warn.filter((l) => l.includes(`summary.json: run_hash ${theirs} is not the log's`) && l.includes(own) &&
    l.includes('summary.json and signals.csv left out of the page'));
  const d = pageData(path.join(other, 'view.html'));
  T.check('another run\'s summary.json and signals.csv: exit 0, one warning naming both run hashes', r.status === 0 && own !== theirs && hashWarn.length === 1,
    r.stderr.trim());
  T.check('another run\'s summary.json and signals.csv: left out of the page, the plots from the log',
    d.summary === null && d.plots.length > 0 && d.plots.every((p) => /\(log\)/.test(p.title)) && d.warnings.some((w) => w.includes(`run_hash ${theirs}`)),
    d.plots.map((p) => p.title).join('; '));
  // Without summary.json: a signals.csv running past the log's end.
  fs.rmSync(path.join(other, 'summary.json'));
  const r2 = run(fulcrum, ['view', other]);
  const d2 = pageData(path.join(other, 'view.html'));
  T.check('a signals.csv longer than the log: one warning, left out', r2.status === 0 &&
    r2.stderr.split('\n').filter((l) => /signals\.csv: its rows \(t [-0-9.e]+ to 0\.49[0-9]*\) are not the log's run \(t [-0-9.e]+ to 0\.3\)/.test(l)).length === 1 &&
    d2.plots.every((p) => /\(log\)/.test(p.title)), r2.stderr.trim());
}

// ---- meshes ---------------------------------------------------------------------
{
  // package://testpkg/... against the URDF's folders, a relative OBJ,
  // package://rospkg/... through ROS_PACKAGE_PATH, a COLLADA triangle (in cm,
  // under a translated node), and missing / unreadable files.
  const pkg = path.join(work, 'meshes', 'testpkg');
  fs.mkdirSync(path.join(pkg, 'urdf'), { recursive: true });
  fs.mkdirSync(path.join(pkg, 'meshes'));
  const ros = path.join(work, 'ros', 'rospkg', 'meshes');
  fs.mkdirSync(ros, { recursive: true });
  // A binary STL tetrahedron (4 triangles).
  const V = [[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.2]];
  const tris = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
  const stl = Buffer.alloc(84 + 50 * tris.length);
  stl.writeUInt32LE(tris.length, 80);
  tris.forEach((t, i) => t.forEach((v, k) => V[v].forEach((c, j) => stl.writeFloatLE(c, 84 + 50 * i + 12 + 12 * k + 4 * j))));
  fs.writeFileSync(path.join(pkg, 'meshes', 'upper.stl'), stl);
  fs.writeFileSync(path.join(ros, 'foot.stl'), stl);
  fs.writeFileSync(path.join(pkg, 'urdf', 'lower.obj'), 'v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nf 1 2 3 4\n');
  fs.writeFileSync(path.join(pkg, 'meshes', 'broken.stl'), 'solid nothing\nendsolid\n');
  // COLLADA as ROS robots ship it: centimetres (<unit meter="0.01">), Z_UP,
  // a node translated 5 cm up; the triangle spans 10 cm along x and y.
  fs.writeFileSync(path.join(pkg, 'meshes', 'shape.dae'), `<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 10 0 0 0 10 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n" name="n"><translate>0 0 5</translate><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
`);
  fs.writeFileSync(path.join(pkg, 'meshes', 'broken.dae'), '<COLLADA/>');
  let urdf = fs.readFileSync(path.join(repo, 'robots/models/paper_pendulum.urdf'), 'utf8');
  const mesh = (file, extra = '') => `<geometry><mesh filename="${file}"${extra}/></geometry>`;
  urdf = urdf.replace('<geometry><box size="0.08 0.08 0.4"/></geometry>', mesh('package://testpkg/meshes/upper.stl'));
  urdf = urdf.replace('<geometry><box size="0.03 0.03 0.1"/></geometry>', mesh('lower.obj', ' scale="0.5 0.5 1"'));
  urdf = urdf.replace(/(<link name="foot">[\s\S]*?)<visual>([\s\S]*?)<geometry><box size="0.1 0.05 0.02"\/><\/geometry>([\s\S]*?<\/visual>)/,
    (m, head, mid, tail) => `${head}<visual>${mid}${mesh('package://nowhere/foot.stl')}${tail}` +
      `<visual>${mesh('package://rospkg/meshes/foot.stl')}</visual>` +
      `<visual>${mesh('package://testpkg/meshes/broken.stl')}</visual>` +
      `<visual>${mesh('package://testpkg/meshes/shape.dae')}</visual>` +
      `<visual>${mesh('package://testpkg/meshes/broken.dae')}</visual>`);
  const urdfPath = path.join(pkg, 'urdf', 'pendulum_meshes.urdf');
  fs.writeFileSync(urdfPath, urdf);
  const yaml = fs.readFileSync(path.join(repo, 'scenarios/pendulum_moving_floor_1dof.yaml'), 'utf8')
    .replace(/urdf: \S+/, `urdf: ${urdfPath}`).replace(/^name: .*$/m, 'name: pendulum_meshes');
  const scen = path.join(work, 'pendulum_meshes.yaml');
  fs.writeFileSync(scen, yaml);
  const out = path.join(work, 'mesh_run');
  mustRun(fulcrum, ['run', scen, '--out', out, '--duration', '0.2', '--quiet']);
  const r = run(fulcrum, ['view', out], { env: { ...process.env, ROS_PACKAGE_PATH: path.join(work, 'ros') } });
  const warn = r.stderr.split('\n').filter((l) => l.startsWith('fulcrum: warning:'));
  T.check('meshes: exit 0 and one warning line for the meshes not drawn', r.status === 0 && warn.length === 1 &&
    /3 mesh visual\(s\) not drawn as meshes/.test(warn[0]) && /mesh 'package:\/\/nowhere\/foot\.stl' not found \(a box from its inertia\)/.test(warn[0]) &&
    /broken\.stl': /.test(warn[0]) && /broken\.dae': /.test(warn[0]) && !/shape\.dae/.test(warn[0]), r.stderr.trim());
  const d = pageData(path.join(out, 'view.html'));
  const link = (n) => d.links.find((l) => l.name === n);
  const kinds = (n) => link(n).shapes.map((s) => s.kind + (s.fallback ? '(fallback)' : '')).join(',');
  T.check('meshes: STL via the package folder, OBJ relative, STL via ROS_PACKAGE_PATH, DAE, boxes for the rest',
    d.meshes.length === 4 && kinds('upper') === 'mesh' && kinds('lower') === 'mesh' &&
    kinds('foot') === 'box(fallback),mesh,box(fallback),mesh,box(fallback)', `upper ${kinds('upper')}; lower ${kinds('lower')}; foot ${kinds('foot')}`);
  // The page's mesh encoding: Uint16 positions over the mesh's box (origin + k step), Uint16/Uint32 indices.
  const bytes = (b64) => { const b = Buffer.from(b64, 'base64'); return b.buffer.slice(b.byteOffset, b.byteOffset + b.length); };
  const decodeMesh = (m) => {
    const q = new Uint16Array(bytes(m.positions));
    const pos = Array.from(q, (k, i) => m.origin[i % 3] + k * m.step[i % 3]);
    const idx = Array.from(m.index_bits === 16 ? new Uint16Array(bytes(m.indices)) : new Uint32Array(bytes(m.indices)));
    return { pos, idx, verts: idx.map((i) => pos.slice(3 * i, 3 * i + 3)) };
  };
  const has = (verts, p) => verts.some((v) => Math.hypot(v[0] - p[0], v[1] - p[1], v[2] - p[2]) < 1e-5);
  const obj = decodeMesh(d.meshes[link('lower').shapes[0].mesh]);
  T.check('meshes: the OBJ quad as two triangles, scaled', obj.idx.length === 6 && has(obj.verts, [0.05, 0, 0]) && has(obj.verts, [0.05, 0.05, 0]) && has(obj.verts, [0, 0.05, 0]),
    `${obj.idx.length} indices, vertices ${JSON.stringify(obj.pos.map((x) => +x.toFixed(5)))}`);
  const dae = decodeMesh(d.meshes[link('foot').shapes[3].mesh]);
  T.check('meshes: the COLLADA triangle in metres, its node transform applied, z not turned to y', dae.idx.length === 3 &&
    has(dae.verts, [0, 0, 0.05]) && has(dae.verts, [0.1, 0, 0.05]) && has(dae.verts, [0, 0.1, 0.05]),
    `vertices ${JSON.stringify(dae.pos.map((x) => +x.toFixed(5)))}`);
  T.check('meshes: the page lists every mesh warning', d.warnings.filter((w) => /mesh '/.test(w)).length === 3);
  T.check('meshes: the page says how many triangles each mesh had and has', d.meshes.every((m) => m.triangles_read >= m.triangles && m.triangles > 0));
}

// ---- a scripted ground, and a URDF changed after the run ---------------------------
{
  const yaml = fs.readFileSync(path.join(repo, 'scenarios/pendulum_moving_floor_1dof.yaml'), 'utf8')
    .replace(/^ground:[\s\S]*?\n\n/m, 'ground:\n  kind: scripted\n  keys:\n    - {t: 0, position: [0, 0, 0], rpy_deg: [0, 0, 0]}\n    - {t: 1, position: [0.05, 0, 0.02], rpy_deg: [0, 5, 0]}\n\n')
    .replace(/^name: .*$/m, 'name: pendulum_scripted_ground')
    .replace(/urdf: \.\.\//, `urdf: ${repo}/`);
  const scen = path.join(work, 'scripted.yaml');
  fs.writeFileSync(scen, yaml);
  const dir = path.join(work, 'scripted');
  mustRun(fulcrum, ['run', scen, '--out', dir, '--duration', '1', '--quiet', '--view']);
  const d = pageData(path.join(dir, 'view.html'));
  const b = Buffer.from(d.ground.pose, 'base64');
  const pose = new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.length));
  const last = (d.frames - 1) * 7;
  T.check('a scripted ground: the page has its pose per frame, moving as scripted',
    d.ground.kind === 'scripted' && pose.length === 7 * d.frames && Math.abs(pose[0]) < 1e-6 && Math.abs(pose[last] - 0.05) < 1e-6 && Math.abs(pose[last + 2] - 0.02) < 1e-6,
    `x ${pose[0]} -> ${pose[last]}, z ${pose[2]} -> ${pose[last + 2]}`);
}
{
  // The mesh run's URDF edited after the run: its poses would not be the run's.
  const dir = path.join(work, 'mesh_run');
  const urdfPath = path.join(work, 'meshes', 'testpkg', 'urdf', 'pendulum_meshes.urdf');
  fs.appendFileSync(urdfPath, '<!-- edited -->\n');
  const again = path.join(dir, 'again.html');
  bad('a URDF changed since the run', ['view', dir, '--out', again], /run\.flog: model hash mismatch: the log was recorded with 0x[0-9a-f]{16}, .*pendulum_meshes\.urdf now gives 0x[0-9a-f]{16}/);
  T.check('a URDF changed since the run: no page written', !fs.existsSync(again) && !fs.existsSync(again + '.tmp'));
}

// ---- size: 10 s of the 26-DOF humanoid at 60 fps ---------------------------------
{
  const dir = path.join(work, 'kick10');
  mustRun(fulcrum, ['run', path.join(repo, 'scenarios/humanoid_kick.yaml'), '--out', dir, '--duration', '10', '--quiet', '--view']);
  const bytes = fs.statSync(path.join(dir, 'view.html')).size;
  const d = pageData(path.join(dir, 'view.html'));
  T.check('10 s of the humanoid at 60 fps: at most 5 MB', bytes <= 5e6 && d.frames === 601, `${bytes} bytes, ${d.frames} frames`);
  console.log(`measured kick10: ${bytes} bytes, ${d.frames} frames`);
}

// ---- every scenario ----------------------------------------------------------------
for (const file of fs.readdirSync(path.join(repo, 'scenarios')).filter((x) => x.endsWith('.yaml')).sort()) {
  const dir = path.join(work, 'scenarios', path.basename(file, '.yaml'));
  const r = run(fulcrum, ['run', path.join(repo, 'scenarios', file), '--out', dir, '--duration', '0.5', '--quiet', '--view']);
  const page = path.join(dir, 'view.html');
  const ok = r.status === 0 && fs.existsSync(page);
  const d = ok ? pageData(page) : null;
  T.check(`scenario ${file}: run --view writes a page`, ok && d.frames === 31 && d.links.length > 0 && d.plots.length > 0,
    ok ? `${fs.statSync(page).size} bytes, ${d.links.length} links, ${d.ground.kind} ground` : r.stderr.trim());
}

// ---- a short fall of each shared robot ---------------------------------------------
if (part === 'all') sharedRobots();
T.finish();

function sharedRobots() {
  if (!fs.existsSync(shared)) {
    T.skip('shared robots', `${shared} is absent`);
    return;
  }
  for (const { robot, scenario, why } of sharedRobotScenarios(shared, work)) {
    if (!scenario) { T.skip(`robot ${robot}`, why); continue; }
    const dir = path.join(work, 'robots', robot);
    const r = run(fulcrum, ['run', scenario, '--out', dir, '--quiet', '--view']);
    const page = path.join(dir, 'view.html');
    const ok = r.status === 0 && fs.existsSync(page);
    const d = ok ? pageData(page) : null;
    const shapes = ok ? d.links.reduce((n, l) => n + l.shapes.length, 0) : 0;
    T.check(`robot ${robot}: a 0.3 s fall and its page`, ok && d.frames === 19 && shapes > 0,
      ok ? `${fs.statSync(page).size} bytes, ${d.links.length} links, ${shapes} shapes` : r.stderr.trim().split('\n').slice(-1)[0]);
  }
}
