// The operator's page: a client of vf2d's Foxglove WebSocket protocol v1 (the same channels Foxglove Studio
// and Lichtblick see), drawn with three.js from Debian's libjs-three. Plain ES modules, no build step.
import * as THREE from "/three/build/three.module.js";
import { OrbitControls } from "/three/examples/jsm/controls/OrbitControls.js";

const $ = (id) => document.getElementById(id);
const text = new TextDecoder();

// --- the 3D view (robot base frame: z up, metres) ------------------------------------------------------
const container = $("view");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20252b);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);  // 40° as the thesis's camera (§5.2.4)
camera.up.set(0, 0, 1);
camera.position.set(2.6, -2.2, 1.6);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0.6, 0, 0.5);
controls.update();
scene.add(new THREE.AmbientLight(0xffffff, 0.55));
const sun = new THREE.DirectionalLight(0xffffff, 0.7);
sun.position.set(3, -2, 5);
scene.add(sun);
const grid = new THREE.GridHelper(4, 40, 0x555555, 0x333333);
grid.rotation.x = Math.PI / 2;  // the floor: the xy plane
scene.add(grid);
scene.add(new THREE.AxesHelper(0.3));

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);
resize();

// --- foxglove.SceneUpdate → three.js, reusing objects by entity and primitive index ---------------------
const unitCylinder = new THREE.CylinderBufferGeometry(0.5, 0.5, 1, 24, 1);
unitCylinder.rotateX(Math.PI / 2);  // three.js cylinders run along y; foxglove's along z
const unitSphere = new THREE.SphereBufferGeometry(0.5, 20, 14);
const unitCube = new THREE.BoxBufferGeometry(1, 1, 1);
const entities = new Map();  // id → { group, kinds: { cylinders: [], … } }

function colourOf(c) {
  return { color: new THREE.Color(c.r, c.g, c.b), opacity: c.a, transparent: c.a < 1 };
}
function place(obj, pose) {
  obj.position.set(pose.position.x, pose.position.y, pose.position.z);
  const q = pose.orientation;
  obj.quaternion.set(q.x, q.y, q.z, q.w);
}
function pool(entity, kind, i, make) {
  const list = entity.kinds[kind] ?? (entity.kinds[kind] = []);
  if (!list[i]) {
    list[i] = make();
    entity.group.add(list[i]);
  }
  list[i].visible = true;
  return list[i];
}
function meshPrimitive(entity, kind, i, geometry, p, wire) {
  const m = pool(entity, kind, i, () => new THREE.Mesh(geometry, new THREE.MeshPhongMaterial({ wireframe: wire })));
  place(m, p.pose);
  m.scale.set(p.size.x, p.size.y, p.size.z);
  const c = colourOf(p.color);
  m.material.color.copy(c.color);
  m.material.opacity = c.opacity;
  m.material.transparent = c.transparent;
  m.material.depthWrite = !c.transparent;
}
function applyScene(update) {
  for (const e of update.entities) {
    let entity = entities.get(e.id);
    if (!entity) {
      entity = { group: new THREE.Group(), kinds: {} };
      entities.set(e.id, entity);
      scene.add(entity.group);
    }
    for (const list of Object.values(entity.kinds)) for (const o of list) o.visible = false;
    e.cylinders.forEach((p, i) => meshPrimitive(entity, "cylinders", i, unitCylinder, p, false));
    e.spheres.forEach((p, i) => meshPrimitive(entity, "spheres", i, unitSphere, p, false));
    e.cubes.forEach((p, i) => meshPrimitive(entity, "cubes", i, unitCube, p, true));
    e.lines.forEach((p, i) => {
      const line = pool(entity, "lines", i, () => {
        const g = new THREE.BufferGeometry();
        g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(6), 3));
        return new THREE.LineSegments(g, new THREE.LineBasicMaterial());
      });
      const pos = line.geometry.attributes.position;
      const n = Math.min(2, p.points.length);
      for (let k = 0; k < n; ++k) pos.setXYZ(k, p.points[k].x, p.points[k].y, p.points[k].z);
      pos.needsUpdate = true;
      line.geometry.computeBoundingSphere();
      line.material.color.setRGB(p.color.r, p.color.g, p.color.b);
    });
    e.arrows.forEach((p, i) => {
      const a = pool(entity, "arrows", i, () => new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1));
      place(a, p.pose);
      a.quaternion.multiply(new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3(1, 0, 0)));
      a.setLength(p.shaft_length + p.head_length, p.head_length, p.head_diameter);
      a.setColor(new THREE.Color(p.color.r, p.color.g, p.color.b));
    });
    if (e.id === "operator" && e.lines.length > 0) view.nozzle = e.lines[0].points[0];
  }
}

