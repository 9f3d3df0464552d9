// usolver-view's page: every subject's skeleton (bones as lines, joints as points) over its markers,
// an orbit camera, and per subject its rate, latency p99, dropped frames and calibration state. The
// server sends the newest state of every subject over a WebSocket; the page draws at the browser's
// rate and keeps #usolver-status's data-frames (poses drawn), data-subjects and data-joints current.
// window.usolverView.subjects holds what was drawn last (positions in mm, usolver's frame W).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const container = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x15181d);
// W is Z up in mm; the scene is shown in metres with Z up.
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.05, 200);
camera.up.set(0, 0, 1);
camera.position.set(4, -4, 2.5);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 1);
controls.update();
const grid = new THREE.GridHelper(10, 20, 0x3a4150, 0x262b35);
grid.rotation.x = Math.PI / 2;
scene.add(grid);
scene.add(new THREE.AxesHelper(0.5));

let framed = false;  // the camera turns to the subjects once they first show
function frameSubjects() {
  const c = new THREE.Vector3();
  let n = 0;
  for (const s of Object.values(state.subjects)) if (s.joints.length) { c.add(new THREE.Vector3(...s.joints[0]).divideScalar(1000)); n += 1; }
  if (!n) return;
  c.divideScalar(n);
  controls.target.copy(c);
  camera.position.set(c.x + 3, c.y - 3, c.z + 1.2);
  controls.update();
  framed = true;
}

const colours = [0x4fc3f7, 0xffb74d, 0x81c784, 0xe57373, 0xba68c8, 0xfff176];
const drawn = {};  // subject -> { bones, joints, markers }
const state = { subjects: {}, frames: 0, updated: false };
window.usolverView = state;

function drawable(name, index) {
  if (drawn[name]) return drawn[name];
  const colour = colours[index % colours.length];
  const bones = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colour }));
  const joints = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: colour, size: 0.05 }));
  const markers = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0xeeeeee, size: 0.025 }));
  scene.add(bones, joints, markers);
  return (drawn[name] = { bones, joints, markers });
}

function update(subject, s, index) {
  const d = drawable(subject, index);
  const j = s.joints;  // [[x, y, z] mm, ...]
  const segs = [];
  s.parents.forEach((p, i) => { if (p >= 0) segs.push(...j[p], ...j[i]); });
  d.bones.geometry.setAttribute('position', new THREE.Float32BufferAttribute(segs.map((v) => v / 1000), 3));
  d.joints.geometry.setAttribute('position', new THREE.Float32BufferAttribute(j.flat().map((v) => v / 1000), 3));
  const m = (s.markers || []).filter((p) => p !== null);
  d.markers.geometry.setAttribute('position', new THREE.Float32BufferAttribute(m.flat().map((v) => v / 1000), 3));
  for (const g of [d.bones.geometry, d.joints.geometry, d.markers.geometry]) g.computeBoundingSphere();
}

function table() {
  const rows = Object.entries(state.subjects).map(([name, s]) =>
    `<tr><td>${name}</td><td>${s.rate_hz.toFixed(1)}</td><td>${s.latency_p99_ms.toFixed(2)}</td>` +
    `<td>${s.dropped}</td><td>${s.calibration}</td></tr>`);
  document.getElementById('subjects').innerHTML = rows.join('');
}

function connect() {
  const ws = new WebSocket(`ws://${location.host}/stream`);
  const status = document.getElementById('usolver-status');
  ws.onmessage = (e) => {
    const msg = JSON.parse(e.data);
    state.subjects = msg.subjects;
    state.updated = true;
  };
  ws.onopen = () => { status.textContent = 'streaming'; };
  ws.onclose = () => { status.textContent = 'reconnecting'; setTimeout(connect, 1000); };
}
connect();

function frame() {
  requestAnimationFrame(frame);
  if (state.updated) {
    state.updated = false;
    let joints = 0;
    Object.entries(state.subjects).forEach(([name, s], i) => { update(name, s, i); joints += s.joints.length; });
    if (!framed) frameSubjects();
    state.frames += 1;
    const status = document.getElementById('usolver-status');
    status.dataset.frames = String(state.frames);
    status.dataset.subjects = String(Object.keys(state.subjects).length);
    status.dataset.joints = String(joints);
    table();
  }
  controls.update();
  renderer.render(scene, camera);
}
frame();
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});
