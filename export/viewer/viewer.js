// The 3D tool-path viewer of `vepro view`: reads the page's data block, draws the path with three.js, orbits,
// scrubs a tool marker along the setpoint index. Bundled into view.html with three at build time (export/viewer.cpp).
import * as THREE from "three";

const data = JSON.parse(document.getElementById("vepro-data").textContent);
const $ = (id) => document.getElementById(id);
const kindColour = [new THREE.Color(0xdc1414), new THREE.Color(0x1e5ae6), new THREE.Color(0x00a03c)];  // cut, rapid, entry
const kEntry = 2;  // output::MoveKind::kPlunge: ramps, helices and plunges down into material

function bytes(b64) {
  return Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
}
// The data block's numbers: zigzag LEB128 varints of deltas, `stride` interleaved values (export/viewer.cpp).
function undelta(b64, stride) {
  const b = bytes(b64), out = [];
  for (let i = 0; i < b.length; ) {
    let u = 0, scale = 1, byte;
    do {
      byte = b[i++];
      u += (byte & 0x7f) * scale;
      scale *= 128;
    } while (byte & 0x80);
    const d = u % 2 ? -(u + 1) / 2 : u / 2;
    out.push(out.length >= stride ? out[out.length - stride] + d : d);
  }
  return Float64Array.from(out);
}

const mm = 1 / data.countsPerMm;
const index = undelta(data.index, 1);  // setpoint index of each kept vertex
const xyz = undelta(data.xyz, 3);      // counts
const kind = bytes(data.kind);         // of the move ending at each kept vertex
const passOf = undelta(data.pass, 1);  // 1-based run of each kept vertex' move, 0 for rapids
const passes = data.passes;            // [first setpoint, last setpoint, level] per run (feed moves between rapids)
const centre = [0, 1, 2].map((k) => (data.bbox[k] + data.bbox[k + 3]) / 2);
const local = (k, axis) => (xyz[3 * k + axis] - centre[axis]) * mm;  // scene units: mm around the centre

// --- scene ---------------------------------------------------------------------------------------------------
const canvas = $("view");
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  $("status").textContent = "WebGL is not available in this browser: " + e.message;
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1e6);
camera.up.set(0, 0, 1);

// One LineSegments per level, one for the rapids and one for the entries, so each toggles; segments in stream
// order, so the draw range can stop at the tool. A ramp lies on its loop and a helix inside the cut after it: the
// entries are drawn last and through the cuts (no depth test), whole.
const groups = new Map();
function group(key) {
  if (!groups.has(key)) groups.set(key, { positions: [], colours: [], ends: [] });
  return groups.get(key);
}
for (let k = 1; k < index.length; ++k) {
  const key = kind[k] === 1 ? "rapid" : kind[k] === kEntry ? "entries" : "level" + (passOf[k] ? passes[passOf[k] - 1][2] : 0);
  const g = group(key), c = kindColour[kind[k]];
  g.positions.push(local(k - 1, 0), local(k - 1, 1), local(k - 1, 2), local(k, 0), local(k, 1), local(k, 2));
  g.colours.push(c.r, c.g, c.b, c.r, c.g, c.b);
  g.ends.push(index[k]);
}
for (const [key, g] of groups) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.Float32BufferAttribute(g.positions, 3));
  geometry.setAttribute("color", new THREE.Float32BufferAttribute(g.colours, 3));
  const material = new THREE.LineBasicMaterial({ vertexColors: true, transparent: key === "rapid", opacity: key === "rapid" ? 0.7 : 1 });
  if (key === "entries") material.depthTest = false;
  g.object = new THREE.LineSegments(geometry, material);
  g.object.name = key;
  if (key === "entries") g.object.renderOrder = 1;
  g.ends = Uint32Array.from(g.ends);
  g.segments = g.ends.length;
  scene.add(g.object);
}
// Polylines of the data block (base curves, outlines not cut), in one colour each (export/plot.h's colours).
function curveObjects(list, colour, name) {
  return (list || []).map((b64) => {
    const p = undelta(b64, 3), positions = [];
    for (let i = 0; i < p.length; i += 3) positions.push((p[i] - centre[0]) * mm, (p[i + 1] - centre[1]) * mm, (p[i + 2] - centre[2]) * mm);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.Float32BufferAttribute(positions, 3));
    const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: colour }));
    line.name = name;
    scene.add(line);
    return line;
  });
}
const baseObjects = curveObjects(data.base, 0x464646, "base");
const notCutObjects = curveObjects(data.notCut, 0xff8c00, "not cut");
const size = [0, 1, 2].map((k) => (data.bbox[k + 3] - data.bbox[k]) * mm);
const radius = Math.max(0.5 * Math.hypot(...size), 1e-3);
const box = new THREE.Box3Helper(new THREE.Box3(new THREE.Vector3(...size.map((s) => -s / 2)), new THREE.Vector3(...size.map((s) => s / 2))), 0xcccccc);
scene.add(box);
const marker = new THREE.Mesh(new THREE.SphereGeometry(radius * 0.02, 16, 12), new THREE.MeshBasicMaterial({ color: 0xff00ff }));
marker.renderOrder = 2;  // over the entries
marker.material.depthTest = false;  // the tool stays visible behind the path
scene.add(marker);

