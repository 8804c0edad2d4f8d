// The browser view of a trigrasp result. `trigrasp view` writes one HTML page that holds this
// script (bundled with three.js by esbuild: src/viewer/CMakeLists.txt) and the data of one result
// in <script type="application/json" id="trigrasp-data">: the mesh (base64 float32 vertices and
// uint32 faces), the contacts, the friction coefficient, the paths, the panel's facts and the
// initial camera. Nothing is fetched: the page works offline, from a file:// URL.
//
// The page reports how it went in <body data-status="...">: "rendered" after the first frame,
// "error: ..." when something threw or logged an error; and in data-requests, how many resources
// it fetched (the Resource Timing entries: 0, it fetches none). A test reads both with
// --dump-dom.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const errors = [];
function fail(message) {
  errors.push(String(message));
  document.body.dataset.status = 'error: ' + errors.join('; ');
}
window.addEventListener('error', (e) => fail(e.message));
const consoleError = console.error.bind(console);
console.error = (...args) => {
  fail(args.join(' '));
  consoleError(...args);
};

// The colours, shared with the test: the mesh, the contact markers, Fig. 6's path colours, and
// the pale ones of what the mesh hides (a contact or a path on the far side).
export const COLOURS = {
  mesh: 0xc8b48c,
  background: 0xffffff,
  marker: 0x0000ff,   // a contact: the end of its path, Fig. 6's blue
  start: 0x00ffff,    // the start of a path, Fig. 6's cyan
  path: 0xff0000,     // a path, Fig. 6's red
  hiddenMarker: 0x9999ff,
  hiddenStart: 0x99ffff,
  hiddenPath: 0xff9999,
  normal: 0x202020,
  cone: 0xff9900,
  finger: 0x7a7a7a,
  positive: 0x00b050,  // a labels file's positive grasp: its gripper or its contacts
  negative: 0xe02020,  // and a negative one
  hiddenPositive: 0x99dfb9,
  hiddenNegative: 0xf3a6a6,
};

function decode(base64, Type) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Type(bytes.buffer);
}

function vec(a) {
  return new THREE.Vector3(a[0], a[1], a[2]);
}

// A friction cone of half angle atan(mu), its apex at the contact, opening outward along n.
function frictionCone(p, n, mu, length) {
  const radius = mu * length;
  const geometry = new THREE.ConeGeometry(radius, length, 32, 1, true);
  geometry.translate(0, -length / 2, 0);  // apex at the origin, base along -y
  geometry.rotateX(Math.PI);              // base along +y
  const material = new THREE.MeshBasicMaterial({
    color: COLOURS.cone, transparent: true, opacity: 0.3, side: THREE.DoubleSide,
    depthWrite: false,
  });
  const cone = new THREE.Mesh(geometry, material);
  cone.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), n.clone().normalize());
  cone.position.copy(p);
  return cone;
}

// The draw order: the mesh first, then what it hides (pale, tested against the mesh's depth alone,
// writing none: the later drawn over the earlier, a contact over its path's start over its path),
// then everything else, the nearer over the farther.
const kMeshOrder = -4, kHiddenPathOrder = -3, kHiddenStartOrder = -2, kHiddenContactOrder = -1;

// A sphere's depth as if it were `lift` nearer the camera: a marker centred on the surface is then
// wholly in front of the face it sits on (not half sunk into it), and hidden only by a part of the
// mesh in front of that face.
function lifted(material, lift) {
  material.onBeforeCompile = (shader) => {
    shader.uniforms.lift = { value: lift };
    shader.vertexShader = 'uniform float lift;\n' + shader.vertexShader.replace(
      '#include <project_vertex>',
      '#include <project_vertex>\n' +
      '{ vec4 nearer = projectionMatrix * (mvPosition +\n' +
      '      vec4(0.0, 0.0, min(lift, -0.5 * mvPosition.z), 0.0));\n' +
      '  gl_Position.z = nearer.z / nearer.w * gl_Position.w; }');
  };
  material.customProgramCacheKey = () => 'lifted';
  return material;
}

// A contact's (or a path start's) marker: in `colour` where the camera sees it, in `hidden` where
// the mesh is in front of it, so that a contact on the far side shows, pale, through the object.
function marker(p, radius, colour, hidden, hiddenOrder) {
  const sphere = new THREE.SphereGeometry(radius, 16, 12);
  const front = new THREE.Mesh(sphere, lifted(new THREE.MeshBasicMaterial({ color: colour }),
                                              radius));
  const behind = new THREE.Mesh(sphere, lifted(new THREE.MeshBasicMaterial({
    color: hidden, depthFunc: THREE.GreaterDepth, depthWrite: false,
  }), radius));
  behind.renderOrder = hiddenOrder;
  const group = new THREE.Object3D();
  group.add(front, behind);
  group.position.copy(p);
  return group;
}

