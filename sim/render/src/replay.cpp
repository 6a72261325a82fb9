#include "rearrange/render/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/render/evidence.h"
#include "rearrange/robots/mesh.h"

namespace rearrange::render {
namespace {

constexpr const char* kThreeJs = "/usr/share/javascript/three/three.min.js";

std::string base64(const void* data, std::size_t size) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (i + 1 < size ? std::uint32_t{p[i + 1]} << 8 : 0) |
                            (i + 2 < size ? std::uint32_t{p[i + 2]} : 0);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < size ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < size ? digits[v & 63] : '=';
  }
  return out;
}

template <typename T>
std::string base64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

Json rgb(Rgb c) { return {c.r, c.g, c.b}; }
Json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Json pose(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.rotation());
  return {p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

// Model colours lifted off pure black, as the renderer's robot drawer does.
Rgb modelRgb(const Eigen::Vector4d& c) {
  const auto q = [](double v) { return static_cast<std::uint8_t>(std::lround(255 * std::clamp(0.18 + 0.82 * v, 0.0, 1.0))); };
  return {q(c[0]), q(c[1]), q(c[2])};
}

// A visual mesh quantised to 16 bits per coordinate over its bounding box.
Json meshJson(const robots::TriangleMesh& m) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (m.vertices.empty()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d step = ((hi - lo) / 65535.0).cwiseMax(Eigen::Vector3d::Constant(1e-12));
  std::vector<std::uint16_t> q;
  q.reserve(m.vertices.size() * 3);
  for (const auto& v : m.vertices)
    for (int k = 0; k < 3; ++k) q.push_back(static_cast<std::uint16_t>(std::lround((v[k] - lo[k]) / step[k])));
  std::vector<std::uint32_t> idx;
  idx.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (int k : t) idx.push_back(static_cast<std::uint32_t>(k));
  return {{"min", vec(lo)}, {"step", vec(step)}, {"positions", base64(q)}, {"indices", base64(idx)}};
}

// "</" never appears inside the page's script elements.
std::string scriptSafe(std::string s) {
  for (std::size_t i = 0; (i = s.find("</", i)) != std::string::npos; i += 3) s.replace(i, 2, "<\\/");
  return s;
}

std::string readThreeJs() {
  std::ifstream in(kThreeJs, std::ios::binary);
  if (!in) throw InputError(std::string("--render: replay.html needs three.js at ") + kThreeJs +
                            " (Debian package libjs-three); install it, or pass --no-replay");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

extern const char* const kPageHead;
extern const char* const kPageScript;

}  // namespace

std::string threeJsPath() { return kThreeJs; }

void requireThreeJs() {
  if (!std::filesystem::is_regular_file(kThreeJs))
    throw InputError(std::string("--render: replay.html needs three.js at ") + kThreeJs +
                     " (Debian package libjs-three); install it, or pass --no-replay");
}

std::vector<std::string> actionLabels(const tabletop::Instance& instance, const std::vector<tabletop::Action>& actions) {
  const auto xy = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  std::vector<std::string> labels;
  for (std::size_t a = 0; a < actions.size(); ++a) {
    const tabletop::Action& act = actions[a];
    const int i = instance.indexOf(act.object);
    const bool to_goal = i >= 0 && (act.place - instance.disk(static_cast<std::size_t>(i)).goal).norm() < 1e-9;
    labels.push_back("action " + std::to_string(a) + ": pick " + std::to_string(act.object) + " -> " +
                     (to_goal ? "goal" : "buffer") + " (" + xy(act.place.x()) + ", " + xy(act.place.y()) + ")");
  }
  return labels;
}

std::vector<std::string> operationLabels(const std::vector<lattice::Operation>& operations) {
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < operations.size(); ++k) {
    const lattice::Operation& op = operations[k];
    std::string l = "operation " + std::to_string(k) + ": cell " + std::to_string(op.cell);
    if (op.pick != lattice::kNoObject) l += ", pick " + std::to_string(op.pick);
    if (op.place != lattice::kNoObject) l += ", place " + std::to_string(op.place);
    labels.push_back(l);
  }
  return labels;
}

Rgb replayIdColour(std::size_t index) {
  const std::size_t v = index + 1;
  return {static_cast<std::uint8_t>(v & 0xff), static_cast<std::uint8_t>((v >> 8) & 0xff), 200};
}

