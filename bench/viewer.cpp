#include "cagebench/bench/viewer.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/plan_json.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/urdf_gripper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace cagebench::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string base64(const void* data, std::size_t size) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < size ? bytes[i + 1] : 0,
                        b2 = i + 2 < size ? bytes[i + 2] : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < size ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < size ? digits[n & 63] : '=';
  }
  return out;
}

// A number with 7 significant digits (enough for the screen, short in the page).
double rounded(double x) {
  if (x == 0 || !std::isfinite(x)) return 0;
  const double scale = std::pow(10.0, 6 - static_cast<int>(std::floor(std::log10(std::fabs(x)))));
  return std::round(x * scale) / scale;
}

json point_json(const Vec3& p) {
  return {rounded(p.x()), rounded(p.y()), rounded(p.z())};
}

json polyline_json(const Polyline& points) {
  json j = json::array();
  for (const Vec3& p : points) j.push_back(point_json(p));
  return j;
}

json colour_json(const render::Colour& c) {
  return {c.r, c.g, c.b, c.a};
}

json matrix_json(const Eigen::Matrix4d& m) {  // row-major
  json j = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(m(r, c));
  return j;
}

// The mesh as little-endian float32 positions and uint32 (or uint16 when it fits) indices.
json mesh_json(const SurfaceMesh& mesh, const render::Colour& colour) {
  std::vector<float> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const Vec3& p : mesh.vertices)
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(p[k]));
  json j = {{"colour", colour_json(colour)},
            {"vertices", base64(positions.data(), positions.size() * sizeof(float))}};
  if (mesh.vertices.size() < 65536) {
    std::vector<std::uint16_t> indices;
    for (const auto& f : mesh.faces)
      for (int v : f) indices.push_back(static_cast<std::uint16_t>(v));
    j["index_bytes"] = 2;
    j["faces"] = base64(indices.data(), indices.size() * sizeof(std::uint16_t));
  } else {
    std::vector<std::uint32_t> indices;
    for (const auto& f : mesh.faces)
      for (int v : f) indices.push_back(static_cast<std::uint32_t>(v));
    j["index_bytes"] = 4;
    j["faces"] = base64(indices.data(), indices.size() * sizeof(std::uint32_t));
  }
  return j;
}

bool same_colour(const render::Colour& a, const render::Colour& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

// What the page draws of one scene, with the layer each part belongs to.
json scene_json(const ViewerScene& scene) {
  const render::RenderScene& d = scene.drawing;
  json j = {{"name", scene.name},
            {"figures", scene.figures},
            {"headline", scene.headline},
            {"note", scene.note}};
  j["object"] = d.object.vertices.empty() ? json() : mesh_json(d.object, d.object_colour);
  json copies = json::array();
  for (const render::ObjectCopy& c : d.copies) {
    json m = json::array();
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) m.push_back(c.motion.matrix()(r, k));
    copies.push_back({{"matrix", m}, {"colour", colour_json(c.colour)}});
  }
  j["copies"] = copies;
  json paths = json::array();
  for (const render::PathDrawing& p : d.paths)
    paths.push_back(
        {{"layer", same_colour(p.colour, render::palette::escape_path) ? "escape" : "features"},
         {"points", polyline_json(p.points)},
         {"colour", colour_json(p.colour)},
         {"mark_ends", p.mark_ends}});
  j["paths"] = paths;
  json loops = json::array();
  for (const render::LoopDrawing& l : d.loops) {
    json tools = json::array();
    for (const Polyline& t : l.loop.tools) tools.push_back(polyline_json(t));
    loops.push_back({{"tools", tools},
                     {"tool_colour", colour_json(l.tool_colour)},
                     {"gap_colour", colour_json(l.gap_colour)}});
  }
  j["loops"] = loops;
  json boxes = json::array();
  for (const render::ColouredBox& b : d.boxes) {
    json rotation = json::array();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rotation.push_back(rounded(b.box.rotation(r, c)));
    boxes.push_back({{"center", point_json(b.box.center)},
                     {"half_extents", point_json(b.box.half_extents)},
                     {"rotation", rotation},
                     {"colour", colour_json(b.colour)}});
  }
  j["boxes"] = boxes;
  json meshes = json::array();  // a gripper's visual meshes, in world coordinates
  for (const render::ColouredMesh& m : d.meshes) meshes.push_back(mesh_json(m.mesh, m.colour));
  j["meshes"] = meshes;
  const bool drawable = !d.object.vertices.empty() || !d.paths.empty() || !d.loops.empty() ||
                        !d.boxes.empty() || !d.meshes.empty();
  if (drawable) {
    render::RenderOptions options;  // the result images' size, one view
    render::RenderScene framed = d;
    framed.caption.clear();  // the page shows the figures beside the view
    const render::ViewCamera camera = render::scene_cameras(framed, options).front();
    j["camera"] = {{"view", matrix_json(camera.view)},
                   {"projection", matrix_json(camera.projection)},
                   {"width", camera.width},
                   {"height", camera.height}};
  }
  return j;
}

