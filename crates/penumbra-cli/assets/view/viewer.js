// penumbra view: the scene, its discontinuity mesh, and the backprojection
// under the cursor. Everything shown comes from the server's JSON API
// (README, "Viewer"); this file only draws it.

import * as THREE from 'three';
import { OrbitControls } from '/vendor/three/OrbitControls.js';

const $ = (id) => document.getElementById(id);

// Colours of the mesh SVGs: faces by class and backprojection type, edges by family.
const FACE_COLOURS = {
  umbra: 0x3b3b4f, light: 0xfff6d5,
  'simple-convex': 0xa9d4f5, 'simple-concave': 0xf5c28f, disconnected: 0xd3a8e8,
};
const EDGE_COLOURS = { EV: 0x1f60c4, EEE: 0xd62728, D0: 0x111111, other: 0x777777 };
const FAMILIES = ['EV', 'EEE', 'D0', 'other'];

// A perceptual colour scale (inferno, sampled at nine stops).
const INFERNO = [
  [0, 0, 4], [31, 12, 72], [85, 15, 109], [136, 34, 106], [186, 54, 85],
  [227, 89, 51], [249, 140, 10], [249, 201, 50], [252, 255, 164],
];
function inferno(t) {
  t = Math.min(1, Math.max(0, t)) * (INFERNO.length - 1);
  const i = Math.min(INFERNO.length - 2, Math.floor(t));
  const f = t - i;
  return INFERNO[i].map((c, k) => (c + f * (INFERNO[i + 1][k] - c)) / 255);
}

const state = {
  scene: null, mesh: null, generation: -1,
  colouring: 'irradiance', edges: { EV: true, EEE: true, D0: true, other: false },
  lineTool: false, linePoints: [], picked: null, line: null,
  meshLoadMs: null, ready: false,
};

// ---- three.js set-up -------------------------------------------------------

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
$('view').appendChild(renderer.domElement);
const world = new THREE.Scene();
world.background = new THREE.Color(0x1d1f24);
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.01, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);

const groups = {
  polygons: new THREE.Group(), faces: new THREE.Group(), light: new THREE.Group(),
  edges: new THREE.Group(), marks: new THREE.Group(), hover: new THREE.Group(),
};
Object.values(groups).forEach((g) => world.add(g));

let frame = null;
function render() {
  if (frame !== null) return;
  frame = requestAnimationFrame(() => { frame = null; renderer.render(world, camera); });
}

window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  render();
});

function clear(group) {
  for (const child of [...group.children]) {
    group.remove(child);
    child.traverse((o) => { o.geometry?.dispose(); o.material?.dispose?.(); });
  }
}

// ---- API -------------------------------------------------------------------

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  };
  const response = await fetch(path, init);
  const json = await response.json();
  if (!response.ok) throw new Error(json.error || `${path}: HTTP ${response.status}`);
  return json;
}

function toast(message) {
  $('toast').textContent = message;
  $('toast').classList.remove('hidden');
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => $('toast').classList.add('hidden'), 6000);
}

// ---- drawing the scene -----------------------------------------------------

const v3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);

// A polygon's triangles (it may be non-convex), by its own plane.
function polygonGeometry(vertices, normal) {
  const n = v3(normal).normalize();
  const u = new THREE.Vector3().crossVectors(Math.abs(n.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0), n).normalize();
  const w = new THREE.Vector3().crossVectors(n, u);
  const pts = vertices.map(v3);
  const flat = pts.map((p) => new THREE.Vector2(p.dot(u), p.dot(w)));
  const tris = THREE.ShapeUtils.triangulateShape(flat, []);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pts.flatMap((p) => [p.x, p.y, p.z]), 3));
  g.setIndex(tris.flat());
  return g;
}

// Polygons are drawn dark and flat-shaded under the mesh: what shows of them
// is a side no light reaches (or a polygon seen from behind).
function drawPolygons() {
  clear(groups.polygons);
  const key = new THREE.Vector3(0.3, 0.8, 0.5).normalize();
  for (const p of state.scene.polygons) {
    const shade = 0.12 + 0.14 * Math.abs(v3(p.normal).normalize().dot(key));
    const material = new THREE.MeshBasicMaterial({
      color: new THREE.Color(shade, shade, shade * 1.08), side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 2,
    });
    const mesh = new THREE.Mesh(polygonGeometry(p.vertices, p.normal), material);
    mesh.userData.polygon = p.id;
    groups.polygons.add(mesh);
  }
}