// --- orbit, pan, zoom: the camera on a sphere around a target, Z up --------------------------------------------
// The distance at which the bounding sphere fits the narrower of the two fields of view.
function fitDistance() {
  const vertical = (camera.fov * Math.PI) / 180, horizontal = 2 * Math.atan(Math.tan(vertical / 2) * camera.aspect);
  return (1.05 * radius) / Math.sin(Math.min(vertical, horizontal) / 2);
}
const orbit = { target: new THREE.Vector3(), distance: radius * 4, azimuth: -Math.PI / 4, elevation: Math.PI / 5 };
function placeCamera() {
  const e = orbit.elevation, a = orbit.azimuth;
  camera.position.set(Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)).multiplyScalar(orbit.distance).add(orbit.target);
  camera.lookAt(orbit.target);
  camera.near = orbit.distance / 1000, camera.far = orbit.distance * 100;
  camera.updateProjectionMatrix();
  requestRender();
}
let drag = null;
canvas.addEventListener("contextmenu", (e) => e.preventDefault());
canvas.addEventListener("pointerdown", (e) => {
  drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
  canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener("pointerup", () => (drag = null));
canvas.addEventListener("pointermove", (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag.x = e.clientX, drag.y = e.clientY;
  if (drag.pan) {  // move the target in the view plane, one pixel = one pixel of the target's depth
    const perPixel = (2 * orbit.distance * Math.tan((camera.fov * Math.PI) / 360)) / canvas.clientHeight;
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0), up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
    orbit.target.addScaledVector(right, -dx * perPixel).addScaledVector(up, dy * perPixel);
  } else {
    orbit.azimuth -= dx * 0.008;
    orbit.elevation = Math.max(-1.55, Math.min(1.55, orbit.elevation + dy * 0.008));
  }
  placeCamera();
});
canvas.addEventListener("wheel", (e) => {
  e.preventDefault();
  orbit.distance *= Math.exp(e.deltaY * 0.001);
  placeCamera();
}, { passive: false });
function setView(azimuth, elevation) {
  Object.assign(orbit, { target: new THREE.Vector3(), distance: fitDistance(), azimuth, elevation });
  placeCamera();
}
$("view-iso").onclick = () => setView(-Math.PI / 4, Math.PI / 5);
$("view-top").onclick = () => setView(-Math.PI / 2, 1.5707);
$("view-front").onclick = () => setView(-Math.PI / 2, 0);

// --- the tool along the setpoint index --------------------------------------------------------------------------
const slider = $("index");
slider.max = String(data.setpoints - 1);
function keptBefore(i) {  // the last kept vertex at or before setpoint i
  let lo = 0, hi = index.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (index[mid] <= i) lo = mid; else hi = mid - 1;
  }
  return lo;
}
function countEnds(ends, i) {  // segments ending at or before setpoint i
  let lo = 0, hi = ends.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (ends[mid] <= i) lo = mid + 1; else hi = mid;
  }
  return lo;
}
function passAt(i) {  // 1-based pass whose setpoints hold i, or the last before it; 0 before the first
  let lo = 0, hi = passes.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (passes[mid][0] <= i) lo = mid + 1; else hi = mid;
  }
  return lo;
}
function plcAt(i) {
  let word = data.plc.length ? data.plc[0][1] : 0;
  for (const [at, w] of data.plc) if (at <= i) word = w; else break;
  return word;
}
const current = { index: 0, position: [0, 0, 0] };
function setIndex(i) {
  i = Math.max(0, Math.min(data.setpoints - 1, i | 0));
  const k = keptBefore(i), n = Math.min(k + 1, index.length - 1);
  const f = n > k && index[n] > index[k] ? (i - index[k]) / (index[n] - index[k]) : 0;
  const p = [0, 1, 2].map((a) => xyz[3 * k + a] + f * (xyz[3 * n + a] - xyz[3 * k + a]));
  current.index = i, current.position = p;
  marker.position.set(...p.map((v, a) => (v - centre[a]) * mm));
  const word = plcAt(i), pass = passAt(i);
  $("readout").textContent =
    `setpoint ${i.toLocaleString("en")} of ${data.setpoints.toLocaleString("en")}\n` +
    `X ${(p[0] * mm).toFixed(3)}  Y ${(p[1] * mm).toFixed(3)}  Z ${(p[2] * mm).toFixed(3)} mm` +
    (data.toleranceCounts > 0 ? `  (±${(data.toleranceCounts * mm).toFixed(3)})` : "") + "\n" +
    `PLC 0x${(word >>> 0).toString(16).padStart(8, "0")}: ${data.plcText[word] || ""}\n` +
    (pass ? `run ${pass} of ${passes.length}, level ${passes[pass - 1][2]} of ${data.levels.length}` : "before the first run");
  if (String(slider.value) !== String(i)) slider.value = String(i);
  applyDrawRange();
  requestRender();
}
function applyDrawRange() {
  const upTo = $("up-to-tool").checked;
  for (const g of groups.values()) g.object.geometry.setDrawRange(0, 2 * (upTo ? countEnds(g.ends, current.index) : g.segments));
}
slider.addEventListener("input", () => setIndex(Number(slider.value)));
$("up-to-tool").addEventListener("change", () => { applyDrawRange(); requestRender(); });
$("prev-pass").onclick = () => {  // to the start of this run, or of the one before when already there
  const p = passAt(current.index), to = p && passes[p - 1][0] < current.index ? p : p - 1;
  if (to > 0) setIndex(passes[to - 1][0]);
};
$("next-pass").onclick = () => { const p = passAt(current.index); if (p < passes.length) setIndex(passes[p][0]); };
let playing = null;
$("play").onclick = () => {
  if (playing) { cancelAnimationFrame(playing), (playing = null), ($("play").textContent = "Play"); return; }
  $("play").textContent = "Pause";
  let last = performance.now();
  const step = (now) => {  // the whole stream in about 60 s
    const next = current.index + Math.max(1, Math.round(((now - last) / 60000) * data.setpoints));
    last = now;
    setIndex(next);
    if (next >= data.setpoints - 1) { playing = null, ($("play").textContent = "Play"); return; }
    playing = requestAnimationFrame(step);
  };
  playing = requestAnimationFrame(step);
};