// A polyline in `colour`, and pale where the mesh hides it.
function line(points, colour, hidden) {
  const geometry = new THREE.BufferGeometry().setFromPoints(points);
  const front = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: colour }));
  const behind = new THREE.Line(geometry, new THREE.LineBasicMaterial({
    color: hidden, depthFunc: THREE.GreaterDepth, depthWrite: false,
  }));
  behind.renderOrder = kHiddenPathOrder;
  const group = new THREE.Object3D();
  group.add(front, behind);
  return group;
}

// A box of the gripper (its size along its axes, its pose row-major) in `colour`, translucent.
function box(b, colour, opacity) {
  const m = new THREE.Mesh(new THREE.BoxGeometry(b.size[0], b.size[1], b.size[2]),
                           new THREE.MeshLambertMaterial({
                             color: colour, transparent: true, opacity, depthWrite: false,
                           }));
  m.applyMatrix4(new THREE.Matrix4().fromArray(b.matrix).transpose());  // row-major in the data
  return m;
}

// A labels file's grasp: a jaw's gripper (fingers and palm), or n fingers' contacts joined by
// lines; green for a positive, red for a negative, a contact the mesh hides pale.
function labelledGrasp(g, markerRadius) {
  const colour = g.positive ? COLOURS.positive : COLOURS.negative;
  const hidden = g.positive ? COLOURS.hiddenPositive : COLOURS.hiddenNegative;
  const group = new THREE.Group();
  if (g.gripper) {
    for (const b of g.gripper.fingers) group.add(box(b, colour, 0.5));
    if (g.gripper.palm) group.add(box(g.gripper.palm, colour, 0.35));
    return group;
  }
  const points = g.contacts.map((c) => vec(c.p));
  for (const p of points) {
    group.add(marker(p, markerRadius, colour, hidden, kHiddenContactOrder));
  }
  if (points.length > 1) {
    group.add(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(points),
                                 new THREE.LineBasicMaterial({ color: colour })));
  }
  return group;
}

// The panel's numbers as a reader takes them in; the page's data keeps them exact. q and its
// kind to 4 significant digits, a time in ms (in s from 10 s on), a length in mesh units (its
// metres or millimetres are not known here), a count with thousands separators, an identifier
// (a seed, an index) as it is.
const kQualities = /^(q|\w+_q|q_\w+|threshold)$/;
const kLengths = new Set(['width', 'min_width', 'max_width', 'finger_thickness', 'finger_width',
                          'finger_depth', 'max_span']);
const kIdentifiers = /^(seed|\w+_seed|\w+_index)$/;

// "1234567.25" as "1,234,567.25".
function grouped(digits) {
  const [whole, fraction] = digits.split('.');
  const separated = whole.replace(/\B(?=(\d{3})+(?!\d))/g, ',');
  return fraction === undefined ? separated : separated + '.' + fraction;
}

// 4 significant digits without trailing zeros, as printf's "%.4g" in its fixed range: 0.1265,
// 0.05, 12.5; "1.235e+5" from 10^4 on (toPrecision's exponent form).
function significant(x) {
  if (!Number.isFinite(x) || x === 0) return String(x);
  const digits = x.toPrecision(4).replace(/(\.\d*?)0+(?=e|$)/, '$1').replace(/\.(?=e|$)/, '');
  return digits.includes('e') ? digits : grouped(digits);
}

function duration(seconds) {
  return seconds < 10 ? grouped((1000 * seconds).toFixed(1)) + ' ms'
                      : grouped(seconds.toFixed(1)) + ' s';
}

function reading(key, value) {
  if (value === null) return 'none';
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  if (Array.isArray(value)) return '[' + value.map((v) => reading(key, v)).join(', ') + ']';
  if (typeof value !== 'number') return typeof value === 'object' ? JSON.stringify(value)
                                                                   : String(value);
  if (kIdentifiers.test(key)) return String(value);
  if (key === 'seconds' || key.endsWith('_seconds')) return duration(value);
  if (kLengths.has(key)) return significant(value) + ' mesh units';
  if (kQualities.test(key) || !Number.isInteger(value)) return significant(value);
  return grouped(String(value));
}

function text(value) {
  const span = document.createElement('span');
  span.textContent = value;
  return span.innerHTML;
}

// The rows of an object's entries, a nested object's as "outer.inner".
function rows(object, prefix = '') {
  return Object.entries(object).map(([k, v]) =>
    v !== null && typeof v === 'object' && !Array.isArray(v)
        ? rows(v, prefix + k + '.')
        : '<tr><td>' + text(prefix + k) + '</td><td>' + text(reading(k, v)) + '</td></tr>')
      .join('');
}