// --- foxglove.PointCloud (x, y, z float32) → points ------------------------------------------------------
let cloud = null;
function applyMap(pc) {
  const raw = atob(pc.data);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  const n = Math.floor(bytes.length / pc.point_stride);
  const xyz = new Float32Array(n * 3);
  const dv = new DataView(bytes.buffer);
  const off = Object.fromEntries(pc.fields.map((f) => [f.name, f.offset]));
  for (let i = 0; i < n; ++i) {
    xyz[3 * i] = dv.getFloat32(i * pc.point_stride + off.x, true);
    xyz[3 * i + 1] = dv.getFloat32(i * pc.point_stride + off.y, true);
    xyz[3 * i + 2] = dv.getFloat32(i * pc.point_stride + off.z, true);
  }
  if (cloud) scene.remove(cloud);
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(xyz, 3));
  cloud = new THREE.Points(g, new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, color: 0x8fa3b8 }));
  scene.add(cloud);
  view.mapPoints = n;
}

// --- /vf2/coverage: foxglove.PointCloud with red/green/blue/alpha uint8 fields → coloured points ----------
// The restricted points come first (blue), then every coverage voxel coloured by its status (channels.cpp
// coverage_colour: red untouched, orange under target, green blasted, purple over-blasted).
let coverageCloud = null;
const coverageNames = { "220,40,40": "untouched", "255,165,0": "under", "40,190,60": "blasted", "170,60,210": "over", "30,90,255": "restricted" };
function applyCoverage(pc) {
  const raw = atob(pc.data);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  const n = Math.floor(bytes.length / pc.point_stride);
  const xyz = new Float32Array(n * 3), rgb = new Float32Array(n * 3);
  const dv = new DataView(bytes.buffer);
  const off = Object.fromEntries(pc.fields.map((f) => [f.name, f.offset]));
  const counts = { untouched: 0, under: 0, blasted: 0, over: 0, restricted: 0 };
  for (let i = 0; i < n; ++i) {
    const b = i * pc.point_stride;
    xyz[3 * i] = dv.getFloat32(b + off.x, true);
    xyz[3 * i + 1] = dv.getFloat32(b + off.y, true);
    xyz[3 * i + 2] = dv.getFloat32(b + off.z, true);
    const c = [bytes[b + off.red], bytes[b + off.green], bytes[b + off.blue]];
    rgb.set([c[0] / 255, c[1] / 255, c[2] / 255], 3 * i);
    const name = coverageNames[c.join(",")];
    if (name) ++counts[name];
  }
  // The same voxels come every time (only their colours change): reuse the geometry when the count holds.
  const same = coverageCloud && coverageCloud.geometry.attributes.position.count === n;
  if (same) {
    coverageCloud.geometry.attributes.position.array.set(xyz);
    coverageCloud.geometry.attributes.color.array.set(rgb);
    coverageCloud.geometry.attributes.position.needsUpdate = true;
    coverageCloud.geometry.attributes.color.needsUpdate = true;
  } else {
    if (coverageCloud) {
      scene.remove(coverageCloud);
      coverageCloud.geometry.dispose();
      coverageCloud.material.dispose();
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(xyz, 3));
    g.setAttribute("color", new THREE.BufferAttribute(rgb, 3));
    coverageCloud = new THREE.Points(g, new THREE.PointsMaterial({ size: 6, sizeAttenuation: false, vertexColors: THREE.VertexColors }));
    scene.add(coverageCloud);
  }
  view.coverage = counts;
  ++view.coverageUpdates;
}