// The top of the irradiance colour scale: the value that 99.5% of the lit
// area stays below (a few hot spots near the light would darken the rest).
function scaleTop() {
  const tris = [];
  let total = 0;
  const a = new THREE.Vector3(), b = new THREE.Vector3(), c = new THREE.Vector3();
  for (const r of state.mesh.receivers) {
    const p = r.vertices, t = r.triangles;
    for (let k = 0; k < t.length; k += 3) {
      a.fromArray(p, 3 * t[k]);
      b.fromArray(p, 3 * t[k + 1]).sub(a);
      c.fromArray(p, 3 * t[k + 2]).sub(a);
      const area = 0.5 * b.cross(c).length();
      const e = (r.irradiance[t[k]] + r.irradiance[t[k + 1]] + r.irradiance[t[k + 2]]) / 3;
      if (e > 0) { tris.push([e, area]); total += area; }
    }
  }
  tris.sort((x, y) => x[0] - y[0]);
  let seen = 0;
  for (const [e, area] of tris) {
    seen += area;
    if (seen >= 0.995 * total) return e;
  }
  return state.mesh.irradiance_max || 1;
}

// Irradiance to a colour: square-root scale, so that the dim end of a
// penumbra keeps its detail.
const irradianceColour = (e) => inferno(Math.sqrt(Math.max(0, e) / state.top));
// The scale's sRGB colours as the linear values three.js shades with, from
// a table of 1024 steps (one Color per vertex is slow on Big Scene).
const LINEAR = Array.from({ length: 1024 }, (_, k) => {
  const [r, g, b] = inferno(k / 1023);
  return new THREE.Color().setRGB(r, g, b, THREE.SRGBColorSpace).toArray();
});
const linearColour = (e) => LINEAR[Math.round(1023 * Math.min(1, Math.sqrt(Math.max(0, e) / state.top)))];

function drawLight() {
  clear(groups.light);
  const l = state.scene.light;
  const m = new THREE.Mesh(polygonGeometry(l.vertices, l.normal),
    new THREE.MeshBasicMaterial({ color: 0xfff3b0, side: THREE.DoubleSide }));
  m.userData.light = true;
  groups.light.add(m);
  const outline = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(l.vertices.map(v3)),
    new THREE.LineBasicMaterial({ color: 0xffc400 }));
  groups.light.add(outline);
}

function faceColour(face) {
  const key = face.class === 'penumbra' ? face.backprojection_type : face.class;
  return new THREE.Color(FACE_COLOURS[key] ?? FACE_COLOURS.disconnected);
}

// Vertex colours of one receiver's triangles for the current colouring.
function colours(r) {
  const n = r.irradiance.length;
  const out = new Float32Array(3 * n);
  for (let k = 0; k < n; k++) {
    let c;
    if (state.colouring === 'irradiance') c = linearColour(r.irradiance[k]);
    else if (state.colouring === 'interpolant') c = linearColour(r.interpolant[k]);
    else if (state.colouring === 'class') c = faceColour(r.faces[r.vertexFace[k]]).toArray();
    else c = [0.78, 0.78, 0.76];
    out.set(c, 3 * k);
  }
  return out;
}

// Typed arrays for the drawing, and the face of every vertex (vertices are
// not shared between faces).
function prepare(r) {
  r.vertices = new Float32Array(r.vertices);
  r.irradiance = new Float32Array(r.irradiance);
  r.interpolant = new Float32Array(r.interpolant);
  r.triangles = new Uint32Array(r.triangles);
  r.vertexFace = new Uint32Array(r.irradiance.length);
  r.triangle_face.forEach((f, t) => {
    for (let k = 0; k < 3; k++) r.vertexFace[r.triangles[3 * t + k]] = f;
  });
}

