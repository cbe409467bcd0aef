#include "gltf/viewer.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "rig/vocab/atomic_file.h"
#include "rig/vocab/base64.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/html.h"
#include "rig/vocab/json_io.h"

namespace oris::gltf {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> read_bytes(const fs::path& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string() + ": cannot read " + what);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string read_text(const fs::path& path, const std::string& what) {
    const auto b = read_bytes(path, what);
    return {b.begin(), b.end()};
}

// Replaces every `from` in `s` by `to`.
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

std::string js_module_uri(const std::string& source) {
    return "data:text/javascript;base64," +
           base64({reinterpret_cast<const std::uint8_t*>(source.data()), source.size()});
}

// The page's script (an ES module: three.js and its loader come through the import map).
constexpr const char* kScript = R"JS(
import * as THREE from 'three';
import { GLTFLoader } from 'oris/GLTFLoader.js';
import { OrbitControls } from 'oris/OrbitControls.js';

const body = document.body;
let errors = 0;
const fail = (message) => { errors++; body.dataset.errors = String(errors); body.dataset.status = 'error: ' + message; };
const consoleError = console.error.bind(console);
console.error = (...args) => { fail(args.map(String).join(' ')); consoleError(...args); };
window.addEventListener('error', (e) => fail(e.message));
window.addEventListener('unhandledrejection', (e) => fail(String(e.reason)));

const bytes = (id) => {
  const s = atob(document.getElementById(id).textContent.trim());
  const u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) u[i] = s.charCodeAt(i);
  return u.buffer;
};

const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x30343a);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 2.0);
key.position.set(-0.4, 0.55, 1.0);
scene.add(key);
const camera = new THREE.PerspectiveCamera(30, 1, 0.001, 100);
const controls = new OrbitControls(camera, renderer.domElement);
const resize = () => {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
};
window.addEventListener('resize', resize);
resize();

const audio = document.getElementById('audio');
const clock = new THREE.Clock();
const hold = /(?:^#|&)t=([0-9.]+)/.exec(location.hash);
let mixer = null, action = null, duration = 0, playing = false, started = 0;

new GLTFLoader().parse(bytes('glb'), '', (gltf) => {
  resize();
  const root = gltf.scene;
  scene.add(root);
  const meshes = [];
  root.traverse((o) => { if (o.isMesh && o.morphTargetInfluences) meshes.push(o); });
  // boxes from the rest positions (three's bounding boxes take in every morph target's extent)
  root.updateMatrixWorld(true);
  const restBox = (keep) => {
    const b = new THREE.Box3(), v = new THREE.Vector3();
    root.traverse((o) => {
      if (!o.isMesh || !keep(o)) return;
      const pos = o.geometry.attributes.position, index = o.geometry.index;
      for (let i = 0; i < index.count; ++i) b.expandByPoint(v.fromBufferAttribute(pos, index.getX(i)).applyMatrix4(o.matrixWorld));
    });
    return b;
  };
  const box = restBox(() => true);
  const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
  const fov = camera.fov * Math.PI / 180;
  camera.position.set(centre.x, centre.y, box.max.z + 0.55 * size.y / Math.tan(fov / 2));
  camera.near = size.z / 100; camera.far = 100 * (size.x + size.y + size.z);
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();

  // a slider per morph target, in the file's order
  const names = (gltf.parser.json.meshes[0].extras || {}).targetNames || [];
  const panel = document.getElementById('targets');
  names.forEach((name, i) => {
    const row = document.createElement('label');
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', min: 0, max: 1, step: 0.01, value: 0 });
    input.addEventListener('input', () => {
      if (action) { action.stop(); playing = false; audio.pause(); }
      for (const m of meshes) m.morphTargetInfluences[i] = Number(input.value);
    });
    row.append(input, ' ' + name);
    panel.appendChild(row);
  });
  document.getElementById('count').textContent = names.length + ' morph targets';

  if (gltf.animations.length > 0) {
    mixer = new THREE.AnimationMixer(root);
    action = mixer.clipAction(gltf.animations[0]);
    action.play();
    duration = gltf.animations[0].duration;
    document.getElementById('play').disabled = false;
    if (hold) mixer.setTime(Math.min(Number(hold[1]), duration));
    else mixer.setTime(0);
  }
  // the mouth's box on screen, for scripts: the lip material's vertices projected
  const lip = restBox((o) => o.material && o.material.name === 'lip');
  if (!lip.isEmpty()) {
    // in units of the canvas height from the canvas centre: the same whatever the window (the
    // field of view is vertical)
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const x of [lip.min.x, lip.max.x]) for (const y of [lip.min.y, lip.max.y]) for (const z of [lip.min.z, lip.max.z]) {
      const p = new THREE.Vector3(x, y, z).project(camera);
      const sx = p.x * camera.aspect / 2, sy = -p.y / 2;
      x0 = Math.min(x0, sx); x1 = Math.max(x1, sx); y0 = Math.min(y0, sy); y1 = Math.max(y1, sy);
    }
    body.dataset.mouth = [x0, y0, x1, y1].map((v) => v.toFixed(4)).join(' ');

  }
  renderer.render(scene, camera);
  if (!body.dataset.status.startsWith('error')) body.dataset.status = 'ready';
}, (e) => fail('glTF: ' + (e && e.message ? e.message : e)));