// The panel's facts in the order of the command's own line on stderr (q first), then the rest.
const kFactOrder = ['planner', 'object', 'q', 'force_closure', 'evaluations', 'seconds', 'width',
                    'seed', 'termination', 'grasps', 'positives', 'negatives', 'ranked_by',
                    'positives_drawn', 'negatives_drawn', 'triangles'];

// The panel beside the view: the result's facts, the settings folded.
function panel(data) {
  const div = document.getElementById('panel');
  const rank = (k) => (kFactOrder.includes(k) ? kFactOrder.indexOf(k) : kFactOrder.length);
  const facts = Object.fromEntries(Object.entries(data.panel).filter(([k]) => k !== 'settings')
                                       .sort(([a], [b]) => rank(a) - rank(b)));
  div.innerHTML = '<b>' + text(data.title) + '</b><table>' + rows(facts) + '</table>' +
                  '<details><summary>settings</summary><table>' +
                  rows(data.panel.settings || {}) + '</table></details>' +
                  '<div class="keys">drag: orbit, wheel: zoom, right drag: pan<br>' +
                  'w: wireframe, c: cones, p: paths, f: fingers, grippers</div>';
}

function main() {
  const data = JSON.parse(document.getElementById('trigrasp-data').textContent);
  const view = document.getElementById('view');
  const width = view.clientWidth, height = view.clientHeight;
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.setClearColor(COLOURS.background);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const light = new THREE.DirectionalLight(0xffffff, 1.6);
  scene.add(light);

  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position',
                        new THREE.BufferAttribute(decode(data.vertices, Float32Array), 3));
  geometry.setIndex(new THREE.BufferAttribute(decode(data.faces, Uint32Array), 1));
  geometry.computeVertexNormals();
  // Pushed back a little in depth, so that the paths and the wireframe on it are not hidden.
  const shaded = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
    color: COLOURS.mesh, flatShading: true, side: THREE.DoubleSide, polygonOffset: true,
    polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  }));
  shaded.renderOrder = kMeshOrder;
  scene.add(shaded);
  const wireframe = new THREE.LineSegments(new THREE.WireframeGeometry(geometry),
                                           new THREE.LineBasicMaterial({ color: 0x555555 }));
  wireframe.renderOrder = kMeshOrder;
  wireframe.visible = false;
  scene.add(wireframe);

  const cones = new THREE.Group(), paths = new THREE.Group(), fingers = new THREE.Group();
  for (const c of data.contacts) {
    const p = vec(c.p), n = vec(c.n);
    scene.add(marker(p, data.marker_radius, COLOURS.marker, COLOURS.hiddenMarker,
                         kHiddenContactOrder));
    scene.add(new THREE.ArrowHelper(n.clone().normalize(), p, data.cone_length * 1.3,
                                    COLOURS.normal, data.cone_length * 0.3,
                                    data.cone_length * 0.15));
    cones.add(frictionCone(p, n, data.mu, data.cone_length));
  }
  scene.add(cones);
  for (const path of data.paths || []) {
    const points = path.map(vec);
    paths.add(line(points, COLOURS.path, COLOURS.hiddenPath));
    paths.add(marker(points[0], data.marker_radius * 0.8, COLOURS.start, COLOURS.hiddenStart,
                       kHiddenStartOrder));
  }
  scene.add(paths);
  for (const b of (data.jaw && data.jaw.fingers) || []) fingers.add(box(b, COLOURS.finger, 0.45));
  if (data.jaw && data.jaw.palm) fingers.add(box(data.jaw.palm, COLOURS.finger, 0.3));
  for (const g of data.grasps || []) fingers.add(labelledGrasp(g, data.marker_radius));
  scene.add(fingers);

  const cam = data.camera;
  const camera = new THREE.PerspectiveCamera(cam.fov, width / height, cam.near, cam.far);
  camera.up.copy(vec(cam.up));
  camera.position.copy(vec(cam.position));
  camera.lookAt(vec(cam.target));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(vec(cam.target));
  controls.update();

  window.addEventListener('keydown', (e) => {
    const toggles = { w: wireframe, c: cones, p: paths, f: fingers };
    const object = toggles[e.key];
    if (object) object.visible = !object.visible;
  });
  window.addEventListener('resize', () => {
    camera.aspect = view.clientWidth / view.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(view.clientWidth, view.clientHeight);
  });

  panel(data);
  let first = true;
  function frame() {
    light.position.copy(camera.position);
    renderer.render(scene, camera);
    if (first) {
      document.body.dataset.requests = String(performance.getEntriesByType('resource').length);
      if (errors.length === 0) document.body.dataset.status = 'rendered';
    }
    first = false;
    requestAnimationFrame(frame);
  }
  frame();
}

try {
  main();
} catch (e) {
  fail(e && e.stack ? e.stack : e);
}
