// The page: the motion list, the player (3D skeleton at the motion's frame
// rate with play, pause, scrub, speed and the keys of keys.js) on a floor with
// the root's trail and foot contacts, the phase timeline, the query box, the
// selection view, the matches of the current frame with their debugger, a
// compared second motion, and the view in the URL; synthesized results
// (`serve --result`) with their source segments, transitions and path.
// Everything comes from this server (spec/http.md).
import * as THREE from "/vendor/three/build/three.module.js";
import { getJson, getFrames } from "./api.js";
import { Compare } from "./compare.js";
import { GroundMarks } from "./ground_marks.js";
import { JointHover, pointNames } from "./joint_hover.js";
import { bindKeys, marksOf, nextMark, nextSpeed } from "./keys.js";
import { MatchDebugger } from "./match_debugger.js";
import { MatchPanel } from "./matches.js";
import { showMotions, showResultList } from "./motion_list.js";
import { MotionTrack } from "./motion_track.js";
import { SkeletonPose } from "./pose.js";
import { QueryPanel } from "./query.js";
import { SelectionView } from "./selection.js";
import { Figure, Stage } from "./stage.js";
import { Timeline } from "./timeline.js";
import { INPUTS, ViewUrl } from "./view_url.js";

const $ = (id) => document.getElementById(id);

// What the page shows; also read by the browser test (tests/web/).
// `key` is the stored motion shown, `result` the synthesized result shown (one is null).
const state = { motions: [], results: [], key: null, result: null, motion: null, frame: 0, time: 0,
                playing: true, speed: 1, follow: true };
window.mocapdbPage = state;

const url = new ViewUrl();
const stage = new Stage($("viewport"));
const ground = new GroundMarks(stage.scene);
let figure = null;
const hover = new JointHover(stage, $("joint-label"), () => figure, () => state.motion?.names ?? []);
const timeline = new Timeline($("timeline"), (seconds) => seek(seconds));
const query = new QueryPanel($("query-form"), $("query-status"), $("hits"), jump);
query.onHits = () => {
  timeline.markHits(query.hitsOf(state.key));
  url.set({ q: query.input.value });
};
const selection = new SelectionView($("select-form"), $("select-status"), $("select-view"));
const matches = new MatchPanel($("match-form"), $("match-status"), $("matches"), (key, frame) => {
  pause();
  jump(key, frame);
}, (match) => setCompare(match.key, match.frame - state.frame));
const compare = new Compare(stage.scene);
const debug = new MatchDebugger(stage.scene);
window.mocapdbDebugger = debug;  // read by the browser test
matches.onMatches = (want, found) => {
  const motion = state.motion;
  if (!$("match-debug").checked || !motion || want.key !== state.key) {
    debug.clear();
  } else {
    const loaded = { pose: motion.pose, data: motion.data, track: motion.track,
                     frameTime: motion.frame_time, height: motion.height };
    debug.show({ key: state.key, loaded }, want.frame, found).then(() => stage.render());
  }
  stage.render();
};
window.mocapdbMatches = matches;  // read by the browser test
// Test hooks: where a point of the figure is on the screen, what is under the pointer.
window.mocapdbView = {
  pointOnScreen: (index) => stage.toClient(figure.jointMeshes[index].getWorldPosition(new THREE.Vector3())),
  hovered: () => hover.hovered,
  camera: () => stage.camera.position.toArray(),
  gridHeight: () => stage.grid.position.y,
  trail: () => ground.trailPoints(),
};

function durationOf(motion) {
  return motion.frame_count * motion.frame_time;
}

function showList() {
  showMotions($("motions"), state.motions, $("search").value, state.key, open);
}

function showResults() {
  $("results-title").hidden = state.results.length === 0;
  showResultList($("results"), state.results, state.result, openResult);
}

