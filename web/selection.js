// The selection view: asks /api/select which query segment continues the
// current motion at the playhead best, then shows the current motion's last
// `window` frames (blue) beside the chosen candidate's first `window` frames
// (orange), looping in step, with the DTW distance. The current motion's own
// segment at the playhead is left out unless `includeOwn` (spec/http.md).
import * as THREE from "/vendor/three/build/three.module.js";
import { getJson, getFrames } from "./api.js";
import { SkeletonPose } from "./pose.js";
import { Figure, Stage } from "./stage.js";

export class SelectionView {
  constructor(form, status, container) {
    this.form = form;
    this.status = status;
    this.container = container;
    this.stage = null;
    this.figures = [];
    this.step = 0;
    this.timer = null;
  }

  // current: {key, frame} of the page's motion and playhead.
  async run(current, queryText, mode, includeOwn = false) {
    this.status.classList.remove("error");
    this.status.textContent = "selecting...";
    try {
      const after = `${current.key}@${Math.max(1, current.frame)}`;
      const report = await getJson("/api/select", { after, query: queryText, pick: mode,
                                                      include_own: includeOwn ? 1 : 0 });
      if (report.key === null) {
        this.status.textContent = `no candidate qualified (${report.iterations} compared)`;
        return report;
      }
      const window = report.window;
      const end = Math.max(1, current.frame);
      const currentRange = [Math.max(0, end - window), end];
      const chosenRange = [report.start_frame, report.end_frame];
      const [a, b] = await Promise.all([
        this.load(current.key, currentRange, window),
        this.load(report.key, chosenRange, window),
      ]);
      this.show(a, b, window);
      this.status.textContent =
          `${current.key} frames ${currentRange[0]}:${currentRange[1]} -> ${report.key} ` +
          `frames ${report.start_frame}:${report.end_frame}  DTW distance ${report.distance.toFixed(4)}` +
          `  (${report.iterations} candidate${report.iterations === 1 ? "" : "s"}, ${report.mode})`;
      return report;
    } catch (error) {
      this.status.classList.add("error");
      this.status.textContent = error.message;
      return null;
    }
  }

  // The first `window` frames of [range) of a motion, with its skeleton.
  async load(key, range, window) {
    const skeleton = await getJson("/api/skeleton", { key });
    const all = await getFrames({ key }, skeleton.frame_count, skeleton.joints.length);
    const pose = new SkeletonPose(skeleton);
    const count = Math.max(1, Math.min(window, range[1] - range[0]));
    return { pose, all, first: range[0], count };
  }

  show(current, chosen, window) {
    if (!this.stage) this.stage = new Stage(this.container);
    for (const figure of this.figures) figure.dispose(this.stage.scene);
    this.figures = [
      new Figure(this.stage.scene, current.pose.count, current.pose.bones, 0x5b9bd5),
      new Figure(this.stage.scene, chosen.pose.count, chosen.pose.bones, 0xf28e2b),
    ];
    // Both figures start where their first frame's root is; set side by side.
    const height = this.stage.frame(current.pose.compute(current.all, current.first));
    for (const figure of this.figures) figure.radius = height / 80;
    const rootOf = (side) => side.pose.compute(side.all, side.first)[0].clone();
    const origins = [rootOf(current), rootOf(chosen)];
    const gap = new THREE.Vector3(height * 0.6, 0, 0);
    clearInterval(this.timer);
    this.step = 0;
    const draw = () => {
      [current, chosen].forEach((side, i) => {
        const frame = side.first + (this.step % side.count);
        const shift = origins[0].clone().sub(origins[i]).add(i === 0 ? gap.clone().negate() : gap);
        shift.y = 0;
        this.figures[i].pose(side.pose.compute(side.all, frame), shift);
      });
      this.stage.render();
      this.step = (this.step + 1) % window;
    };
    draw();
    this.timer = setInterval(draw, 1000 / 15);
  }
}
