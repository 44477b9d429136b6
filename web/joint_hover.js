// Joint names on hover: the joint sphere under the pointer (a raycast into
// the main figure) names itself in a label beside the pointer.

export class JointHover {
  // figureOf() gives the figure shown (or null), namesOf() its point names.
  constructor(stage, label, figureOf, namesOf) {
    this.hovered = null;  // the name under the pointer, read by the browser test
    const canvas = stage.renderer.domElement;
    canvas.addEventListener("pointermove", (event) => {
      const figure = figureOf();
      const index = figure ? stage.pick(event.clientX, event.clientY, figure.jointMeshes) : -1;
      this.hovered = index >= 0 ? namesOf()[index] : null;
      label.hidden = this.hovered === null;
      if (this.hovered === null) return;
      const box = label.parentElement.getBoundingClientRect();
      label.textContent = this.hovered;
      label.style.left = `${event.clientX - box.left + 12}px`;
      label.style.top = `${event.clientY - box.top + 12}px`;
    });
    canvas.addEventListener("pointerleave", () => {
      this.hovered = null;
      label.hidden = true;
    });
  }
}

// The names of a SkeletonPose's points: joints, then "End Site of PARENT".
export function pointNames(skeleton) {
  return [...skeleton.joints.map((joint) => joint.name),
          ...skeleton.end_sites.map((site) => `End Site of ${skeleton.joints[site.parent].name}`)];
}