async function refreshList() {
  const [motions, results] = await Promise.all([getJson("/api/motions"), getJson("/api/results")]);
  state.motions = motions.motions;
  state.results = results.results;
  const none = new Option("compare with...", "");
  $("compare-key").replaceChildren(none, ...state.motions.map((m) => new Option(m.key, m.key)));
  showList();
  showResults();
}

// Shows a skeleton and its frames: a stored motion ({key}) or a result ({result}).
async function show(source, skeleton, data, phases, frame) {
  const pose = new SkeletonPose(skeleton);
  if (figure) figure.dispose(stage.scene);
  figure = new Figure(stage.scene, pose.count, pose.bones, 0xd8dde8);
  const track = new MotionTrack(pose, data, skeleton.frame_count, skeleton.frame_time);
  const height = stage.frame(pose.compute(data, 0), track.floor);
  figure.radius = height / 80;
  ground.show(track, height);
  state.key = source.key ?? null;
  state.result = source.result ?? null;
  compare.clear();
  debug.clear();
  state.compare = null;
  $("compare-key").value = "";
  state.motion = { skeleton, data, pose, track, height, names: pointNames(skeleton),
                   frame_count: skeleton.frame_count, frame_time: skeleton.frame_time, phases };
  timeline.show(phases, durationOf(state.motion));
  $("scrub").max = Math.max(0, skeleton.frame_count - 1);
  $("title").textContent = `${source.key ?? source.result}: ${skeleton.frame_count} frames at ` +
                           `${(1 / skeleton.frame_time).toFixed(1)} fps, ${skeleton.joints.length} joints`;
  $("status").textContent = "";
  $("status").classList.remove("error");
  url.set({ key: state.key, result: state.result });
  const exported = new URLSearchParams(source.key ? { key: source.key } : { result: source.result });
  $("download").href = `/api/export?${exported}&format=bvh`;
  $("download-glb").href = `/api/export?${exported}&format=glb`;
  showList();
  showResults();
  seekFrame(frame);
}

async function openResult(name, frame = 0) {
  $("status").textContent = `loading ${name}...`;
  try {
    const result = state.results.find((r) => r.name === name);
    if (!result) throw new Error(`no result ${name}`);
    const skeleton = await getJson("/api/skeleton", { result: name });
    const data = await getFrames({ result: name }, skeleton.frame_count, skeleton.joints.length);
    await show({ result: name }, skeleton, data, { channels: [] }, frame);
    if (result.path) {
      ground.showPath(result.path);
      const e = result.path_error;
      $("status").textContent = `path asked (yellow) and the root's (green): error mean ${e.mean.toFixed(3)}, ` +
                                `max ${e.max.toFixed(3)}, end ${e.end.toFixed(3)}`;
      stage.render();
    }
    timeline.showSources(result, (key, sourceFrame) => {
      pause();
      open(key, sourceFrame);
    });
    $("match-status").textContent = "a synthesized result is not in the database: no matches";
    $("matches").replaceChildren();
  } catch (error) {
    $("status").textContent = error.message;
    $("status").classList.add("error");
  }
}