document.getElementById('play').addEventListener('click', () => {
  if (!action) return;
  playing = !playing;
  if (!action.isRunning()) { action.reset(); action.play(); }
  if (playing) {
    started = performance.now() / 1000 - (audio.src ? audio.currentTime : 0);
    if (audio.src) audio.play();
  } else if (audio.src) {
    audio.pause();
  }
});
audio.addEventListener('ended', () => { playing = false; });

renderer.setAnimationLoop(() => {
  const c = renderer.domElement;
  if (c.clientWidth !== view.clientWidth || c.clientHeight !== view.clientHeight) resize();
  if (mixer && playing) {
    // the audio is the clock: the face follows it, so the two stay in sync
    const t = audio.src && !audio.paused ? audio.currentTime : performance.now() / 1000 - started;
    if (t > duration && !audio.src) playing = false;
    mixer.setTime(Math.min(t, duration));
  }
  clock.getDelta();
  controls.update();
  renderer.render(scene, camera);
});
)JS";

constexpr const char* kStyle = R"CSS(
html, body { margin: 0; height: 100%; font: 13px sans-serif; background: #202226; color: #ddd; }
body { display: flex; }
#view { flex: 1; min-width: 0; height: 100vh; overflow: hidden; }
#side { width: 250px; height: 100vh; overflow-y: auto; overflow-x: hidden; padding: 8px; box-sizing: border-box; }
#side label { display: block; white-space: nowrap; }
#side input[type=range] { width: 120px; vertical-align: middle; }
audio { width: 100%; }
)CSS";

}  // namespace

std::string read_glb_json(const fs::path& glb) {
    const std::string b = jsonio::read_whole_file(glb, "the glTF binary");
    auto u32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        std::memcpy(&v, b.data() + at, 4);
        return v;
    };
    if (b.size() < 20 || u32(0) != 0x46546C67 || u32(4) != 2)
        throw InvalidInput(glb.string() + ": not a glTF 2.0 binary (.glb)");
    const std::uint32_t len = u32(12);
    if (u32(16) != 0x4E4F534A || 20 + static_cast<std::size_t>(len) > b.size())
        throw InvalidInput(glb.string() + ": the first chunk is not the JSON chunk");
    return b.substr(20, len);
}

namespace {

// j[key] when j is an object holding key, else null.
const nlohmann::json* member(const nlohmann::json& j, const char* key) {
    if (!j.is_object()) return nullptr;
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
}

}  // namespace