ReplayRecorder::ReplayRecorder(ReplayScene scene, const robots::RobotModel& robot, double fps)
    : scene_(std::move(scene)), robot_(robot), fps_(fps) {}

void ReplayRecorder::frame(const EvidenceSnapshot& s) {
  if (!times_.empty() && s.time <= times_.back() + 1e-9) return;
  if (times_.empty() && s.pedestal_top) {
    // a stationary arm's pedestal as the evidence frames draw it: a 10 cm square column from the
    // base plate down to 0.6 m below the table top
    const Eigen::Vector3d& p = *s.pedestal_top;
    scene_.boxes.push_back({Eigen::Vector3d(p.x(), p.y(), (p.z() - 0.6) / 2), Eigen::Vector3d(0.1, 0.1, p.z() + 0.6),
                            Rgb{120, 124, 130}});
  }
  times_.push_back(static_cast<float>(s.time));
  actions_.push_back(s.action);
  const auto add = [this](const Eigen::Isometry3d& p) {
    const Eigen::Quaterniond q(p.rotation());
    const Eigen::Vector3d t = p.translation();
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) poses_.push_back(static_cast<float>(v));
  };
  for (std::size_t i = 0; i < scene_.objects.size(); ++i)
    add(i < s.disks.size() ? s.disks[i] : Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < robot_.links.size(); ++l)
    add(l < s.links.size() ? s.links[l] : Eigen::Isometry3d::Identity());
}

std::string ReplayRecorder::html(const ReplayResult& result) const {
  const std::size_t bodies = scene_.objects.size() + robot_.links.size();
  // positions at a common step that spans the largest coordinate; unit quaternions at 1/32767
  float extent = 1e-3f;
  for (std::size_t i = 0; i < poses_.size(); ++i)
    if (i % 7 < 3) extent = std::max(extent, std::abs(poses_[i]));
  const double pos_step = extent / 32767.0;
  std::vector<std::int16_t> q(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const double v = i % 7 < 3 ? poses_[i] / pos_step : poses_[i] * 32767.0;
    q[i] = static_cast<std::int16_t>(std::clamp<long>(std::lround(v), -32767, 32767));
  }
  std::vector<std::int16_t> acts;
  for (int a : actions_) acts.push_back(static_cast<std::int16_t>(std::clamp(a, -1, 32767)));

  Json d;
  d["version"] = 1;
  d["fps"] = fps_;
  d["table"] = {{"width", scene_.table_width}, {"height", scene_.table_height}, {"colour", rgb(scene_.table_colour)}};
  Json boxes = Json::array();
  for (const auto& b : scene_.boxes) boxes.push_back({{"centre", vec(b.centre)}, {"size", vec(b.size)}, {"colour", rgb(b.colour)}});
  d["boxes"] = boxes;
  Json objects = Json::array();
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    objects.push_back({{"label", o.label}, {"radius", o.radius}, {"height", o.height}, {"colour", rgb(o.colour)},
                       {"id_colour", rgb(replayIdColour(i))}});
  }
  d["objects"] = objects;
  Json goals = Json::array();
  for (const auto& g : scene_.goals)
    goals.push_back({{"centre", {g.centre.x(), g.centre.y()}}, {"radius", g.radius}, {"colour", rgb(g.colour)}});
  d["goals"] = goals;
  d["camera"] = {{"azimuth_deg", scene_.camera.azimuth_deg},
                 {"elevation_deg", scene_.camera.elevation_deg},
                 {"distance", scene_.camera.distance},
                 {"fov_y_deg", scene_.camera.fov_y_deg}};
  // robot: each visual of each link, meshes once per file and scale
  Json meshes = Json::array(), parts = Json::array();
  std::map<std::pair<std::string, std::string>, int> mesh_index;
  for (std::size_t l = 0; l < robot_.links.size(); ++l)
    for (const robots::Geometry& g : robot_.links[l].visuals) {
      Json p = {{"link", l}, {"origin", pose(g.origin)}, {"colour", rgb(modelRgb(g.rgba))}};
      switch (g.kind) {
        case robots::GeometryKind::kMesh: {
          const auto key = std::make_pair(g.mesh_path, vec(g.mesh_scale).dump());
          auto it = mesh_index.find(key);
          if (it == mesh_index.end()) {
            it = mesh_index.emplace(key, static_cast<int>(meshes.size())).first;
            meshes.push_back(meshJson(robots::cachedMesh(g.mesh_path, g.mesh_scale)));
          }
          p["kind"] = "mesh";
          p["mesh"] = it->second;
          p["scale"] = {1, 1, 1};
          break;
        }
        case robots::GeometryKind::kBox:
          p["kind"] = "box";
          p["scale"] = vec(g.box_size);
          break;
        case robots::GeometryKind::kCylinder:
          p["kind"] = "cylinder";
          p["scale"] = {g.radius, g.radius, g.length};
          break;
        case robots::GeometryKind::kSphere:
          p["kind"] = "sphere";
          p["scale"] = {g.radius, g.radius, g.radius};
          break;
      }
      parts.push_back(p);
    }
  d["meshes"] = meshes;
  d["parts"] = parts;
  d["links"] = robot_.links.size();
  d["bodies"] = bodies;
  d["frames"] = times_.size();
  d["position_step"] = pos_step;
  d["times"] = base64(times_);
  d["poses"] = base64(q);
  d["frame_actions"] = base64(acts);
  d["actions"] = labels_;
  d["result"] = {{"success", result.success}, {"verdict", result.verdict}, {"columns", result.columns}, {"rows", result.rows}};

  std::string page = kPageHead;
  page += "<script>\n" + scriptSafe(readThreeJs()) + "\n</script>\n";
  page += "<script>\nconst REPLAY = " + scriptSafe(d.dump()) + ";\n</script>\n";
  page += "<script>\n" + std::string(kPageScript) + "</script>\n</body>\n</html>\n";
  return page;
}

