// The page: the motion list, the player (3D skeleton at the motion's frame
// rate with play, pause, scrub and speed), the phase timeline, the query box,
// the selection view and the matches of the current frame. Everything comes from this server (spec/http.md).
import { getJson, getFrames } from "./api.js";
import { MatchPanel } from "./matches.js";
import { SkeletonPose } from "./pose.js";
import { QueryPanel } from "./query.js";
import { SelectionView } from "./selection.js";
import { Figure, Stage } from "./stage.js";
import { Timeline } from "./timeline.js";

const $ = (id) => document.getElementById(id);

// What the page shows; also read by the browser test (tests/web/).
const state = { motions: [], key: null, motion: null, frame: 0, time: 0, playing: true, speed: 1 };
window.mocapdbPage = state;

const stage = new Stage($("viewport"));
let figure = null;
const timeline = new Timeline($("timeline"), (seconds) => seek(seconds));
const query = new QueryPanel($("query-form"), $("query-status"), $("hits"), jump);
query.onHits = () => timeline.markHits(query.hitsOf(state.key));
const selection = new SelectionView($("select-form"), $("select-status"), $("select-view"));
const matches = new MatchPanel($("match-form"), $("match-status"), $("matches"), (key, frame) => {
  pause();
  jump(key, frame);
});
window.mocapdbMatches = matches;  // read by the browser test

function durationOf(motion) {
  return motion.frame_count * motion.frame_time;
}

function showList() {
  const filter = $("search").value.toLowerCase();
  const list = $("motions");
  list.replaceChildren();
  for (const motion of state.motions) {
    if (filter && !motion.key.toLowerCase().includes(filter)) continue;
    const li = document.createElement("li");
    li.textContent = motion.key;
    li.title = `${motion.frame_count} frames, ${motion.joint_count} joints, ` +
               `${(1 / motion.frame_time).toFixed(1)} fps, ${motion.layout}`;
    li.dataset.key = motion.key;
    if (motion.key === state.key) li.classList.add("current");
    li.addEventListener("click", () => open(motion.key));
    list.append(li);
  }
}

async function refreshList() {
  const result = await getJson("/api/motions");
  state.motions = result.motions;
  showList();
}

async function open(key, frame = 0) {
  $("status").textContent = `loading ${key}...`;
  try {
    const skeleton = await getJson("/api/skeleton", { key });
    const [data, phases] = await Promise.all([
      getFrames(key, skeleton.frame_count, skeleton.joints.length),
      getJson("/api/phases", { key }),
    ]);
    const pose = new SkeletonPose(skeleton);
    if (figure) figure.dispose(stage.scene);
    figure = new Figure(stage.scene, pose.count, pose.bones, 0xd8dde8);
    const height = stage.frame(pose.compute(data, 0));
    figure.radius = height / 80;
    state.key = key;
    state.motion = { skeleton, data, pose, frame_count: skeleton.frame_count,
                     frame_time: skeleton.frame_time, phases };
    timeline.show(phases, durationOf(state.motion));
    timeline.markHits(query.hitsOf(key));
    $("scrub").max = Math.max(0, skeleton.frame_count - 1);
    $("title").textContent = `${key}: ${skeleton.frame_count} frames at ` +
                             `${(1 / skeleton.frame_time).toFixed(1)} fps, ${skeleton.joints.length} joints`;
    $("status").textContent = "";
    showList();
    seekFrame(frame);
  } catch (error) {
    $("status").textContent = error.message;
    $("status").classList.add("error");
  }
}

function seekFrame(frame) {
  const motion = state.motion;
  if (!motion) return;
  state.frame = Math.max(0, Math.min(motion.frame_count - 1, Math.floor(frame)));
  state.time = state.frame * motion.frame_time;
  draw();
}

function seek(seconds) {
  if (state.motion) seekFrame(seconds / state.motion.frame_time);
}

function jump(key, frame) {
  if (key === state.key) {
    seekFrame(frame);
  } else {
    open(key, frame);
  }
}

function draw() {
  const motion = state.motion;
  const positions = motion.pose.compute(motion.data, state.frame);
  figure.pose(positions);
  stage.follow(positions[0]);
  stage.render();
  timeline.setTime(state.time);
  $("scrub").value = state.frame;
  $("clock").textContent = `frame ${state.frame} / ${motion.frame_count}  ` +
                           `${state.time.toFixed(2)} s`;
  document.body.dataset.frame = state.frame;
  matches.follow(state.key, state.frame);
}

// Plays at the motion's frame rate times the speed, from the wall clock.
let last = null;
function tick(now) {
  if (last !== null && state.playing && state.motion) {
    const motion = state.motion;
    const duration = durationOf(motion);
    state.time = (state.time + ((now - last) / 1000) * state.speed) % duration;
    const frame = Math.min(motion.frame_count - 1, Math.floor(state.time / motion.frame_time));
    if (frame !== state.frame) {
      state.frame = frame;
      draw();
    }
  }
  last = now;
  requestAnimationFrame(tick);
}

function pause() {
  state.playing = false;
  $("play").textContent = "Play";
}

$("play").addEventListener("click", () => {
  state.playing = !state.playing;
  $("play").textContent = state.playing ? "Pause" : "Play";
});
$("scrub").addEventListener("input", (event) => {
  pause();
  seekFrame(Number(event.target.value));
});
$("speed").addEventListener("change", (event) => { state.speed = Number(event.target.value); });
$("search").addEventListener("input", showList);
$("reload").addEventListener("click", refreshList);
$("select-form").addEventListener("submit", (event) => {
  event.preventDefault();
  if (!state.key) return;
  selection.run({ key: state.key, frame: state.frame }, $("select-query").value, $("select-mode").value);
});

await refreshList();
const first = new URLSearchParams(location.search).get("key") || state.motions[0]?.key;
if (first) await open(first);
state.ready = true;
requestAnimationFrame(tick);