// A gripper pose of a synthesis result: {"position": [x,y,z], "rotation": [[row] x 3], "phi"}.
GripperPose pose_from_result(const JsonField& f) {
  GripperPose pose;
  const std::vector<double> p = f.member("position").numbers(3);
  pose.palm.translation() = Vec3(p[0], p[1], p[2]);
  Eigen::Matrix3d rotation;
  const JsonField rows = f.member("rotation");
  std::size_t r = 0;
  for (const JsonField& row : rows.elements()) {
    if (r >= 3) rows.fail("expected 3 rows");
    const std::vector<double> values = row.numbers(3);
    for (int c = 0; c < 3; ++c) rotation(static_cast<int>(r), c) = values[c];
    ++r;
  }
  if (r != 3) rows.fail("expected 3 rows");
  pose.palm.linear() = rotation;
  pose.phi = f.member("phi").number();
  return pose;
}

// The caption lines of a certificate's JSON (render::caption_lines).
std::vector<std::string> certificate_lines(const std::string& name, const json& certificate,
                                           const std::string& fallback_verdict) {
  render::ResultCaption caption;
  caption.object = name;
  caption.verdict = certificate.value("verdict", fallback_verdict);
  caption.theorem = certificate.value("theorem", std::string());
  auto number = [&](const char* key) -> std::optional<double> {
    if (certificate.contains(key) && certificate[key].is_number())
      return certificate[key].get<double>();
    return std::nullopt;
  };
  caption.d = number("d");
  caption.epsilon = number("epsilon");
  caption.diam_s = number("diam_S");
  caption.gap = number("gap");
  caption.gap_reach = number("gap_reach");
  return render::caption_lines(caption);
}

void add_features(ViewerScene& scene, const json& features, const std::string& file) {
  if (features.contains("necks") && features["necks"].is_array())
    for (std::size_t i = 0; i < features["necks"].size(); ++i)
      render::add_neck(scene.drawing, neck_from_json(features, file, i));
  if (features.contains("forks") && features["forks"].is_array())
    for (std::size_t i = 0; i < features["forks"].size(); ++i)
      render::add_fork(scene.drawing, fork_from_json(features, file, i));
}

void add_surface_loops(ViewerScene& scene, const json& report, const std::string& file) {
  const json& entries = report["loops"];
  bool headline_caged = false;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    if (!e.is_object() || !e.contains("loop")) continue;  // no loop found for this feature
    const Loop loop = loop_from_json(report, file, i);
    render::add_loop(scene.drawing, loop,
                     is_augmented(loop) ? render::LoopKind::kCaging : render::LoopKind::kSurface);
    if (e.contains("certificate"))
      for (const std::string& line : certificate_lines(
               scene.name + " loop " + std::to_string(i + 1), e["certificate"], "undecided")) {
        // The first caged loop's verdict, else the first loop's.
        const bool caged = line.rfind("verdict caged", 0) == 0;
        if (line.rfind("verdict", 0) == 0 &&
            (scene.headline.empty() || (caged && !headline_caged))) {
          scene.headline = "loop " + line;
          headline_caged = caged;
        }
        scene.figures.push_back(line);
      }
  }
}