void ReplayRecorder::write(const std::string& path, const ReplayResult& result) const {
  const std::string page = html(result);
  OutputFile out(path);
  out.write(page);
  out.commit();
}

namespace {

const char* const kPageHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>rearrange replay</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; font: 14px/1.35 sans-serif; background: #fff; color: #222; }
#view { position: absolute; inset: 0; }
#view canvas { display: block; }
#action { position: absolute; left: 10px; top: 8px; background: rgba(255,255,255,.88); padding: 4px 8px; font-weight: bold; }
#result { position: absolute; right: 10px; top: 8px; background: rgba(255,255,255,.94); padding: 6px 10px; display: none; max-height: 70%; overflow: auto; }
#result table { border-collapse: collapse; }
#result td, #result th { padding: 1px 6px; text-align: right; border-bottom: 1px solid #ddd; }
#result .ok { color: #176f2c; font-weight: bold; } #result .bad { color: #b3261e; font-weight: bold; }
#bar { position: absolute; left: 0; right: 0; bottom: 0; background: rgba(255,255,255,.9); padding: 6px 10px; display: flex; gap: 8px; align-items: center; }
#scrub { flex: 1; }
#help { color: #666; font-size: 12px; }
#error { position: absolute; left: 10px; top: 40px; color: #b3261e; }
body.bare #bar, body.bare #action, body.bare #result { display: none; }
</style>
</head>
<body>
<div id="view"></div>
<div id="action"></div>
<div id="result"></div>
<div id="error"></div>
<div id="bar">
<button id="play" title="play / pause (space)">play</button>
<input id="scrub" type="range" min="0" max="0" step="1" value="0" aria-label="timeline">
<span id="clock"></span>
<label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>5</option><option>10</option></select></label>
<button id="view3">3/4 view</button><button id="viewTop">top view</button>
<span id="help">drag: orbit &middot; right drag: pan &middot; wheel: zoom</span>
</div>
<script type="application/json" id="replay-status">{"ready":false}</script>
)HTML";

const char* const kPageScript = R"JS((function () {
'use strict';
const D = REPLAY;
const statusEl = document.getElementById('replay-status');
function publish(s) { window.replayStatus = s; statusEl.textContent = JSON.stringify(s); }
function bytes(s) { const b = atob(s); const a = new Uint8Array(b.length); for (let i = 0; i < b.length; ++i) a[i] = b.charCodeAt(i); return a.buffer; }
const params = new URLSearchParams(location.hash.slice(1));
const idMode = params.get('mode') === 'id';
if (idMode || params.has('bare')) document.body.classList.add('bare');
const times = new Float32Array(bytes(D.times));
const poses = new Int16Array(bytes(D.poses));
const frameActions = new Int16Array(bytes(D.frame_actions));
const F = times.length, NB = D.bodies, NO = D.objects.length;
const duration = F ? times[F - 1] : 0;
const W = D.table.width, H = D.table.height, S = Math.max(W, H);
function colour(c) { return new THREE.Color(c[0] / 255, c[1] / 255, c[2] / 255); }