function drawFaces() {
  clear(groups.faces);
  state.mesh.receivers.forEach((r, index) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(r.vertices, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(colours(r), 3));
    g.setIndex(new THREE.BufferAttribute(r.triangles, 1));
    const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.FrontSide }));
    mesh.userData.receiver = index;
    groups.faces.add(mesh);
  });
}

function recolour() {
  groups.faces.children.forEach((mesh) => {
    const r = state.mesh.receivers[mesh.userData.receiver];
    const attribute = mesh.geometry.getAttribute('color');
    attribute.array.set(colours(r));
    attribute.needsUpdate = true;
  });
  drawLegend();
  render();
}

function drawEdges() {
  clear(groups.edges);
  for (const family of FAMILIES) {
    const flat = state.mesh.receivers.flatMap((r) => r.edges[family]);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: EDGE_COLOURS[family] }));
    lines.userData.family = family;
    lines.visible = state.edges[family];
    groups.edges.add(lines);
  }
}

function drawLegend() {
  const bar = $('legend-bar');
  const ctx = bar.getContext('2d');
  if (state.colouring === 'irradiance' || state.colouring === 'interpolant') {
    for (let x = 0; x < bar.width; x++) {
      const t = x / (bar.width - 1);
      const [r, g, b] = irradianceColour(t * t * state.top).map((c) => Math.round(255 * c));
      ctx.fillStyle = `rgb(${r},${g},${b})`;
      ctx.fillRect(x, 0, 1, bar.height);
    }
    $('legend-lo').textContent = '0';
    $('legend-hi').textContent = `≥ ${state.top.toPrecision(3)}`;
    $('legend-title').textContent = `${state.colouring === 'interpolant' ? 'interpolant' : 'irradiance'}, √ scale`;
  } else if (state.colouring === 'class') {
    const keys = ['umbra', 'simple-convex', 'simple-concave', 'disconnected', 'light'];
    keys.forEach((k, i) => {
      ctx.fillStyle = '#' + new THREE.Color(FACE_COLOURS[k]).getHexString();
      ctx.fillRect((i * bar.width) / keys.length, 0, bar.width / keys.length, bar.height);
    });
    $('legend-lo').textContent = 'umbra';
    $('legend-title').textContent = 'convex · concave · disconn.';
    $('legend-hi').textContent = 'light';
  } else {
    ctx.fillStyle = '#c7c7c2';
    ctx.fillRect(0, 0, bar.width, bar.height);
    $('legend-lo').textContent = $('legend-hi').textContent = '';
    $('legend-title').textContent = 'plain';
  }
}

function setView(view) {
  if (view) {
    camera.position.copy(v3(view.eye));
    camera.up.copy(v3(view.up));
    camera.fov = view.fov_y_deg;
    controls.target.copy(v3(view.target));
  } else {
    const box = new THREE.Box3().setFromObject(groups.polygons);
    const centre = box.getCenter(new THREE.Vector3());
    camera.position.copy(centre).add(new THREE.Vector3(0.6, 0.5, 1).multiplyScalar(box.getSize(new THREE.Vector3()).length()));
    controls.target.copy(centre);
  }
  fitDepthRange();
  controls.update();
  render();
}

function fitDepthRange() {
  const d = state.scene.diameter;
  camera.near = d * 1e-3;
  camera.far = d * 20;
  camera.updateProjectionMatrix();
}

async function load() {
  const start = performance.now();
  let scene, mesh;
  // The scene and its mesh of one generation (a re-mesh may land between).
  for (let attempt = 0; ; attempt++) {
    [scene, mesh] = await Promise.all([api('/api/scene'), api('/api/mesh')]);
    if (scene.generation === mesh.generation || attempt >= 5) break;
  }
  const firstLoad = state.scene === null;
  state.scene = scene;
  mesh.receivers.forEach(prepare);
  state.mesh = mesh;
  state.generation = mesh.generation;
  state.top = scaleTop();
  $('scene-name').textContent = scene.name;
  drawPolygons();
  drawLight();
  drawFaces();
  drawEdges();
  drawLegend();
  clearPick();
  clear(groups.hover);
  hovered = null;
  state.linePoints = [];
  if (firstLoad) {
    setView(scene.views[0]);
    fillLightPositions();
  } else {
    fitDepthRange();
  }
  renderer.render(world, camera);
  state.meshLoadMs = performance.now() - start;
  const faces = mesh.receivers.reduce((n, r) => n + r.faces.length, 0);
  state.summary = `${faces} faces on ${mesh.receivers.length} receivers` +
    (mesh.failures.length ? `; meshing failed on ${mesh.failures.length}` : '');
  $('status').textContent = state.summary;
  state.ready = true;
  document.body.dataset.generation = String(mesh.generation);
}

