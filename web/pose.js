// Forward kinematics of one frame, the rule of format/kinematics.h: a joint's
// local translation is its OFFSET, with the root's position channels replacing
// the OFFSET on their axes; global rotation = parent's * local; End Sites hang
// from their joint. Only the root's position channels are streamed (spec/http.md),
// so other translated joints keep their OFFSET.
import * as THREE from "/vendor/three/build/three.module.js";

const AXES = { Xposition: "x", Yposition: "y", Zposition: "z" };

export class SkeletonPose {
  constructor(skeleton) {
    this.joints = skeleton.joints;
    this.endSites = skeleton.end_sites;
    this.count = this.joints.length + this.endSites.length;
    // Bones as [child, parent] point indices; End Sites follow the joints.
    this.bones = [];
    this.joints.forEach((joint, j) => { if (joint.parent >= 0) this.bones.push([j, joint.parent]); });
    this.endSites.forEach((site, s) => this.bones.push([this.joints.length + s, site.parent]));
    this.positions = Array.from({ length: this.count }, () => new THREE.Vector3());
    this.rotations = this.joints.map(() => new THREE.Quaternion());
    this._local = new THREE.Quaternion();
    this._offset = new THREE.Vector3();
  }

  // Fills this.positions from frame `frame` of `data` (api.js getFrames).
  compute(data, frame) {
    const base = frame * data.floatsPerFrame;
    const f = data.frames;
    this.joints.forEach((joint, j) => {
      const q = base + 3 + 4 * j;
      this._local.set(f[q + 1], f[q + 2], f[q + 3], f[q]);  // stored w, x, y, z
      this._offset.fromArray(joint.offset);
      if (j === 0) {
        joint.channels.forEach((channel) => {
          const axis = AXES[channel];
          if (axis) this._offset[axis] = f[base + "xyz".indexOf(axis)];
        });
      }
      if (joint.parent < 0) {
        this.rotations[j].copy(this._local);
        this.positions[j].copy(this._offset);
      } else {
        const parentRotation = this.rotations[joint.parent];
        this.positions[j].copy(this._offset).applyQuaternion(parentRotation)
            .add(this.positions[joint.parent]);
        this.rotations[j].copy(parentRotation).multiply(this._local);
      }
    });
    this.endSites.forEach((site, s) => {
      this.positions[this.joints.length + s].fromArray(site.offset)
          .applyQuaternion(this.rotations[site.parent]).add(this.positions[site.parent]);
    });
    return this.positions;
  }
}