let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: !idMode, preserveDrawingBuffer: true });
} catch (e) {
  document.getElementById('error').textContent = 'WebGL is not available: ' + e.message;
  publish({ ready: false, error: 'WebGL is not available: ' + e.message, frames: F, duration: duration, objects: NO });
  return;
}
renderer.setPixelRatio(document.body.classList.contains('bare') ? 1 : (window.devicePixelRatio || 1));
document.getElementById('view').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(idMode ? 0xffffff : 0xeef0f3);

// bodies: objects, then robot links (groups of their visuals)
const bodies = [];
for (let i = 0; i < NO; ++i) {
  const o = D.objects[i];
  const g = new THREE.CylinderGeometry(o.radius, o.radius, o.height, 48);
  g.rotateX(Math.PI / 2);
  const m = idMode ? new THREE.MeshBasicMaterial({ color: colour(o.id_colour) })
                   : new THREE.MeshLambertMaterial({ color: colour(o.colour) });
  const mesh = new THREE.Mesh(g, m);
  scene.add(mesh);
  bodies.push(mesh);
}
for (let l = 0; l < D.links; ++l) { const g = new THREE.Group(); if (!idMode) scene.add(g); bodies.push(g); }
if (!idMode) {
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a8a, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(W * 0.2, -H * 0.6, 2.5 * S);
  scene.add(sun);
  const table = new THREE.Mesh(new THREE.BoxGeometry(W, H, 0.03), new THREE.MeshLambertMaterial({ color: colour(D.table.colour) }));
  table.position.set(W / 2, H / 2, -0.015);
  scene.add(table);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(6 * S, 6 * S), new THREE.MeshLambertMaterial({ color: 0xc9ccd1 }));
  floor.position.set(W / 2, H / 2, -0.75);
  scene.add(floor);
  const legMat = new THREE.MeshLambertMaterial({ color: 0x8c7a62 });
  for (const [x, y] of [[0.04, 0.04], [W - 0.04, 0.04], [0.04, H - 0.04], [W - 0.04, H - 0.04]]) {
    const leg = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.05, 0.72), legMat);
    leg.position.set(x, y, -0.39);
    scene.add(leg);
  }
  for (const b of D.boxes) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(b.size[0], b.size[1], b.size[2]), new THREE.MeshLambertMaterial({ color: colour(b.colour) }));
    m.position.set(b.centre[0], b.centre[1], b.centre[2]);
    scene.add(m);
  }
  for (const g of D.goals) {
    const ring = new THREE.Mesh(new THREE.RingGeometry(g.radius * 0.9, g.radius * 1.04, 64), new THREE.MeshBasicMaterial({ color: colour(g.colour), side: THREE.DoubleSide }));
    ring.position.set(g.centre[0], g.centre[1], 0.001);
    scene.add(ring);
  }
  const meshes = D.meshes.map(function (m) {
    const q = new Uint16Array(bytes(m.positions));
    const p = new Float32Array(q.length);
    for (let i = 0; i < q.length; ++i) p[i] = m.min[i % 3] + q[i] * m.step[i % 3];
    let g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    g.setIndex(new THREE.BufferAttribute(new Uint32Array(bytes(m.indices)), 1));
    g = g.toNonIndexed();
    g.computeVertexNormals();
    return g;
  });
  const box = new THREE.BoxGeometry(1, 1, 1);
  const cylinder = new THREE.CylinderGeometry(1, 1, 1, 32); cylinder.rotateX(Math.PI / 2);
  const sphere = new THREE.SphereGeometry(1, 24, 16);
  for (const p of D.parts) {
    const g = p.kind === 'mesh' ? meshes[p.mesh] : p.kind === 'box' ? box : p.kind === 'cylinder' ? cylinder : sphere;
    const m = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: colour(p.colour) }));
    m.position.set(p.origin[0], p.origin[1], p.origin[2]);
    m.quaternion.set(p.origin[3], p.origin[4], p.origin[5], p.origin[6]);
    m.scale.set(p.scale[0], p.scale[1], p.scale[2]);
    bodies[NO + p.link].add(m);
  }
}