ViewReport read_glb_summary(const fs::path& glb) {
    ViewReport report;
    const auto j = jsonio::parse_text(read_glb_json(glb), glb.string());
    if (!j.is_object()) throw InvalidInput(glb.string() + ": the JSON chunk is not a JSON object");
    if (const auto* meshes = member(j, "meshes"); meshes && meshes->is_array() && !meshes->empty()) {
        const auto* extras = member((*meshes)[0], "extras");
        if (const auto* names = extras ? member(*extras, "targetNames") : nullptr; names && names->is_array())
            for (const auto& n : *names)
                if (n.is_string()) report.target_names.push_back(n.get<std::string>());
    }
    const auto* animations = member(j, "animations");
    report.animated = animations && animations->is_array() && !animations->empty();
    const auto* asset = member(j, "asset");
    const auto* extras = asset ? member(*asset, "extras") : nullptr;
    if (const auto* audio = extras ? member(*extras, "audio") : nullptr; audio && audio->is_string()) {
        report.audio = audio->get<std::string>();
        if (report.audio.empty() || fs::path(report.audio).has_root_path() ||
            report.audio.find('\0') != std::string::npos)
            throw InvalidInput(glb.string() + ": asset.extras.audio: expected a file name relative to the .glb");
    }
    return report;
}

ViewReport write_viewer(const fs::path& glb, const fs::path& html, const fs::path& three_dir) {
    ViewReport report = read_glb_summary(glb);
    std::string audio_uri;
    if (!report.audio.empty()) {
        const fs::path wav = glb.parent_path() / report.audio;
        audio_uri = "data:audio/wav;base64," + base64(read_bytes(wav, "the audio named in asset.extras.audio"));
    }
    const fs::path jsm = three_dir / "examples" / "jsm";
    const std::string three = read_text(three_dir / "build" / "three.module.min.js", "three.js (run web/install.sh)");
    const std::string utils = read_text(jsm / "utils" / "BufferGeometryUtils.js", "three.js BufferGeometryUtils");
    const std::string loader = replace_all(read_text(jsm / "loaders" / "GLTFLoader.js", "three.js GLTFLoader"),
                                           "'../utils/BufferGeometryUtils.js'", "'oris/BufferGeometryUtils.js'");
    const std::string orbit = read_text(jsm / "controls" / "OrbitControls.js", "three.js OrbitControls");
    nlohmann::ordered_json imports = {{"three", js_module_uri(three)},
                                      {"oris/BufferGeometryUtils.js", js_module_uri(utils)},
                                      {"oris/GLTFLoader.js", js_module_uri(loader)},
                                      {"oris/OrbitControls.js", js_module_uri(orbit)}};
    const std::string title = html_escape(glb.filename().string());
    const auto glb_bytes = read_bytes(glb, "the glTF binary");
    write_file_atomically(html, [&](std::ostream& out) {
        out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << title
            << " - oris view</title>\n<style>" << kStyle << "</style>\n"
            << "<script type=\"importmap\">" << nlohmann::ordered_json{{"imports", imports}}.dump() << "</script>\n"
            << "</head><body data-status=\"loading\" data-errors=\"0\">\n<div id=\"view\"></div>\n<div id=\"side\">"
            << "<b>" << title << "</b><br><span id=\"count\"></span><br>"
            << "<button id=\"play\" disabled>play / pause</button>\n<audio id=\"audio\" controls"
            << (audio_uri.empty() ? "" : " src=\"" + audio_uri + "\"") << "></audio>\n<div id=\"targets\"></div></div>\n"
            << "<script id=\"glb\" type=\"application/octet-stream\">" << base64(glb_bytes) << "</script>\n"
            << "<script type=\"module\">" << kScript << "</script>\n</body></html>\n";
    });
    report.bytes = std::filesystem::file_size(html);
    return report;
}

}  // namespace oris::gltf