// --- toggles per level, entries, rapids, base curves ----------------------------------------------------------------------
function toggle(label, objects, checked = true) {
  const row = document.createElement("label");
  const box = document.createElement("input");
  box.type = "checkbox", box.checked = checked;
  box.onchange = () => { for (const o of objects) o.visible = box.checked; requestRender(); };
  row.append(box, " " + label);
  $("toggles").append(row);
}
data.levels.forEach((z, n) => { const g = groups.get("level" + (n + 1)); if (g) toggle(`level ${n + 1} (Z ${(z * mm).toFixed(3)})`, [g.object]); });
if (groups.has("level0")) toggle("moves outside runs", [groups.get("level0").object]);
if (groups.has("entries")) toggle("entries (ramps, helices)", [groups.get("entries").object]);
if (groups.has("rapid")) toggle("rapid moves", [groups.get("rapid").object]);
if (baseObjects.length) toggle(`part outline (${counted(baseObjects.length, "base curve", "base curves")})`, baseObjects);
if (notCutObjects.length) toggle(`not cut: no tool could enter (${counted(notCutObjects.length, "outline", "outlines")})`, notCutObjects);
// Legend entries for the outlines the page has, after the path's three (in the page).
for (const [objects, colour, meaning] of [[baseObjects, "#464646", "part outline"], [notCutObjects, "#ff8c00", "not cut: no tool could enter"]]) {
  if (!objects.length) continue;
  const swatch = document.createElement("span");
  swatch.style.background = colour;
  document.querySelector(".legend").append(swatch, meaning);
}

