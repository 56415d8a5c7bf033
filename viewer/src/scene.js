// The 3D view: the robot's links from the URDF visuals, the ground as it moves,
// the soles' contact points, the force arrows, the ZMP, the CoG and its ground
// projection, and the support polygon. World axes are the engine's (z up).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const STATUS_COLORS = [0x8a8f98, 0x2ecc40, 0xff851b];  // lifted, touching, sliding
const MARKER_COLOR = 0xff00ff;  // the test marker (pure magenta: found in screenshots)

function poseAt(array, index, object) {
  const o = index * 7;
  object.position.set(array[o], array[o + 1], array[o + 2]);
  object.quaternion.set(array[o + 3], array[o + 4], array[o + 5], array[o + 6]);
}

function applyOrigin(object, origin) {
  object.position.set(origin[0], origin[1], origin[2]);
  object.quaternion.set(origin[3], origin[4], origin[5], origin[6]);
}

function shapeMesh(shape, meshes) {
  let geometry;
  if (shape.kind === 'box') {
    geometry = new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
  } else if (shape.kind === 'cylinder') {
    geometry = new THREE.CylinderGeometry(shape.size[0], shape.size[0], shape.size[1], 24);
    geometry.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
  } else if (shape.kind === 'sphere') {
    geometry = new THREE.SphereGeometry(shape.size[0], 24, 16);
  } else if (shape.kind === 'mesh') {
    const m = meshes[shape.mesh];
    geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(m.indices, 1));
    geometry.computeVertexNormals();
  } else {
    return null;
  }
  const fallback = Boolean(shape.fallback);
  const color = shape.color ? new THREE.Color(shape.color[0], shape.color[1], shape.color[2])
                            : new THREE.Color(fallback ? 0xc8a165 : 0xb8bec6);
  const opacity = shape.color ? shape.color[3] : 1;
  const material = new THREE.MeshStandardMaterial({
    color, roughness: 0.7, metalness: 0.05,
    transparent: opacity < 1, opacity, side: THREE.DoubleSide,
  });
  const mesh = new THREE.Mesh(geometry, material);
  applyOrigin(mesh, shape.origin);
  return mesh;
}

// Convex hull of 2D points (monotone chain), counter-clockwise.
function hull2d(points) {
  const p = points.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [], upper = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop();
    lower.push(q);
  }
  for (let i = p.length - 1; i >= 0; --i) {
    const q = p[i];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
    upper.push(q);
  }
  upper.pop();
  lower.pop();
  return lower.concat(upper);
}

