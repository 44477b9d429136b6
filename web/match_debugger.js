// The matching debugger, as UE5's Pose Search debugger shows it, as far as
// the API gives it: for the frame the matches panel searched from, the query's
// trajectory (the hips' ground positions and the facing at the default
// schema's offsets, spec/features.md section 2.2: 1/3, 2/3 and 1 s ahead) and
// each top candidate's, and the candidates' poses, all carried into the query
// character's reference frame (spec/features.md section 3) so that they stand
// where the character stands. The best match is a ghost figure, the others
// fainter. Each match's cost per feature and its continuation bias (/api/match's
// cost_parts, spec/http.md) are bars beside it (costBars).
import * as THREE from "/vendor/three/build/three.module.js";
import { getFrames, getJson } from "./api.js";
import { MotionTrack } from "./motion_track.js";
import { SkeletonPose } from "./pose.js";
import { Figure } from "./stage.js";

export const TRAJECTORY_OFFSETS_S = [1 / 3, 2 / 3, 1];
export const QUERY_COLOR = 0xffffff;
export const GHOST_COLOR = 0x6fd3ff;
const CANDIDATE_COLORS = [GHOST_COLOR, 0xc78bff, 0x9be37a];
const kCandidates = 3;

// p in the reference frame `from` -> the world, with `to` standing for `from`.
function carry(p, from, to, target = new THREE.Vector3()) {
  const [dx, dz] = [p.x - from.x, p.z - from.z];
  const l = dx * from.left.x + dz * from.left.z;
  const f = dx * from.forward.x + dz * from.forward.z;
  return target.set(to.x + l * to.left.x + f * to.forward.x, p.y, to.z + l * to.left.z + f * to.forward.z);
}

export class MatchDebugger {
  constructor(scene) {
    this.scene = scene;
    this.group = null;
    this.figures = [];
    this.motions = new Map();  // key -> Promise of {pose, data, track, frameTime}
    this.shown = [];           // [{key, frame}] drawn, read by the browser test
    this.generation = 0;
  }

  // current: {key, motion: the page's state.motion}; matches: /api/match's, best first.
  async show(current, frame, matches) {
    const generation = ++this.generation;
    const top = matches.slice(0, kCandidates);
    const loaded = await Promise.all(top.map((m) => (m.key === current.key ? current.loaded : this.load(m.key))));
    if (generation !== this.generation) return;  // a newer call won
    this.clear();
    this.group = new THREE.Group();
    const here = current.loaded;
    const reference = here.track.reference(frame);
    const floor = here.track.floor + here.height / 400;
    this.drawTrajectory(here, frame, reference, reference, floor, QUERY_COLOR);
    top.forEach((match, i) => {
      const there = loaded[i];
      const from = there.track.reference(match.frame);
      this.drawTrajectory(there, match.frame, from, reference, floor, CANDIDATE_COLORS[i]);
      const figure = new Figure(this.group, there.pose.count, there.pose.bones, CANDIDATE_COLORS[i],
                                { opacity: i === 0 ? 0.45 : 0.18 });
      figure.radius = here.height / 80;
      const points = Array.from({ length: there.pose.count }, (_, p) =>
        carry(there.track.point(match.frame, p), from, reference));
      figure.pose(points);
      this.figures.push(figure);
    });
    this.scene.add(this.group);
    this.shown = top.map((m) => ({ key: m.key, frame: m.frame }));
  }

  // The hips' path over the trajectory's horizon and a facing tick at each offset.
  drawTrajectory(motion, frame, from, to, y, color) {
    const last = Math.min(motion.track.frameCount - 1, frame + Math.round(1 / motion.frameTime));
    const path = [];
    for (let f = frame; f <= last; ++f) {
      path.push(carry(motion.track.point(f, motion.track.hips), from, to).setY(y));
    }
    const material = new THREE.LineBasicMaterial({ color });
    this.group.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(path), material));
    const ticks = [];
    for (const offset of TRAJECTORY_OFFSETS_S) {
      const g = frame + Math.round(offset / motion.frameTime);
      if (g >= motion.track.frameCount) continue;
      const at = carry(motion.track.point(g, motion.track.hips), from, to).setY(y);
      const facing = motion.track.facing(g);
      const ahead = carry(motion.track.point(g, motion.track.hips).clone()
        .add(new THREE.Vector3(facing.x, 0, facing.z).multiplyScalar(motion.height / 6)), from, to).setY(y);
      ticks.push(at, ahead);
    }
    this.group.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(ticks), material));
  }

  load(key) {
    if (!this.motions.has(key)) {
      this.motions.set(key, (async () => {
        const skeleton = await getJson("/api/skeleton", { key });
        const data = await getFrames({ key }, skeleton.frame_count, skeleton.joints.length);
        const pose = new SkeletonPose(skeleton);
        const track = new MotionTrack(pose, data, skeleton.frame_count, skeleton.frame_time);
        const box = new THREE.Box3().setFromPoints(pose.compute(data, 0));
        const size = box.getSize(new THREE.Vector3());
        return { pose, data, track, frameTime: skeleton.frame_time, height: Math.max(size.x, size.y, size.z) };
      })());
    }
    return this.motions.get(key);
  }

  clear() {
    for (const figure of this.figures) figure.dispose(this.group);
    this.figures = [];
    if (this.group) {
      this.scene.remove(this.group);
      this.group.traverse((object) => {
        if (object.geometry) object.geometry.dispose();
        if (object.material) object.material.dispose();
      });
    }
    this.group = null;
    this.shown = [];
  }
}

// Bars of a match's cost per feature and its continuation bias, as /api/match gives them
// (cost_parts: {features: [{feature, cost}], continuation_bias, total}; spec/http.md), the
// way UE5's Pose Search debugger shows a candidate's channels.
export function costBars(match) {
  const parts = match.cost_parts;
  if (!parts || !Array.isArray(parts.features)) return null;
  const bars = document.createElement("span");
  bars.className = "cost-bars";
  const total = Math.max(Math.abs(parts.total), 1e-9);
  const entries = parts.features.map((part) => [part.feature, part.cost]);
  if (parts.continuation_bias !== 0) entries.push(["continuation bias", parts.continuation_bias]);
  for (const [name, cost] of entries) {
    const bar = document.createElement("span");
    bar.style.width = `${Math.max(1, Math.round((60 * Math.abs(cost)) / total))}px`;
    if (cost < 0) bar.classList.add("negative");
    bar.title = `${name}: ${cost.toPrecision(3)}`;
    bars.append(bar);
  }
  return bars;
}