// cameras: the three-quarter view (orbit, pan, zoom) and the orthographic top view
const persp = new THREE.PerspectiveCamera(D.camera.fov_y_deg, 1, 0.01, 100 * S);
persp.up.set(0, 0, 1);
const orbit = { az: D.camera.azimuth_deg, el: D.camera.elevation_deg, dist: D.camera.distance * S,
                target: new THREE.Vector3(W / 2, H * 0.3, 0.35 * S) };  // the renderer's three-quarter camera
const top = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.01, 100 * S);
top.up.set(0, 1, 0);
const topView = { cx: W / 2, cy: H / 2, zoom: 1, bounds: [0, 0, W, H] };
let view = params.get('view') === 'top' || idMode ? 'top' : 'perspective';
function layout() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h);
  persp.aspect = w / h;
  const r = Math.PI / 180;
  persp.position.set(orbit.target.x + orbit.dist * Math.cos(orbit.el * r) * Math.cos(orbit.az * r),
                     orbit.target.y + orbit.dist * Math.cos(orbit.el * r) * Math.sin(orbit.az * r),
                     orbit.target.z + orbit.dist * Math.sin(orbit.el * r));
  persp.lookAt(orbit.target);
  persp.updateProjectionMatrix();
  // the table and a margin of 4% of its larger side, grown along one axis so pixels are square
  const m = 0.04 * S;
  let hw = (W / 2 + m) / topView.zoom, hh = (H / 2 + m) / topView.zoom;
  if (hw / hh < w / h) hw = hh * w / h; else hh = hw * h / w;
  topView.bounds = [topView.cx - hw, topView.cy - hh, topView.cx + hw, topView.cy + hh];
  top.left = -hw; top.right = hw; top.top = hh; top.bottom = -hh;
  top.position.set(topView.cx, topView.cy, 10 * S);
  top.lookAt(topView.cx, topView.cy, 0);
  top.updateProjectionMatrix();
}