// ---- picking ---------------------------------------------------------------

const raycaster = new THREE.Raycaster();
function pick(event, objects) {
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
    -((event.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  return raycaster.intersectObjects(objects, false)[0] ?? null;
}

// The receiver polygon and mesh face under a pick.
function surfaceOf(hit) {
  const r = hit.object.userData.receiver;
  if (r !== undefined) {
    const receiver = state.mesh.receivers[r];
    return { receiver: receiver.polygon, mesh: r, face: receiver.triangle_face[hit.faceIndex] };
  }
  return { receiver: hit.object.userData.polygon, mesh: null, face: null };
}

function clearPick() {
  clear(groups.marks);
  state.picked = null;
  $('point-panel').classList.add('hidden');
  $('line-panel').classList.add('hidden');
  $('side').classList.add('hidden');
  render();
}

function marker(p, colour, size) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(size, 12, 8), new THREE.MeshBasicMaterial({ color: colour, depthTest: false }));
  m.position.copy(v3(p));
  m.renderOrder = 10;
  return m;
}

// A thick segment (WebGL lines are one pixel wide).
function rod(a, b, colour, radius) {
  const [p, q] = [v3(a), v3(b)];
  const length = p.distanceTo(q);
  const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, length, 8),
    new THREE.MeshBasicMaterial({ color: colour, depthTest: false, transparent: true, opacity: 0.9 }));
  m.position.copy(p).add(q).multiplyScalar(0.5);
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), q.clone().sub(p).normalize());
  m.renderOrder = 9;
  return m;
}

function faceOutline(meshIndex, face, colour) {
  const flat = state.mesh.receivers[meshIndex].faces[face].outline;
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
  const loop = new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color: colour, depthTest: false }));
  loop.renderOrder = 8;
  return loop;
}

function outlineFace(meshIndex, face) {
  if (meshIndex === null || face === null) return;
  groups.marks.add(faceOutline(meshIndex, face, 0xff2bd6));
}

// The mesh face under the cursor, outlined (white) as the pointer moves.
let hovered = null;
let hoverFrame = null;
function hover(event) {
  if (hoverFrame !== null || event.buttons !== 0 || !state.ready) return;
  hoverFrame = requestAnimationFrame(() => {
    hoverFrame = null;
    const hit = pick(event, groups.faces.children);
    const s = hit ? surfaceOf(hit) : null;
    const key = s ? `${s.mesh}/${s.face}` : null;
    if (key === hovered) return;
    hovered = key;
    clear(groups.hover);
    if (s) groups.hover.add(faceOutline(s.mesh, s.face, 0xffffff));
    render();
  });
}

// Whether the mesh an answer was asked of is still the one drawn.
const stale = (generation) => generation !== state.generation;

async function queryPoint(point, surface) {
  const generation = state.generation;
  const answer = await api('/api/point', { point, receiver: surface.receiver });
  if (stale(generation)) return null;
  clear(groups.marks);
  state.picked = answer;
  const size = state.scene.diameter * 0.004;
  groups.marks.add(marker(answer.point, 0x00e5ff, size));
  outlineFace(surface.mesh, surface.face);
  for (const g of answer.generators) {
    if (g.kind === 'vertex') groups.marks.add(marker(g.points[0], 0x39ff14, size * 0.8));
    else if (g.kind === 'edge') groups.marks.add(rod(g.points[0], g.points[1], 0x39ff14, size * 0.35));
    else {
      const loop = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(g.points.map(v3)),
        new THREE.LineBasicMaterial({ color: 0xffe14d, depthTest: false }));
      loop.renderOrder = 8;
      groups.marks.add(loop);
    }
  }
  showPoint(answer);
  render();
  return answer;
}

