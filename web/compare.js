// Compare: a second motion (another stored motion, or a match of the current
// frame) in the main view beside the first, on the page's timeline. Its frame
// is the page's frame plus `shift`, so that both play in step; placed at load
// so that its root at the aligned frame stands on the first figure's root
// (overlay) or beside it (offset, one figure height to the side).
import * as THREE from "/vendor/three/build/three.module.js";
import { getFrames, getJson } from "./api.js";
import { SkeletonPose } from "./pose.js";
import { Figure } from "./stage.js";

export const COMPARE_COLOR = 0xf28e2b;

export class Compare {
  constructor(scene) {
    this.scene = scene;
    this.shown = null;  // {key, shift, mode, frame, frame_count}, read by the browser test
    this.figure = null;
  }

  // Shows frames of `key` (null: none) in step with `anchorFrame` of the main
  // figure, whose points are `anchorPositions`; `height` sizes the figure.
  async show(key, shift, mode, anchorFrame, anchorPositions, height) {
    this.clear();
    if (!key) return;
    const skeleton = await getJson("/api/skeleton", { key });
    const data = await getFrames({ key }, skeleton.frame_count, skeleton.joints.length);
    const pose = new SkeletonPose(skeleton);
    this.clear();  // a show started meanwhile would have left its figure
    this.figure = new Figure(this.scene, pose.count, pose.bones, COMPARE_COLOR);
    this.figure.radius = height / 80;
    const aligned = this.clamp(anchorFrame + shift, skeleton.frame_count);
    const root = pose.compute(data, aligned)[0];
    this.offset = new THREE.Vector3(anchorPositions[0].x - root.x, 0, anchorPositions[0].z - root.z);
    if (mode === "offset") this.offset.x += height;
    this.pose = pose;
    this.data = data;
    this.shown = { key, shift, mode, frame: aligned, frame_count: skeleton.frame_count };
  }

  clamp(frame, count) {
    return Math.max(0, Math.min(count - 1, frame));
  }

  // Poses the compared figure at the main figure's `frame`.
  update(frame) {
    if (!this.figure) return;
    this.shown.frame = this.clamp(frame + this.shown.shift, this.shown.frame_count);
    this.figure.pose(this.pose.compute(this.data, this.shown.frame), this.offset);
  }

  clear() {
    if (this.figure) this.figure.dispose(this.scene);
    this.figure = null;
    this.shown = null;
  }
}