// A synthesis result (`synth --json`, or one method of a suite scene's "synthesis"): the
// grippers at their poses and the caging loop.
void add_synthesis(ViewerScene& scene, const json& s, const std::string& file,
                   const std::string& gripper_path) {
  const JsonField f(s, file);
  if (s.contains("poses") && s["poses"].is_array() && !s["poses"].empty()) {
    const GripperModel model = load_gripper(gripper_path);
    const std::vector<LinkMesh> visuals = load_gripper_visuals(gripper_path);
    for (const JsonField& pose : f.member("poses").elements())
      render::add_gripper(scene.drawing, model, pose_from_result(pose), visuals);
  }
  if (s.contains("loop") && s["loop"].is_object())
    render::add_loop(scene.drawing, loop_from_json(f.member("loop")), render::LoopKind::kCaging);
  const json certificate = s.contains("certificate") ? s["certificate"] : json::object();
  const bool caged = s.value("caged", false);
  std::vector<std::string> lines =
      certificate_lines(scene.name + " cage (" + s.value("method", std::string("synthesis")) + ")",
                        certificate, caged ? "caged" : "not caged");
  for (const std::string& line : lines)
    if (line.rfind("verdict", 0) == 0) scene.headline = "cage " + line;
  scene.figures.insert(scene.figures.end(), lines.begin(), lines.end());
}