const escape = (text) => String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const fmt = (x) => (Math.abs(x) >= 1e-3 || x === 0 ? x.toFixed(6) : x.toExponential(4));
const fmt3 = (v) => `(${v.map(fmt).join(', ')})`;

function showPoint(a) {
  const rows = [
    ['point', fmt3(a.point)], ['receiver', a.receiver_name ?? '—'],
    ['irradiance', `${a.irradiance.toPrecision(10)} W/m²`], ['form factor', a.form_factor.toPrecision(7)],
    ['gradient', fmt3(a.gradient)], ['face class', a.class ?? '—'],
    ['mesh face', a.face ?? '—'],
  ];
  $('point-table').innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${escape(v)}</td></tr>`).join('');
  $('bp-type').textContent = a.backprojection_type ? `(${a.backprojection_type})` : '';
  drawBackprojection(a);
  $('generators').innerHTML = a.generators.map((g) => escape(`${g.kind} ${g.id}: ${g.labels.join(' ')}`)).join('<br>');
  $('point-panel').classList.remove('hidden');
  $('side').classList.remove('hidden');
}

// The light seen from the point: the light polygon, the visible loops filled,
// every loop vertex labelled (S, SE, V, EE, X, ...).
function drawBackprojection(a) {
  const canvas = $('bp-canvas');
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const light = state.scene.light;
  const n = v3(light.normal).normalize();
  const pts = light.vertices.map(v3);
  const u = pts[1].clone().sub(pts[0]).normalize();
  const w = new THREE.Vector3().crossVectors(n, u);
  const flat = (p) => [v3(p).dot(u), v3(p).dot(w)];
  const lv = light.vertices.map(flat);
  const xs = lv.map((p) => p[0]), ys = lv.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const pad = 28;
  const s = Math.min((canvas.width - 2 * pad) / (x1 - x0 || 1), (canvas.height - 2 * pad) / (y1 - y0 || 1));
  const ox = (canvas.width - s * (x1 - x0)) / 2, oy = (canvas.height - s * (y1 - y0)) / 2;
  const to = ([x, y]) => [ox + s * (x - x0), canvas.height - (oy + s * (y - y0))];
  const path = (points) => { ctx.beginPath(); points.map(to).forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y))); ctx.closePath(); };
  path(lv);
  ctx.fillStyle = '#55575e';
  ctx.fill();
  ctx.strokeStyle = '#222';
  ctx.lineWidth = 1.5;
  ctx.stroke();
  ctx.fillStyle = '#ffd84a';
  ctx.strokeStyle = '#a06a00';
  for (const loop of a.backprojection) {
    path(loop.positions.map(flat));
    ctx.fill('evenodd');
    ctx.stroke();
  }
  ctx.font = '10px ui-monospace, monospace';
  ctx.fillStyle = '#0a2a6b';
  for (const loop of a.backprojection) {
    loop.positions.forEach((p, k) => {
      const [x, y] = to(flat(p));
      ctx.beginPath();
      ctx.arc(x, y, 2.5, 0, 2 * Math.PI);
      ctx.fill();
      // Labels on the right half are written to the left of their vertex.
      const right = x > canvas.width / 2;
      ctx.textAlign = right ? 'right' : 'left';
      ctx.fillText(loop.labels[k], right ? x - 4 : x + 4, y > canvas.height / 2 ? y + 12 : y - 4);
    });
  }
  ctx.textAlign = 'left';
  if (!a.backprojection.length) {
    ctx.fillStyle = '#fff';
    ctx.font = '13px system-ui';
    ctx.fillText(a.class === 'umbra' ? 'umbra: the light is hidden' : 'no light seen', 10, 20);
  }
}

// ---- the line tool ---------------------------------------------------------

async function lineProfile(from, to, receiver) {
  const generation = state.generation;
  const answer = await api('/api/line', { from, to, samples: 400, receiver });
  if (stale(generation)) return null;
  clear(groups.marks);
  const size = state.scene.diameter * 0.003;
  groups.marks.add(marker(answer.from, 0x00e5ff, size), marker(answer.to, 0x00e5ff, size));
  groups.marks.add(rod(answer.from, answer.to, 0x00e5ff, size * 0.3));
  state.line = answer;
  drawLine(answer);
  $('point-panel').classList.add('hidden');
  $('line-panel').classList.remove('hidden');
  $('side').classList.remove('hidden');
  render();
  return answer;
}

// I, I', I'', I''' stacked, with the mesh edges crossed as dashed lines.
function drawLine(a) {
  const canvas = $('line-canvas');
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const series = [['I', a.irradiance], ["I'", a.d1], ["I''", a.d2], ["I'''", a.d3]];
  const h = canvas.height / series.length;
  const left = 36, right = canvas.width - 6;
  const X = (s) => left + ((right - left) * s) / (a.length || 1);
  series.forEach(([name, ys], k) => {
    const top = k * h + 6, bottom = (k + 1) * h - 12;
    const sorted = [...ys].sort((p, q) => p - q);
    // Clip the derivatives' spikes at the discontinuities to the 1st-99th percentile.
    let lo = sorted[Math.floor(0.01 * (sorted.length - 1))], hi = sorted[Math.ceil(0.99 * (sorted.length - 1))];
    if (k === 0) { lo = Math.min(0, sorted[0]); hi = sorted[sorted.length - 1]; }
    if (hi === lo) { hi += 1; lo -= 1; }
    const Y = (y) => bottom - ((bottom - top) * (Math.min(hi, Math.max(lo, y)) - lo)) / (hi - lo);
    ctx.strokeStyle = '#c9c9c9';
    ctx.strokeRect(left, top, right - left, bottom - top);
    ctx.setLineDash([3, 3]);
    ctx.strokeStyle = '#888';
    for (const c of a.crossings) { ctx.beginPath(); ctx.moveTo(X(c), top); ctx.lineTo(X(c), bottom); ctx.stroke(); }
    ctx.setLineDash([]);
    ctx.strokeStyle = ['#1f60c4', '#d62728', '#2ca02c', '#9467bd'][k];
    ctx.beginPath();
    ys.forEach((y, i) => (i ? ctx.lineTo(X(a.s[i]), Y(y)) : ctx.moveTo(X(a.s[i]), Y(y))));
    ctx.stroke();
    ctx.fillStyle = '#333';
    ctx.font = '11px system-ui';
    ctx.fillText(name, 4, (top + bottom) / 2);
  });
  ctx.fillText(`0 … ${a.length.toFixed(3)} m, ${a.crossings.length} mesh crossings`, left, canvas.height - 1);
}

// ---- moving the light ------------------------------------------------------

function fillLightPositions() {
  const select = $('light-position');
  select.innerHTML = '';
  const n = state.scene.light_positions;
  if (!n) {
    select.classList.add('hidden');
    return;
  }
  for (let k = 0; k < n; k++) select.add(new Option(`position ${k}`, String(k)));
  select.value = String(state.scene.light_position ?? 0);
}

// Ask for a new light, then follow the re-mesh until it is served.
async function relight(body) {
  try {
    await api('/api/light', body);
    const start = performance.now();
    for (;;) {
      await new Promise((r) => setTimeout(r, 250));
      const s = await api('/api/status');
      if (s.error) throw new Error(s.error);
      $('status').textContent = s.meshing ? `meshing: ${s.done} / ${s.total} receivers` : 'loading the new mesh';
      if (!s.meshing && s.generation === s.target_generation) break;
      if (performance.now() - start > 3600e3) throw new Error('the re-mesh takes over an hour; reload the page later');
    }
    await load();
  } catch (e) {
    toast(e.message);
    $('status').textContent = state.summary;
    $('light-position').value = state.scene.light_position ?? '';
  }
}

let drag = null;
function startDrag(event) {
  if (!$('drag-light').checked || event.button !== 0) return false;
  const hit = pick(event, groups.light.children.filter((o) => o.userData.light));
  if (!hit) return false;
  const l = state.scene.light;
  drag = { plane: new THREE.Plane().setFromNormalAndCoplanarPoint(v3(l.normal), v3(l.centroid)), from: hit.point.clone(), offset: new THREE.Vector3() };
  controls.enabled = false;
  return true;
}
function moveDrag(event) {
  if (!drag) return;
  const rect = renderer.domElement.getBoundingClientRect();
  raycaster.setFromCamera(new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1), camera);
  const p = new THREE.Vector3();
  if (raycaster.ray.intersectPlane(drag.plane, p)) {
    drag.offset.copy(p).sub(drag.from);
    groups.light.position.copy(drag.offset);
    render();
  }
}
function endDrag(cancelled) {
  if (!drag) return;
  const o = drag.offset;
  drag = null;
  controls.enabled = true;
  groups.light.position.set(0, 0, 0);
  render();
  // A click on the light, or a cancelled drag, moves nothing.
  if (cancelled || o.length() <= 1e-9 * state.scene.diameter) return;
  const vertices = state.scene.light.vertices.map((v) => [v[0] + o.x, v[1] + o.y, v[2] + o.z]);
  $('light-position').value = '';
  relight({ vertices });
}

// ---- events ----------------------------------------------------------------

let down = null;
renderer.domElement.addEventListener('pointerdown', (e) => {
  down = { x: e.clientX, y: e.clientY, dragging: startDrag(e) };
});
renderer.domElement.addEventListener('pointermove', (e) => { moveDrag(e); hover(e); });
renderer.domElement.addEventListener('pointercancel', () => { endDrag(true); down = null; });
renderer.domElement.addEventListener('pointerup', async (e) => {
  if (down?.dragging) { endDrag(false); down = null; return; }
  const moved = down && Math.hypot(e.clientX - down.x, e.clientY - down.y) > 4;
  down = null;
  if (moved || !state.ready) return;
  const hit = pick(e, [...groups.faces.children, ...groups.polygons.children]);
  if (!hit) return;
  const point = hit.point.toArray();
  const surface = surfaceOf(hit);
  const lining = state.lineTool;
  try {
    if (state.lineTool) {
      state.linePoints.push({ point, surface });
      groups.marks.add(marker(point, 0x00e5ff, state.scene.diameter * 0.003));
      render();
      if (state.linePoints.length === 2) {
        const [a, b] = state.linePoints;
        if (a.surface.receiver !== b.surface.receiver) throw new Error('pick both ends of the line on one receiver');
        setLineTool(false);
        await lineProfile(a.point, b.point, a.surface.receiver);
      }
    } else {
      await queryPoint(point, surface);
    }
  } catch (err) {
    toast(err.message);
    if (lining) {
      setLineTool(false);
      clear(groups.marks);
      render();
    }
  }
});

function setLineTool(on) {
  state.lineTool = on;
  state.linePoints = [];
  $('line-tool').classList.toggle('active', on);
  $('status').textContent = on ? 'line profile: click two points on one receiver' : state.summary;
}

$('colouring').addEventListener('change', (e) => { state.colouring = e.target.value; recolour(); });
for (const family of FAMILIES) {
  $(`edges-${family}`).addEventListener('change', (e) => {
    state.edges[family] = e.target.checked;
    groups.edges.children.forEach((l) => { if (l.userData.family === family) l.visible = e.target.checked; });
    render();
  });
}
$('line-tool').addEventListener('click', () => setLineTool(!state.lineTool));
$('reset-view').addEventListener('click', () => setView(state.scene.views[0]));
$('close-side').addEventListener('click', clearPick);
$('light-position').addEventListener('change', (e) => { if (e.target.value !== '') relight({ position: Number(e.target.value) }); });

// For tests and scripts: the state, and where a world point is on screen.
window.__viewer = {
  state,
  screenOf(p) {
    const v = v3(p).project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    return [rect.left + ((v.x + 1) / 2) * rect.width, rect.top + ((1 - v.y) / 2) * rect.height];
  },
  // The receiver polygon drawn at viewport pixel (x, y), if any.
  surfaceAt(x, y) {
    const hit = pick({ clientX: x, clientY: y }, [...groups.faces.children, ...groups.polygons.children]);
    return hit ? { point: hit.point.toArray(), ...surfaceOf(hit) } : null;
  },
  queryPoint, lineProfile, relight,
};

load().catch((e) => { window.__viewerErrors.push(String(e)); toast(e.message); });
