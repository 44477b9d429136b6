// What the page knows about a whole motion from its own frames (forward
// kinematics of every frame, pose.js): the floor height, the root's trail and
// the frames where each foot is planted.
//
// The floor is the lowest height (y) any joint or End Site reaches over the
// motion, so that no frame goes through it. Foot contact is the rule of
// spec/evaluation.md section 2 with its default thresholds: foot j is planted
// at frame f >= 1 when its height is at most ground + 0.05 L and its
// ground-plane speed |(p(f) - p(f-1)).xz| / frame_time at most 1.0 L per
// second, where ground is the lowest height of either foot joint over the
// motion and L the mean leg length (OFFSET lengths from the foot up to, not
// including, the upper leg). The feet are found by the names of the default
// feature schema (features/feature_binding.cc); a skeleton without them has
// no contacts.
import * as THREE from "/vendor/three/build/three.module.js";

export const CONTACT_HEIGHT = 0.05;
export const CONTACT_SPEED = 1.0;

const ROLE_NAMES = {
  hips: ["Hips", "CC_Base_Hip", "Hip", "pelvis", "Pelvis", "root"],
  left_foot: ["LeftFoot", "CC_Base_L_Foot", "Foot_L", "LeftAnkle", "l_foot", "lFoot"],
  right_foot: ["RightFoot", "CC_Base_R_Foot", "Foot_R", "RightAnkle", "r_foot", "rFoot"],
  left_upleg: ["LeftUpLeg", "CC_Base_L_Thigh", "UpperLeg_L", "LeftHip", "l_thigh", "lThigh"],
  right_upleg: ["RightUpLeg", "CC_Base_R_Thigh", "UpperLeg_R", "RightHip", "r_thigh", "rThigh"],
};

// The joint index of `role` (the first name pattern found), or -1.
function jointOf(joints, role) {
  const names = joints.map((joint) => joint.name.replace(/^mixamorig:/, ""));
  for (const pattern of ROLE_NAMES[role]) {
    const at = names.indexOf(pattern);
    if (at >= 0) return at;
  }
  return -1;
}

// Thigh plus shin, or null when the foot does not hang below the upper leg.
function chainLength(joints, foot, upleg) {
  let length = 0;
  for (let j = foot; j !== upleg; j = joints[j].parent) {
    if (j < 0) return null;
    length += Math.hypot(...joints[j].offset);
  }
  return length;
}

export class MotionTrack {
  // pose: a SkeletonPose; data: api.js getFrames of frameCount frames.
  constructor(pose, data, frameCount, frameTime) {
    this.frameCount = frameCount;
    this.positions = new Float32Array(frameCount * pose.count * 3);  // every point, every frame
    this.pointCount = pose.count;
    this.floor = Infinity;
    for (let f = 0; f < frameCount; ++f) {
      pose.compute(data, f).forEach((p, i) => {
        p.toArray(this.positions, (f * pose.count + i) * 3);
        this.floor = Math.min(this.floor, p.y);
      });
    }
    if (!Number.isFinite(this.floor)) this.floor = 0;
    this.feet = this.findContacts(pose.joints, frameTime);
    this.hips = Math.max(0, jointOf(pose.joints, "hips"));
    this.uplegs = [jointOf(pose.joints, "left_upleg"), jointOf(pose.joints, "right_upleg")];
  }

  // The character's facing at `frame` as spec/features.md section 3 defines it:
  // the ground perpendicular to the hip line (+z without upper legs, or when
  // the hip line is vertical).
  facing(frame) {
    if (this.uplegs.includes(-1)) return { x: 0, z: 1 };
    const left = this.point(frame, this.uplegs[0]);
    const right = this.point(frame, this.uplegs[1]);
    const [ax, az] = [left.x - right.x, left.z - right.z];
    const length = Math.hypot(ax, az);
    return length < 1e-6 ? { x: 0, z: 1 } : { x: -az / length, z: ax / length };
  }

  // The reference frame of `frame` (spec/features.md section 3): origin under
  // the hips, forward the facing, left = (F.z, -F.x).
  reference(frame) {
    const hips = this.point(frame, this.hips);
    const forward = this.facing(frame);
    return { x: hips.x, z: hips.z, forward, left: { x: forward.z, z: -forward.x } };
  }

  point(frame, index, target = new THREE.Vector3()) {
    return target.fromArray(this.positions, (frame * this.pointCount + index) * 3);
  }

  // The root's positions over the whole motion.
  trail() {
    return Array.from({ length: this.frameCount }, (_, f) => this.point(f, 0));
  }

  // [{role, joint, contact: Uint8Array per frame}] for the two feet, or [].
  findContacts(joints, frameTime) {
    const feet = ["left", "right"].map((side) => ({
      role: `${side}_foot`, joint: jointOf(joints, `${side}_foot`), upleg: jointOf(joints, `${side}_upleg`),
    }));
    if (feet.some((foot) => foot.joint < 0 || foot.upleg < 0)) return [];
    const lengths = feet.map((foot) => chainLength(joints, foot.joint, foot.upleg));
    if (lengths.includes(null)) return [];
    const legLength = (lengths[0] + lengths[1]) / 2;
    let ground = Infinity;
    for (let f = 0; f < this.frameCount; ++f) {
      for (const foot of feet) ground = Math.min(ground, this.point(f, foot.joint).y);
    }
    const heightLimit = ground + CONTACT_HEIGHT * legLength;
    const speedLimit = CONTACT_SPEED * legLength;
    const p = new THREE.Vector3();
    const q = new THREE.Vector3();
    return feet.map((foot) => {
      const contact = new Uint8Array(this.frameCount);
      for (let f = 1; f < this.frameCount; ++f) {
        this.point(f, foot.joint, p);
        this.point(f - 1, foot.joint, q);
        const speed = Math.hypot(p.x - q.x, p.z - q.z) / frameTime;
        contact[f] = p.y <= heightLimit && speed <= speedLimit ? 1 : 0;
      }
      return { role: foot.role, joint: foot.joint, name: joints[foot.joint].name, contact };
    });
  }
}