async function open(key, frame = 0) {
  $("status").textContent = `loading ${key}...`;
  try {
    const skeleton = await getJson("/api/skeleton", { key });
    const [data, phases] = await Promise.all([
      getFrames({ key }, skeleton.frame_count, skeleton.joints.length),
      getJson("/api/phases", { key }),
    ]);
    await show({ key }, skeleton, data, phases, frame);
    timeline.markHits(query.hitsOf(key));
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
  ground.update(state.frame);
  compare.update(state.frame);
  state.compare = compare.shown;
  state.planted = ground.plantedAt(state.frame);
  stage.follow(positions[0]);
  stage.render();
  timeline.setTime(state.time);
  $("scrub").value = state.frame;
  $("clock").textContent = `frame ${state.frame} / ${motion.frame_count}  ` +
                           `${state.time.toFixed(2)} s`;
  document.body.dataset.frame = state.frame;
  url.set({ frame: state.frame });
  if (state.key !== null) matches.follow(state.key, state.frame);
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

function setPlaying(playing) {
  state.playing = playing;
  $("play").textContent = playing ? "Pause" : "Play";
}

function pause() {
  setPlaying(false);
}

// Shows `key` (null: none) beside the current motion, its frame the page's plus `shift`.
async function setCompare(key, shift = 0) {
  const motion = state.motion;
  if (!motion) return;
  const mode = $("compare-mode").value;
  try {
    await compare.show(key, shift, mode, state.frame, motion.pose.compute(motion.data, state.frame),
                       motion.height);
  } catch (error) {
    $("status").textContent = error.message;
    $("status").classList.add("error");
  }
  $("compare-key").value = compare.shown?.key ?? "";
  timeline.showCompare(compare.shown, motion.frame_time);
  url.set({ ck: compare.shown?.key, cs: compare.shown?.shift || null,
            cm: compare.shown && mode !== "offset" ? mode : null });
  draw();
}

function setFollow(follow) {
  state.follow = follow;
  $("follow").checked = follow;
  if (state.motion) stage.setFollowing(follow, state.motion.pose.compute(state.motion.data, state.frame)[0]);
  url.set({ follow: follow ? null : 0 });
  if (state.motion) draw();
}

function changeSpeed(direction) {
  state.speed = nextSpeed([...$("speed").options].map((option) => Number(option.value)), state.speed,
                          direction);
  $("speed").value = String(state.speed);
}

bindKeys(document, {
  toggle: () => setPlaying(!state.playing),
  step: (frames) => {
    pause();
    seekFrame(state.frame + frames);
  },
  mark: (direction) => {
    if (!state.motion) return;
    pause();
    const result = state.results.find((r) => r.name === state.result);
    const frames = marksOf(state.motion, query.hitsOf(state.key), result);
    seekFrame(nextMark(frames, state.frame, direction));
  },
  home: () => seekFrame(0),
  end: () => seekFrame(state.motion ? state.motion.frame_count - 1 : 0),
  speed: changeSpeed,
  follow: () => setFollow(!state.follow),
});
$("follow").addEventListener("change", (event) => setFollow(event.target.checked));
$("match-debug").addEventListener("change", (event) => {
  url.set({ dbg: event.target.checked ? 1 : null });
  matches.shown = null;  // ask again, so that the debugger draws or clears
  matches.pump();
});
$("compare-key").addEventListener("change", (event) => setCompare(event.target.value || null));
$("compare-mode").addEventListener("change", () => {
  if (compare.shown) setCompare(compare.shown.key, compare.shown.shift);
});

$("play").addEventListener("click", () => setPlaying(!state.playing));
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
  selection.run({ key: state.key, frame: state.frame }, $("select-query").value, $("select-mode").value,
                $("select-own").checked);
});

for (const [name, id] of Object.entries(INPUTS)) {
  const input = $(id);
  if (url.get(name) !== null) input.value = url.get(name);
  input.addEventListener("change", () => url.set({ [name]: input.value }));
}

if (url.get("follow") === "0") setFollow(false);
if (url.get("cm")) $("compare-mode").value = url.get("cm");
if (url.get("dbg") === "1") $("match-debug").checked = true;

// A shared view opens paused at its frame, with its query run.
await refreshList();
const frameAsked = url.get("frame") === null ? 0 : Number(url.get("frame")) || 0;
if (url.get("frame") !== null) pause();
if (url.get("q")) await query.run(url.get("q"));
const first = url.get("key") || state.motions[0]?.key;
if (url.get("result")) {
  await openResult(url.get("result"), frameAsked);
} else if (first) {
  await open(first, frameAsked);
}
if (url.get("ck") && state.motion) await setCompare(url.get("ck"), Number(url.get("cs")) || 0);
state.ready = true;
requestAnimationFrame(tick);