// "1 level", "2 levels" (export/counted.h).
function counted(n, one, many) { return `${n.toLocaleString("en")} ${n === 1 ? one : many}`; }
$("title").textContent = data.title ? `${data.title}: tool path` : "tool path";
const f = data.figures;
$("figures").textContent = `${data.setpoints.toLocaleString("en")} setpoints, cutting ${f.cuttingMm.toLocaleString("en", { maximumFractionDigits: 1 })} mm, ` +
  `rapid ${f.rapidMm.toLocaleString("en", { maximumFractionDigits: 1 })} mm, ${counted(passes.length, "run", "runs")} on ${counted(data.levels.length, "level", "levels")}` +
  (index.length < data.setpoints ? ` (drawn: ${index.length.toLocaleString("en")} points)` : "");

// --- drawing on demand ---------------------------------------------------------------------------------------------
let pending = false;
function requestRender() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => { pending = false; renderer.render(scene, camera); frames++; });
}
let frames = 0;
function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  requestRender();
}
new ResizeObserver(resize).observe(canvas);
resize();
orbit.distance = fitDistance();
placeCamera();
// view.html#setpoint=N&upto=1 opens at setpoint N, drawn up to the tool (links, the docs' screenshot).
const hash = new URLSearchParams(location.hash.slice(1));
$("up-to-tool").checked = hash.get("upto") === "1";
setIndex(Number(hash.get("setpoint")) || 0);

// For the browser test (tests/view): where a point in counts appears on the canvas, in CSS pixels.
window.veproView = {
  project(x, y, z) {
    const v = new THREE.Vector3((x - centre[0]) * mm, (y - centre[1]) * mm, (z - centre[2]) * mm).project(camera);
    return [((v.x + 1) / 2) * canvas.clientWidth, ((1 - v.y) / 2) * canvas.clientHeight];
  },
  bbox: data.bbox,
  current,
  // The entries' line object as the scene holds it: segments drawn, drawn after the cuts, through them.
  entries() {
    const o = scene.getObjectByName("entries");
    return o ? { segments: groups.get("entries").segments, renderOrder: o.renderOrder, depthTest: o.material.depthTest } : null;
  },
  entrySetpoints: data.entrySetpoints,
  notCut: () => scene.children.filter((o) => o.name === "not cut").length,
  notCutInData: (data.notCut || []).length,
  decimated: index.length < data.setpoints,
  frames: () => frames,
};