export function createScene(container, data) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  container.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x2a2f36);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(2, -3, 5);
  scene.add(sun);

  // The robot's size from its link origins over the run (data.bounds).
  const b = data.bounds;
  const height = Math.max(0.3, b[5] - Math.min(0, b[2]));
  const reach = Math.max(height, 1.25 * Math.max(b[3] - b[0], b[4] - b[1]));
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 200);
  camera.up.set(0, 0, 1);

  // Ground: a plane with a grid in the ground frame (z = 0 of G).
  const ground = new THREE.Group();
  const size = Math.max(2, 6 * height, 3 * reach);
  const plane = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
    new THREE.MeshStandardMaterial({ color: 0x4b535e, roughness: 0.95, side: THREE.DoubleSide,
      transparent: true, opacity: 0.92, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
  ground.add(plane);
  const cell = height > 1 ? 0.25 : 0.1;  // grid spacing [m]
  const grid = new THREE.GridHelper(size, Math.round(size / cell), 0x8896a6, 0x66707c);
  grid.rotateX(Math.PI / 2);  // GridHelper lies in x-z
  grid.position.z = 0.0005;
  ground.add(grid);
  const axes = new THREE.AxesHelper(0.2);
  axes.position.z = 0.001;
  ground.add(axes);
  scene.add(ground);

  // Links.
  const links = data.links.map((link) => {
    const g = new THREE.Group();
    g.name = link.name;
    for (const s of link.shapes) {
      const m = shapeMesh(s, data.meshes);
      if (m) g.add(m);
    }
    scene.add(g);
    return g;
  });

  // Soles: outline and contact points, in the sole frame.
  const statusMaterials = STATUS_COLORS.map((c) => new THREE.MeshBasicMaterial({ color: c, depthTest: false }));
  const pointGeometry = new THREE.SphereGeometry(Math.max(0.004, 0.012 * height / 1.2), 12, 8);
  let pointCount = 0;
  const soles = data.soles.map((sole) => {
    const g = new THREE.Group();
    const L = sole.length / 2, W = sole.width / 2;
    const outline = new THREE.LineLoop(
      new THREE.BufferGeometry().setFromPoints([
        new THREE.Vector3(-L, -W, 0), new THREE.Vector3(L, -W, 0), new THREE.Vector3(L, W, 0), new THREE.Vector3(-L, W, 0)]),
      new THREE.LineBasicMaterial({ color: 0xffffff }));
    g.add(outline);
    const points = sole.points.map((p) => {
      const m = new THREE.Mesh(pointGeometry, statusMaterials[0]);
      m.position.set(p[0], p[1], p[2]);
      m.renderOrder = 2;
      g.add(m);
      return m;
    });
    const first = pointCount;
    pointCount += points.length;
    scene.add(g);
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xffdc00);
    // Drawn over the robot: the force acts under the foot, inside the leg's silhouette.
    arrow.line.material.depthTest = false;
    arrow.cone.material.depthTest = false;
    arrow.line.renderOrder = 4;
    arrow.cone.renderOrder = 4;
    scene.add(arrow);
    return { group: g, points, first, arrow, local: sole.points };
  });

  // Markers: ZMP (on the ground), CoG (3D) and its ground projection.
  const markerSize = Math.max(0.01, 0.02 * height / 1.2);
  const zmp = new THREE.Mesh(new THREE.CylinderGeometry(markerSize, markerSize, 0.004, 24).rotateX(Math.PI / 2),
    new THREE.MeshBasicMaterial({ color: 0xe0245e, depthTest: false }));
  zmp.renderOrder = 3;
  scene.add(zmp);
  const cog = new THREE.Mesh(new THREE.SphereGeometry(markerSize, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0x1f8fff, depthTest: false }));
  cog.renderOrder = 3;
  scene.add(cog);
  const cogShadow = new THREE.Mesh(new THREE.RingGeometry(markerSize * 0.8, markerSize * 1.4, 24),
    new THREE.MeshBasicMaterial({ color: 0x1f8fff, depthTest: false, side: THREE.DoubleSide }));
  cogShadow.renderOrder = 3;
  scene.add(cogShadow);
  const cogLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
    new THREE.LineDashedMaterial({ color: 0x1f8fff, dashSize: 0.02, gapSize: 0.015 }));
  scene.add(cogLine);

  // Support polygon: hull of the touching points, drawn on the ground.
  const maxHull = pointCount + 1;
  const supportGeometry = new THREE.BufferGeometry();
  supportGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * Math.max(maxHull, 2)), 3));
  const support = new THREE.LineLoop(supportGeometry, new THREE.LineBasicMaterial({ color: 0x7fdbff, depthTest: false }));
  support.renderOrder = 2;
  ground.add(support);

  // The test marker (fulcrumViewer.markLink): a magenta dot at a link's origin.
  const marker = new THREE.Mesh(new THREE.SphereGeometry(markerSize * 0.45, 16, 12),
    new THREE.MeshBasicMaterial({ color: MARKER_COLOR, depthTest: false }));
  marker.renderOrder = 10;
  marker.visible = false;

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  const com0 = new THREE.Vector3(data.com[0], data.com[1], data.com[2]);
  controls.target.copy(com0);
  // From the front right, a little above; far enough for the whole motion.
  camera.position.copy(com0).add(new THREE.Vector3(0.7, -2.1, 0.45).multiplyScalar(Math.min(reach, 4 * height)));
  controls.update();

  let follow = false;
  let lastCom = com0.clone();
  let dirty = true;
  controls.addEventListener('change', () => { dirty = true; });

  const tmp = new THREE.Vector3(), groundInv = new THREE.Matrix4();

  function setFrame(k) {
    const L = links.length;
    for (let i = 0; i < L; ++i) poseAt(data.link_pose, k * L + i, links[i]);
    poseAt(data.ground.pose, k, ground);
    ground.updateMatrixWorld(true);
    groundInv.copy(ground.matrixWorld).invert();
    const S = soles.length;
    const hullPoints = [];
    for (let s = 0; s < S; ++s) {
      const sole = soles[s];
      poseAt(data.sole_pose, k * S + s, sole.group);
      sole.group.updateMatrixWorld(true);
      for (let p = 0; p < sole.points.length; ++p) {
        const st = data.contact[k * pointCount + sole.first + p];
        sole.points[p].material = statusMaterials[st] || statusMaterials[0];
        if (st > 0) {
          tmp.set(sole.local[p][0], sole.local[p][1], sole.local[p][2]).applyMatrix4(sole.group.matrixWorld).applyMatrix4(groundInv);
          hullPoints.push([tmp.x, tmp.y]);
        }
      }
      const f = data.force, o = (k * S + s) * 6;
      const dir = new THREE.Vector3(f[o + 3], f[o + 4], f[o + 5]);
      const mag = dir.length();
      const weight = Math.max(1e-6, data.mass * 9.81);
      if (mag > 1.0) {
        sole.arrow.visible = true;
        sole.arrow.position.set(f[o], f[o + 1], f[o + 2]);
        sole.arrow.setDirection(dir.divideScalar(mag));
        const len = 0.6 * height * mag / weight;
        sole.arrow.setLength(len, Math.min(0.25 * len, 0.05 * height), Math.min(0.12 * len, 0.025 * height));
      } else {
        sole.arrow.visible = false;
      }
    }
    const hull = hull2d(hullPoints);
    const pos = supportGeometry.attributes.position;
    for (let i = 0; i < hull.length; ++i) pos.setXYZ(i, hull[i][0], hull[i][1], 0.002);
    pos.needsUpdate = true;
    supportGeometry.setDrawRange(0, hull.length);
    support.visible = hull.length >= 2;

    zmp.visible = data.zmp_valid[k] === 1;
    zmp.position.set(data.zmp[3 * k], data.zmp[3 * k + 1], data.zmp[3 * k + 2]);
    zmp.quaternion.copy(ground.quaternion);
    const c = new THREE.Vector3(data.com[3 * k], data.com[3 * k + 1], data.com[3 * k + 2]);
    cog.position.copy(c);
    // The CoG's vertical projection onto the ground plane.
    const n = new THREE.Vector3(0, 0, 1).applyQuaternion(ground.quaternion);
    const d = tmp.copy(c).sub(ground.position).dot(n);
    const shadow = c.clone().addScaledVector(new THREE.Vector3(0, 0, 1), -d / (Math.abs(n.z) > 1e-6 ? n.z : 1));
    cogShadow.position.copy(shadow).addScaledVector(n, 0.002);
    cogShadow.quaternion.copy(ground.quaternion);
    cogLine.geometry.setFromPoints([c, shadow]);
    cogLine.computeLineDistances();

    if (follow) {
      const delta = c.clone().sub(lastCom);
      camera.position.add(delta);
      controls.target.add(delta);
      controls.update();
    }
    lastCom.copy(c);
    dirty = true;
  }

  function resize() {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    dirty = true;
  }

  let renders = 0;
  function render(force) {
    if (!dirty && !force) return false;
    renderer.render(scene, camera);
    dirty = false;
    renders += 1;
    return true;
  }

  // A world point in page pixels (CSS px from the viewport's top left).
  function project(p) {
    camera.updateMatrixWorld();
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height, depth: v.z };
  }

  function markLink(name) {
    const i = data.links.findIndex((l) => l.name === name);
    if (i < 0) throw new Error('no link ' + name);
    links[i].add(marker);
    marker.position.set(0, 0, 0);
    marker.visible = true;
    dirty = true;
  }

  function linkPosition(name) {
    const i = data.links.findIndex((l) => l.name === name);
    if (i < 0) throw new Error('no link ' + name);
    const v = new THREE.Vector3();
    links[i].getWorldPosition(v);
    return [v.x, v.y, v.z];
  }

  return {
    setFrame, resize, render, project, markLink, linkPosition,
    setFollow(on) { follow = on; if (on) { lastCom.copy(cog.position); } },
    get renders() { return renders; },
    canvas: renderer.domElement,
  };
}