const char* kPageScript = R"JS(
(function () {
  'use strict';
  var THREE = window.exports;
  var data = JSON.parse(document.getElementById('cagebench-data').textContent);
  var params = new URLSearchParams(window.location.search);
  var renderCamera = params.get('camera') === 'render';
  var errors = 0;
  window.addEventListener('error', function () { errors++; status(); });
  function status() {
    var s = document.getElementById('status');
    s.dataset.errors = String(errors);
    s.dataset.ready = 'true';
  }
  function decode(b64, bytes) {
    var bin = atob(b64), buf = new ArrayBuffer(bin.length), u8 = new Uint8Array(buf);
    for (var i = 0; i < bin.length; i++) u8[i] = bin.charCodeAt(i);
    return bytes === 2 ? new Uint16Array(buf) : bytes === 4 ? new Uint32Array(buf) : new Float32Array(buf);
  }
  function colour(c) { return new THREE.Color().setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace); }
  var radius = 1e-3;  // of the tubes drawn for lines: set per scene to about 1.5 pixels
  function vec(p) { return new THREE.Vector3(p[0], p[1], p[2]); }
  function tubeOf(points, c) {
    var path = new THREE.CurvePath();
    for (var i = 1; i < points.length; i++) path.add(new THREE.LineCurve3(vec(points[i - 1]), vec(points[i])));
    var g = new THREE.TubeGeometry(path, Math.max(1, points.length - 1), radius, 6, false);
    // Drawn opaque, then again half transparent after the translucent surfaces (which write no
    // depth), as the off-screen renderer does: lines inside a hand or the object keep their colour.
    var group = new THREE.Group();
    group.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: colour(c) })));
    var overlay = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: colour(c), transparent: true, opacity: 0.55, depthWrite: false }));
    overlay.renderOrder = 2;
    group.add(overlay);
    return group;
  }
  function lineOf(points, c, dashed) {
    if (points.length < 2) return new THREE.Group();
    if (!dashed) return tubeOf(points, c);
    var group = new THREE.Group(), a = vec(points[0]), b = vec(points[points.length - 1]);
    var n = 12;
    for (var k = 0; k < n; k += 2) {
      var p = a.clone().lerp(b, k / n), q = a.clone().lerp(b, (k + 1) / n);
      group.add(tubeOf([[p.x, p.y, p.z], [q.x, q.y, q.z]], c));
    }
    return group;
  }
  function endsOf(points, c) {
    var group = new THREE.Group();
    [points[0], points[points.length - 1]].forEach(function (p) {
      var s = new THREE.Mesh(new THREE.SphereGeometry(3 * radius, 12, 8), new THREE.MeshBasicMaterial({ color: colour(c) }));
      s.position.copy(vec(p));
      group.add(s);
    });
    return group;
  }
  function meshOf(o, c) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(o.vertices, 0), 3));
    g.setIndex(new THREE.BufferAttribute(decode(o.faces, o.index_bytes), 1));
    g.computeVertexNormals();
    var m = new THREE.MeshLambertMaterial({ color: colour(c), transparent: c[3] < 1, opacity: c[3], depthWrite: false, side: THREE.DoubleSide });
    var mesh = new THREE.Mesh(g, m);
    mesh.renderOrder = 1;
    return mesh;
  }
  var layers = ['object', 'features', 'loops', 'gaps', 'grippers', 'escape'];
  var canvas = document.getElementById('view');
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setClearColor(0xffffff, 1);
  var camera = new THREE.PerspectiveCamera();
  camera.matrixAutoUpdate = false;
  var world, groups, target = new THREE.Vector3(), eye = new THREE.Matrix4(), projection = new THREE.Matrix4();
  var spin = { yaw: 0, pitch: 0, zoom: 1 }, base = null;
  function buildScene(s) {
    world = new THREE.Scene();
    world.add(new THREE.AmbientLight(0xffffff, 1.2));
    var sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -1, 2);
    world.add(sun);
    groups = {};
    layers.forEach(function (name) { groups[name] = new THREE.Group(); world.add(groups[name]); });
    if (s.object) {
      groups.object.add(meshOf(s.object, s.object.colour));
      s.copies.forEach(function (c) {
        var copy = meshOf(s.object, c.colour), m = new THREE.Matrix4();
        m.set.apply(m, c.matrix);
        copy.matrixAutoUpdate = false;
        copy.matrix.copy(m);
        groups.escape.add(copy);
      });
    }
    if (s.camera) {  // 1.5 pixels of the image at the distance of the scene's centre
      var v0 = new THREE.Matrix4(), b0 = new THREE.Box3();
      v0.set.apply(v0, s.camera.view);
      if (s.object) {
        var tmp = new THREE.BufferGeometry();
        tmp.setAttribute('position', new THREE.BufferAttribute(decode(s.object.vertices, 0), 3));
        tmp.computeBoundingBox();
        b0.copy(tmp.boundingBox);
      }
      var c0 = b0.isEmpty() ? new THREE.Vector3() : b0.getCenter(new THREE.Vector3());
      var depth = Math.abs(c0.applyMatrix4(v0).z);
      radius = Math.max(1.5 * 2 * depth / (s.camera.projection[5] * s.camera.height), 1e-9);
    }
    s.paths.forEach(function (p) {
      if (p.points.length < 2) return;
      groups[p.layer].add(lineOf(p.points, p.colour, false));
      if (p.mark_ends) groups[p.layer].add(endsOf(p.points, p.colour));
    });
    s.loops.forEach(function (l) {
      var n = l.tools.length;
      l.tools.forEach(function (tool, i) {
        if (!tool.length) return;
        groups.loops.add(lineOf(tool, l.tool_colour, false));
        var next = l.tools[(i + 1) % n];
        if (!next.length) return;
        var a = tool[tool.length - 1], b = next[0];
        if (Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > 1e-12) groups.gaps.add(lineOf([a, b], l.gap_colour, true));
      });
    });
    s.boxes.forEach(function (b) {
      var g = new THREE.BoxGeometry(2 * b.half_extents[0], 2 * b.half_extents[1], 2 * b.half_extents[2]);
      var m = new THREE.MeshLambertMaterial({ color: colour(b.colour), transparent: b.colour[3] < 1, opacity: b.colour[3], depthWrite: b.colour[3] >= 1 });
      var box = new THREE.Mesh(g, m), r = b.rotation, t = new THREE.Matrix4();
      t.set(r[0], r[1], r[2], b.center[0], r[3], r[4], r[5], b.center[1], r[6], r[7], r[8], b.center[2], 0, 0, 0, 1);
      box.matrixAutoUpdate = false;
      box.matrix.copy(t);
      groups.grippers.add(box);
    });
    s.meshes.forEach(function (m) { groups.grippers.add(meshOf(m, m.colour)); });
    layers.forEach(function (name) {
      var box = document.getElementById('layer-' + name);
      groups[name].visible = box.checked;
      box.parentNode.style.display = groups[name].children.length ? '' : 'none';
    });
    var bounds = new THREE.Box3().setFromObject(world);
    if (!bounds.isEmpty()) bounds.getCenter(target);
    if (s.camera) {
      eye.set.apply(eye, s.camera.view);
      projection.set.apply(projection, s.camera.projection);
      base = { view: eye.clone(), projection: projection.clone() };
    }
    spin = { yaw: 0, pitch: 0, zoom: 1 };
    resize();
  }
  function resize() {
    var s = current;
    var w, h;
    if (renderCamera && s.camera) { w = s.camera.width; h = s.camera.height; }
    else { w = canvas.parentNode.clientWidth || 800; h = Math.round(w * 0.66); }
    renderer.setSize(w, h, true);
    if (base) {
      projection.copy(base.projection);
      if (!renderCamera) {  // keep the image's vertical field of view at the page's aspect
        var aspect0 = s.camera.width / s.camera.height;
        projection.elements[0] = base.projection.elements[0] * aspect0 / (w / h);
      }
    }
    draw();
  }
  function draw() {
    if (!world || !base) { renderer.clear(); status(); return; }
    var toTarget = new THREE.Matrix4().makeTranslation(target.x, target.y, target.z);
    var back = new THREE.Matrix4().makeTranslation(-target.x, -target.y, -target.z);
    var right = new THREE.Vector3(), up = new THREE.Vector3(), fwd = new THREE.Vector3();
    new THREE.Matrix4().copy(base.view).invert().extractBasis(right, up, fwd);
    var turn = new THREE.Matrix4().makeRotationAxis(up, spin.yaw).multiply(new THREE.Matrix4().makeRotationAxis(right, spin.pitch));
    var view = base.view.clone().multiply(toTarget).multiply(turn).multiply(back);
    var local = target.clone().applyMatrix4(view);
    var dolly = new THREE.Matrix4().makeTranslation(0, 0, (spin.zoom - 1) * local.z);
    view.premultiply(dolly);
    camera.matrixWorldInverse.copy(view);
    camera.matrixWorld.copy(view).invert();
    camera.projectionMatrix.copy(projection);
    camera.projectionMatrixInverse.copy(projection).invert();
    renderer.render(world, camera);
    status();
  }
  var dragging = null;
  canvas.addEventListener('pointerdown', function (e) { dragging = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', function () { dragging = null; });
  canvas.addEventListener('pointermove', function (e) {
    if (!dragging) return;
    spin.yaw -= (e.clientX - dragging.x) * 0.01;
    spin.pitch -= (e.clientY - dragging.y) * 0.01;
    dragging = { x: e.clientX, y: e.clientY };
    draw();
  });
  canvas.addEventListener('wheel', function (e) { e.preventDefault(); spin.zoom *= Math.exp(e.deltaY * 0.001); draw(); }, { passive: false });
  layers.forEach(function (name) {
    document.getElementById('layer-' + name).addEventListener('change', function (e) { if (groups) { groups[name].visible = e.target.checked; draw(); } });
  });
  var list = document.getElementById('scenes'), current = null;
  function show(i) {
    current = data.scenes[i];
    Array.prototype.forEach.call(list.children, function (li, k) { li.className = k === i ? 'current' : ''; });
    document.getElementById('scene-name').textContent = current.name;
    document.getElementById('figures').textContent = current.figures.join('\n') + (current.note ? '\n' + current.note : '');
    base = null;
    buildScene(current);
  }
  data.scenes.forEach(function (s, i) {
    var li = document.createElement('li');
    li.textContent = s.name + (s.headline ? ' \u2014 ' + s.headline : '');
    li.addEventListener('click', function () { show(i); });
    list.appendChild(li);
  });
  window.addEventListener('resize', function () { if (current) resize(); });
  var first = 0;
  data.scenes.forEach(function (s, i) { if (s.name === params.get('scene')) first = i; });
  if (renderCamera) document.body.className = 'render-camera';
  if (data.scenes.length) show(first); else status();
})();
)JS";

