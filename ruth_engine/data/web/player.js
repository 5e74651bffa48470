// RUTH's face and speech in the browser: three.js plays the .glb's animation, the audio
// element is the clock. Seeking is frame-accurate: the face is set to exactly t = frame / fps.
// URL parameters: ?t=SECONDS or ?frame=N seeks there on load; ?play_to=SECONDS plays from there
// with the sound and stops on that instant's frame; ?controls=0 hides the controls.
// The page tells a test (or an experiment's script) it has drawn a seek by setting
// document.body.dataset.drawn to the time drawn;
// window.ruth = {seek, play, pause, playTo, time, stimulus}.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";

const stimulus = await (await fetch("./stimulus.json")).json();
const fps = stimulus.fps;
const duration = stimulus.duration;
const canvas = document.getElementById("view");
const audio = document.getElementById("speech");
audio.src = stimulus.audio;

const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.outputColorSpace = THREE.SRGBColorSpace;
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xc8d0d8);
// RUTH's front view (ruth_engine/render/camera.py), in metres: 1 m away, 19 degrees high.
const cam = stimulus.camera;
const camera = new THREE.PerspectiveCamera(cam.fov_y_deg, 1, 0.1, 3.0);
camera.position.fromArray(cam.eye);
camera.lookAt(new THREE.Vector3().fromArray(cam.target));
// A portrait set-up after RUTH's shader: warm key above left, cool fill right, soft ambient.
const key = new THREE.DirectionalLight(0xfff0e0, 2.2);
key.position.set(-0.5, 0.55, 0.68);
const fill = new THREE.DirectionalLight(0xc8d8ff, 0.8);
fill.position.set(0.8, -0.1, 0.6);
const rim = new THREE.DirectionalLight(0xe8f0ff, 0.6);
rim.position.set(0.3, 0.5, -0.8);
scene.add(key, fill, rim, new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.1));
for (const light of [key, fill, rim]) camera.add(light);  // lights follow the camera, as RUTH's
scene.add(camera);

const gltf = await new GLTFLoader().loadAsync(stimulus.model);
scene.add(gltf.scene);
const mixer = new THREE.AnimationMixer(gltf.scene);
const clip = gltf.animations[0];
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);
action.clampWhenFinished = true;
action.play();

const seekBar = document.getElementById("seek");
const frameBox = document.getElementById("frame");
const clock = document.getElementById("clock");
const playButton = document.getElementById("play");
seekBar.max = String(duration);
frameBox.max = String(Math.max(0, Math.ceil(duration * fps) - 1));

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w * renderer.getPixelRatio() || canvas.height !== h * renderer.getPixelRatio()) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
}

function draw(t) {
  const time = Math.min(Math.max(t, 0), duration);
  mixer.setTime(time);
  resize();
  renderer.render(scene, camera);
  seekBar.value = String(time);
  frameBox.value = String(Math.min(Math.floor(time * fps + 1e-6), Number(frameBox.max)));
  clock.textContent = `${time.toFixed(3)} s / ${duration.toFixed(3)} s`;
  return time;
}

function seek(t) {
  audio.pause();
  playButton.textContent = "Play";
  const time = draw(t);
  audio.currentTime = time;
  document.body.dataset.drawn = String(time);
  return time;
}

let stopAt = null;  // {time, done}: playTo's target and its promise's resolver

function tick() {
  if (audio.paused) return;
  if (stopAt !== null && audio.currentTime >= stopAt.time) {
    const { time, done } = stopAt;
    stopAt = null;
    const played = audio.currentTime;
    done({ played, drawn: seek(Math.round(time * fps) / fps) });
    return;
  }
  draw(audio.currentTime);
  requestAnimationFrame(tick);
}

// Play with the sound from `from` until `time`, then stop on that instant's frame; resolves
// to {played: how far the sound got, drawn: the frame's time}.
function playTo(time, from = 0) {
  seek(from);
  return new Promise((done, fail) => {
    stopAt = { time, done };
    play().catch(fail);
  });
}

async function play() {
  if (audio.currentTime >= duration - 1e-3) audio.currentTime = 0;
  await audio.play();
  playButton.textContent = "Pause";
  requestAnimationFrame(tick);
}

function pause() {
  audio.pause();
  playButton.textContent = "Play";
  draw(audio.currentTime);
}

playButton.addEventListener("click", () => (audio.paused ? play() : pause()));
audio.addEventListener("ended", () => {
  playButton.textContent = "Play";
  const drawn = draw(duration);
  if (stopAt !== null) { stopAt.done({ played: duration, drawn }); stopAt = null; }
});
seekBar.addEventListener("input", () => seek(Number(seekBar.value)));
frameBox.addEventListener("change", () => seek(Number(frameBox.value) / fps));
document.getElementById("prev").addEventListener("click", () => seek((Number(frameBox.value) - 1) / fps));
document.getElementById("next").addEventListener("click", () => seek((Number(frameBox.value) + 1) / fps));
window.addEventListener("resize", () => draw(audio.paused ? Number(seekBar.value) : audio.currentTime));

window.ruth = { seek, play, pause, playTo, time: () => Number(seekBar.value), stimulus };
const params = new URLSearchParams(location.search);
if (params.get("controls") === "0") document.body.classList.add("bare");
const start = params.has("frame") ? Number(params.get("frame")) / fps : Number(params.get("t") || 0);
seek(start);
if (params.has("play_to")) {
  playTo(Number(params.get("play_to")), start).then(
    ({ played }) => { document.body.dataset.played = String(played); },
    (error) => { document.body.dataset.error = String(error); });
}
document.title = `RUTH stimulus (${duration.toFixed(2)} s)`;