// --- the panels ----------------------------------------------------------------------------------------
function clearanceColour(found, c) {  // as tools/viewer channels.cpp clearance_colour
  if (!found) return "rgb(140,153,140)";
  const t = Math.min(Math.max(c / 0.3, 0), 1);
  const [r, g] = t < 1 / 3 ? [1, 3 * t] : [1 - (t - 1 / 3) * 1.5, 1];
  return `rgb(${Math.round(255 * r)},${Math.round(255 * g)},0)`;
}
function applyState(s) {
  const banner = $("banner");
  const estop = s.state === "EStopLatched" || !s.estop.chain_ok;
  const fault = s.state === "Fault";
  banner.className = "banner " + (estop || fault ? "estop" : s.state === "Teleop" || s.state === "PathFollow" ? "ok" : "warn");
  banner.textContent = (estop ? "E-STOP — " : fault ? "FAULT — " : "") + `${s.state} (${s.reason})` +
                       (s.blast_valve ? " — blasting" : "");
  const rows = s.clearance_m.map((c, i) => {
    const width = c.found ? Math.min(Math.max(c.clearance / 0.3, 0), 1) * 100 : 100;
    const value = c.found ? `${(c.clearance * 1000).toFixed(1)} mm` : "none in range";
    return `<div class="row clearance" data-capsule="${i + 1}"><span class="name" title="${c.name}">${c.name}</span>` +
           `<span class="track"><span class="fill" style="display:block;width:${width}%;background:${clearanceColour(c.found, c.clearance)}"></span></span>` +
           `<span class="value">${value}</span></div>`;
  });
  $("clearances").innerHTML = rows.join("");
  const yes = (ok, good, bad) => `<span class="${ok ? "good" : "bad"}">${ok ? good : bad}</span>`;
  $("links").innerHTML =
    `<tr><td>e-stop chain</td><td>${yes(s.estop.chain_ok, "healthy", "PRESSED / broken")} (${s.estop.events} press(es))</td></tr>` +
    `<tr><td>safety node</td><td>${yes(s.heartbeat_ok, "heartbeat", "no heartbeat")}</td></tr>` +
    `<tr><td>Falcon</td><td>${yes(s.falcon.ok, s.falcon.state, s.falcon.state)}${s.falcon.enable_held ? ", enable held" : ""}</td></tr>` +
    `<tr><td>robot link</td><td>${yes(s.robot_link.ok, s.robot_link.health, s.robot_link.health)}, ${s.robot_link.commands} commands` +
    `${s.robot_link.error ? ", error " + s.robot_link.error : ""}</td></tr>` +
    `<tr><td>drive enable</td><td>${s.drive_enable ? "on" : "off"}</td></tr>` +
    `<tr><td>blast valve</td><td>${s.blast_valve ? "OPEN" : "closed"}</td></tr>`;
  // Blasting: the interlock against restricted surfaces and the coverage (null = not measured, never 0).
  const il = s.blast_interlock, cov = s.coverage;
  // The interlock judges a lower bound for the real arm on its way to the command (core/README-field.md): below 0
  // it says "may be touching", not a depth.
  const d = il.restricted_distance_m;
  const dist = d === null ? "not measured" : d < 0 ? "0 mm or less (the real arm's lower bound)" : `${(d * 1000).toFixed(1)} mm`;
  $("interlock").className = il.holding ? "bad" : "good";
  $("interlock").textContent = `blast interlock: ${il.holding ? "HOLDING the valve shut" : "open"} — restricted surface ${dist}` +
                               ` (${il.trips} trip(s))`;
  $("coverage-bar").style.width = cov.fraction === null ? "0%" : `${cov.fraction * 100}%`;
  $("coverage-text").textContent = cov.fraction === null ? "coverage: no blast surface in the map (not measured)"
    : `coverage ${(cov.fraction * 100).toFixed(1)} % — ${cov.blasted} of ${cov.voxels} voxels blasted, ${cov.over_blasted} over-blasted`;
}
function applyHaptic(h) {
  const capacity = 1.8 * 9.80665;  // the Falcon's force capacity on Z, 1.8 kgf (Fig. 5.10)
  $("force-bar").style.width = `${Math.min(h.norm_n / capacity, 1) * 100}%`;
  $("force-text").textContent = h.enabled ? `${h.norm_n.toFixed(2)} N (k_sc ${h.k_sc.toFixed(1)})` : "force off";
}
function applyTiming(t) {
  $("timing").textContent = t.measured
    ? `tick p50 ${t.tick_p50_us.toFixed(1)} µs, p99 ${t.tick_p99_us.toFixed(1)} µs, max ${t.tick_max_us.toFixed(1)} µs; overruns ${t.overruns}`
    : "not measured yet";
}
function applyLog(l) {
  const li = document.createElement("li");
  li.className = "level" + l.level;
  li.textContent = l.message;
  $("log").prepend(li);
  while ($("log").children.length > 50) $("log").lastChild.remove();
}

// --- Foxglove WebSocket protocol v1 --------------------------------------------------------------------
const view = (window.vf2 = { messages: 0, channels: {}, nozzle: null, mapPoints: 0, coverage: null, coverageUpdates: 0 });
const handlers = { "/vf2/scene": applyScene, "/vf2/map": applyMap, "/vf2/state": applyState,
                   "/vf2/haptic": applyHaptic, "/vf2/timing": applyTiming, "/vf2/log": applyLog,
                   "/vf2/coverage": applyCoverage };
function connect() {
  const ws = new WebSocket(`ws://${location.host}/${location.search}`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const topicOf = new Map();  // subscription id → topic
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const m = JSON.parse(ev.data);
      if (m.op === "advertise") {
        const subscriptions = m.channels.filter((c) => handlers[c.topic]).map((c) => ({ id: c.id, channelId: c.id }));
        for (const c of m.channels) { topicOf.set(c.id, c.topic); view.channels[c.topic] = c.schemaName; }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
      } else if (m.op === "status") {
        applyLog({ level: m.level + 2, message: "server: " + m.message });
      }
      return;
    }
    const dv = new DataView(ev.data);
    if (dv.getUint8(0) !== 0x01) return;  // only message data is sent to clients here
    const topic = topicOf.get(dv.getUint32(1, true));
    const payload = JSON.parse(text.decode(new Uint8Array(ev.data, 13)));
    ++view.messages;
    if ($("pause").checked && topic !== "/vf2/log") return;
    handlers[topic]?.(payload);
  };
  ws.onclose = () => {
    const b = $("banner");
    b.className = "banner unknown";
    b.textContent = "disconnected from vf2d — retrying";
    setTimeout(connect, 1000);
  };
}
connect();

function frame() {
  if ($("follow").checked && view.nozzle) controls.target.set(view.nozzle.x, view.nozzle.y, view.nozzle.z);
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
}
frame();