const char* kPageStyle = R"CSS(
body { font: 14px/1.4 sans-serif; margin: 0 1em 2em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.4em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 12px; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
#viewer { display: flex; gap: 1em; align-items: flex-start; }
#scenes { list-style: none; padding: 0; margin: 0; min-width: 14em; max-width: 22em; }
#scenes li { cursor: pointer; padding: 2px 4px; } #scenes li.current { background: #dde6ff; }
#stage { flex: 1; } #view { display: block; border: 1px solid #ccc; }
#figures { white-space: pre-wrap; font-family: monospace; font-size: 12px; }
.layers label { margin-right: 1em; }
body.render-camera { margin: 0; } body.render-camera > :not(#viewer), body.render-camera #scenes,
body.render-camera #stage > :not(#view) { display: none; }
body.render-camera #viewer { display: block; } body.render-camera #view { border: 0; }
)CSS";

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string table_html(const Table& t) {
  std::string s = "<h2>" + html_escape(t.title) + "</h2>\n<table><tr>";
  for (const auto& c : t.columns) s += "<th>" + html_escape(c) + "</th>";
  s += "</tr>\n";
  for (const auto& row : t.rows) {
    s += "<tr>";
    for (const auto& c : row) s += "<td>" + html_escape(c) + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

}  // namespace

// The scene file a suite result names, looked for as written, next to the result folder and in
// the source tree's scenes/.
std::optional<std::string> find_viewer_scene_file(const std::string& file,
                                                  const std::string& out_dir) {
  std::vector<fs::path> candidates{fs::path(file)};
  if (fs::path(file).is_relative()) {
    fs::path dir = fs::absolute(out_dir);
    for (int up = 0; up < 3 && !dir.empty(); ++up, dir = dir.parent_path())
      candidates.push_back(dir / file);
  }
  candidates.push_back(fs::path(CAGEBENCH_SOURCE_DIR) / "scenes" / fs::path(file).filename());
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return std::nullopt;
}

std::string viewer_gripper_path(const std::string& scene_file) {
  const std::string ext = std::filesystem::path(scene_file).extension().string();
  return ext == ".json" ? scene_gripper_path(load_scene(scene_file)) : default_gripper_path();
}

ViewerScene viewer_scene(const json& document, const std::string& file, const std::string& name,
                         const SurfaceMesh& object, const std::string& gripper_path) {
  if (!document.is_object()) throw InputError(file + ": expected a JSON object (a result)");
  ViewerScene scene;
  scene.name = name;
  scene.drawing.object = object;
  bool shown = false;
  // A scene file's "features" says what to find; a result's holds what was found.
  if (document.contains("features") && document["features"].is_object() &&
      (document["features"].contains("necks") || document["features"].contains("forks"))) {
    add_features(scene, document["features"], file);
    shown = true;
  }
  if (document.contains("necks") || document.contains("forks")) {
    add_features(scene, document, file);
    shown = true;
  }
  if (document.contains("loops") && document["loops"].is_object() &&
      document["loops"].contains("loops")) {
    add_surface_loops(scene, document["loops"], file);
    shown = true;
  } else if (document.contains("loops") && document["loops"].is_array()) {
    add_surface_loops(scene, document, file);
    shown = true;
  }
  if (document.contains("synthesis") && document["synthesis"].is_object() &&
      document["synthesis"].contains("methods") && document["synthesis"]["methods"].is_array()) {
    for (const json& method : document["synthesis"]["methods"])
      add_synthesis(scene, method, file, gripper_path);
    shown = true;
  } else if (document.contains("poses") && document.contains("certificate")) {
    add_synthesis(scene, document, file, gripper_path);
    shown = true;
  }
  const bool plan_output = document.contains("results") ||
                           ((document.contains("caged") && document["caged"].is_object()) ||
                            (document.contains("opened") && document["opened"].is_object()));
  if (plan_output) {
    shown = true;
    if (escape_report_key(document, file) != "" || document.contains("results")) {
      try {
        const std::vector<Motion> path = escape_path_from_json(document, file);
        if (!object.vertices.empty()) render::add_escape_path(scene.drawing, path);
        scene.figures.push_back("escape path of " + std::to_string(path.size()) + " poses");
      } catch (const InputError&) {
        scene.figures.push_back("no escape found");
      }
    }
  }
  if (!shown)
    throw InputError(file +
                     ": not a result the viewer shows (expected a suite scene result or the "
                     "JSON of necks, forks, loops, synth or plan)");
  return scene;
}

std::string viewer_page(const std::string& title, const std::vector<Table>& tables,
                        const std::vector<ViewerScene>& scenes, const std::string& three_js) {
  json data = {{"title", title}, {"scenes", json::array()}};
  for (const ViewerScene& s : scenes) data["scenes"].push_back(scene_json(s));
  std::string text = data.dump();
  // Inside <script>, "</" would end the element.
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      html_escape(title) + "</title>\n<style>" + kPageStyle + "</style>\n</head>\n<body>\n";
  page += "<h1>" + html_escape(title) + "</h1>\n";
  page +=
      "<div id=\"viewer\"><ul id=\"scenes\"></ul><div id=\"stage\">"
      "<h2 id=\"scene-name\"></h2><div class=\"layers\">";
  for (const char* layer : {"object", "features", "loops", "gaps", "grippers", "escape"})
    page += std::string("<label><input type=\"checkbox\" id=\"layer-") + layer + "\" checked> " +
            layer + "</label>";
  page +=
      "</div><canvas id=\"view\"></canvas><div id=\"figures\"></div>"
      "<div id=\"status\" data-ready=\"false\" data-errors=\"0\"></div></div></div>\n";
  page += "<p>Drag to turn the scene, scroll to zoom; the boxes switch layers on and off.</p>\n";
  for (const Table& t : tables) page += table_html(t);
  page += "<script type=\"application/json\" id=\"cagebench-data\">" + text + "</script>\n";
  page += "<script>var exports = {};</script>\n<script src=\"" + html_escape(three_js) +
          "\"></script>\n<script>" + kPageScript + "</script>\n</body>\n</html>\n";
  return page;
}

std::optional<std::string> three_js_source() {
  if (const char* env = std::getenv("CAGEBENCH_THREE_JS"); env && *env) {
    std::error_code ec;
    return fs::is_regular_file(env, ec) ? std::optional<std::string>(env) : std::nullopt;
  }
  const fs::path p = fs::path(CAGEBENCH_SOURCE_DIR) / "node_modules/three/build/three.cjs";
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

namespace {
std::string three_js_missing() {
  const char* env = std::getenv("CAGEBENCH_THREE_JS");
  const std::string looked =
      env && *env ? std::string(env)
                  : std::string(CAGEBENCH_SOURCE_DIR) + "/node_modules/three/build/three.cjs";
  return "three.js not found at " + looked + " (bash scripts/setup.sh installs it with npm ci)";
}
}  // namespace

void write_viewer(const std::string& html_path, const std::string& title,
                  const std::vector<Table>& tables, const std::vector<ViewerScene>& scenes) {
  const std::optional<std::string> three = three_js_source();
  if (!three) throw InputError(three_js_missing());
  const fs::path folder = fs::absolute(html_path).parent_path();
  const std::string page = viewer_page(title, tables, scenes, kThreeJsName);
  write_file_atomic((folder / kThreeJsName).string(), read_file(*three));
  write_file_atomic(html_path, page);
}

bool write_suite_viewer(const std::string& out_dir, const std::string& suite_name,
                        const std::vector<Table>& tables, const std::vector<json>& documents) {
  if (!three_js_source()) {
    std::cerr << "cagebench: index.html not written: " << three_js_missing() << '\n';
    return false;
  }
  std::vector<ViewerScene> scenes;
  for (const json& document : documents) {
    const std::string name = document.value("scene", std::string("scene"));
    const std::string file = document.value("file", std::string());
    SurfaceMesh object;
    std::string note, gripper_path = default_gripper_path();
    const std::optional<std::string> scene_file = find_viewer_scene_file(file, out_dir);
    if (!scene_file) {
      note = "the object is not shown: scene file " + file + " not found";
    } else {
      try {
        if (scene_file->size() > 11 &&
            scene_file->compare(scene_file->size() - 11, 11, ".suite.json") == 0) {
          // A scene defined in the suite file (inline, or one of its "objects" globs).
          const Suite suite = load_suite(*scene_file);
          const auto it = std::find_if(suite.scenes.begin(), suite.scenes.end(),
                                       [&](const Scene& sc) { return sc.name == name; });
          if (it == suite.scenes.end()) throw InputError(*scene_file + ": has no scene " + name);
          object = scene_object_mesh(*it);
          gripper_path = scene_gripper_path(*it);
        } else {
          object = load_object_argument(*scene_file, RepairRequest{}).mesh;
          gripper_path = viewer_gripper_path(*scene_file);
        }
      } catch (const std::exception& e) {
        note = std::string("the object is not shown: ") + e.what();
      }
    }
    try {
      ViewerScene scene =
          viewer_scene(document, out_dir + "/results.json", name, object, gripper_path);
      scene.note = note;
      scenes.push_back(std::move(scene));
    } catch (const InputError& e) {
      ViewerScene scene;
      scene.name = name;
      scene.drawing.object = object;
      scene.note = note.empty() ? std::string(e.what()) : note;
      scenes.push_back(std::move(scene));
    }
  }
  write_viewer(out_dir + "/index.html", suite_name.empty() ? "results" : suite_name, tables,
               scenes);
  return true;
}

}  // namespace cagebench::cli