let frame = 0, time = 0, playing = false, speed = 1, last = null;
function frameAt(t) {
  let lo = 0, hi = F - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (times[mid] <= t + 1e-6) lo = mid; else hi = mid - 1; }
  if (lo + 1 < F && times[lo + 1] - t < t - times[lo]) ++lo;
  return lo;
}
function actionLabel(f) {
  const a = frameActions[f];
  if (a >= 0) return a < D.actions.length ? D.actions[a] : 'action ' + a;
  return f === 0 ? 'start' : f === F - 1 ? 'end' : 'between actions';
}
const actionEl = document.getElementById('action'), resultEl = document.getElementById('result');
const scrub = document.getElementById('scrub'), clock = document.getElementById('clock'), playBtn = document.getElementById('play');
scrub.max = Math.max(0, F - 1);
function resultTable() {
  const r = D.result;
  let h = '<div class="' + (r.success ? 'ok' : 'bad') + '">' + r.verdict.replace(/&/g, '&amp;').replace(/</g, '&lt;') + '</div>';
  h += '<table><tr>' + r.columns.map(function (c) { return '<th>' + c + '</th>'; }).join('') + '</tr>';
  for (const row of r.rows) h += '<tr>' + row.map(function (c) { return '<td>' + c + '</td>'; }).join('') + '</tr>';
  return h + '</table>';
}
resultEl.innerHTML = resultTable();
function show(f) {
  if (!F) return;
  frame = f;
  const base = f * NB * 7, ps = D.position_step;
  for (let b = 0; b < NB; ++b) {
    const o = base + b * 7;
    bodies[b].position.set(poses[o] * ps, poses[o + 1] * ps, poses[o + 2] * ps);
    bodies[b].quaternion.set(poses[o + 3] / 32767, poses[o + 4] / 32767, poses[o + 5] / 32767, poses[o + 6] / 32767).normalize();
  }
  const finished = f === F - 1;
  actionEl.textContent = actionLabel(f);
  resultEl.style.display = finished && !document.body.classList.contains('bare') ? 'block' : 'none';
  scrub.value = f;
  clock.textContent = 't = ' + time.toFixed(2) + ' / ' + duration.toFixed(2) + ' s';
  publish({ ready: true, frames: F, duration: duration, fps: D.fps, objects: NO, time: time, frame: f,
            frame_time: times[f], action: actionLabel(f), finished: finished, view: view, mode: idMode ? 'id' : 'shaded',
            canvas: [renderer.domElement.width, renderer.domElement.height],
            top_bounds: view === 'top' ? topView.bounds : null, success: D.result.success, verdict: D.result.verdict });
}
function draw() { renderer.render(scene, view === 'top' ? top : persp); }
// a seek (the URL fragment's, the start) also logs the status to the console
function seek(t) { time = Math.min(Math.max(t, 0), duration); show(frameAt(time)); draw(); console.log('replay-status ' + JSON.stringify(window.replayStatus)); }
function setPlaying(p) { playing = p && F > 1; playBtn.textContent = playing ? 'pause' : 'play'; last = null; if (playing) requestAnimationFrame(tick); }
function tick(now) {
  if (!playing) return;
  if (last !== null) {
    time += (now - last) / 1000 * speed;
    if (time >= duration) { time = duration; setPlaying(false); }
    show(frameAt(time));
    draw();
  }
  last = now;
  if (playing) requestAnimationFrame(tick);
}
playBtn.onclick = function () { if (!playing && time >= duration) time = 0; setPlaying(!playing); };
scrub.oninput = function () { setPlaying(false); time = times[+scrub.value]; show(+scrub.value); draw(); };
document.getElementById('speed').onchange = function (e) { speed = +e.target.value; };
document.getElementById('view3').onclick = function () { view = 'perspective'; layout(); show(frame); draw(); };
document.getElementById('viewTop').onclick = function () { view = 'top'; layout(); show(frame); draw(); };
window.addEventListener('keydown', function (e) {
  if (e.code === 'Space') { playBtn.onclick(); e.preventDefault(); }
  else if (e.code === 'ArrowRight') { setPlaying(false); time = times[Math.min(F - 1, frame + 1)]; show(frameAt(time)); draw(); }
  else if (e.code === 'ArrowLeft') { setPlaying(false); time = times[Math.max(0, frame - 1)]; show(frameAt(time)); draw(); }
});
// mouse: left drag orbits (pans in the top view), right or shift drag pans, the wheel zooms
const el = renderer.domElement;
let drag = null;
el.addEventListener('contextmenu', function (e) { e.preventDefault(); });
el.addEventListener('pointerdown', function (e) { drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey || view === 'top' }; el.setPointerCapture(e.pointerId); });
el.addEventListener('pointerup', function () { drag = null; });
el.addEventListener('pointermove', function (e) {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag.x = e.clientX; drag.y = e.clientY;
  if (view === 'top') {
    const b = topView.bounds, k = (b[2] - b[0]) / window.innerWidth;
    topView.cx -= dx * k; topView.cy += dy * k;
  } else if (drag.pan) {
    const k = orbit.dist * 0.0015, r = Math.PI / 180;
    const right = new THREE.Vector3(-Math.sin(orbit.az * r), Math.cos(orbit.az * r), 0);
    orbit.target.addScaledVector(right, -dx * k);
    orbit.target.z += dy * k;
  } else {
    orbit.az -= dx * 0.3;
    orbit.el = Math.min(89, Math.max(1, orbit.el + dy * 0.3));
  }
  layout(); draw();
});
el.addEventListener('wheel', function (e) {
  e.preventDefault();
  const f = Math.pow(1.1, Math.sign(e.deltaY));
  if (view === 'top') topView.zoom = Math.min(50, Math.max(0.2, topView.zoom / f));
  else orbit.dist = Math.min(50 * S, Math.max(0.05 * S, orbit.dist * f));
  layout(); draw();
}, { passive: false });
window.addEventListener('resize', function () {
  layout(); show(frame); draw();
  console.log('replay-status ' + JSON.stringify(window.replayStatus));
});
window.addEventListener('hashchange', function () {
  const p = new URLSearchParams(location.hash.slice(1));
  if (p.has('t')) { setPlaying(false); seek(+p.get('t')); }
});

layout();
if (params.has('t')) seek(+params.get('t') || 0);
else { seek(0); setPlaying(!document.body.classList.contains('bare')); }
})();
)JS";

}  // namespace

}  // namespace rearrange::render
