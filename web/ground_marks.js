// What the main view draws on the floor of a motion (motion_track.js): a
// floor plane at its height, the root's trail over the whole motion, a
// footprint at every frame a foot is planted, a disc under each foot
// planted at the frame shown, and the path a path-synthesis result was asked
// to follow.
import * as THREE from "/vendor/three/build/three.module.js";

export const TRAIL_COLOR = 0x59d65f;
export const PATH_COLOR = 0xffd84d;
export const FOOT_COLORS = [0x4ea7ff, 0xff6a5c];  // left, right
const FLOOR_COLOR = 0x242a3a;

export class GroundMarks {
  constructor(scene) {
    this.scene = scene;
    this.group = null;
    this.discs = [];
    this.track = null;
  }

  // track: a MotionTrack; size: the figure's height (for the mark sizes).
  show(track, size) {
    this.dispose();
    this.track = track;
    this.group = new THREE.Group();
    const lift = size / 500;
    this.lift = lift;
    this.size = size;  // above the floor plane, so that the marks are not z-fighting it
    const floor = track.floor;
    const plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(size * 400, size * 400),
                                 new THREE.MeshBasicMaterial({ color: FLOOR_COLOR, depthWrite: false }));
    // Drawn first and leaving depth alone: the grid and the marks on it never fight it.
    plane.renderOrder = -1;
    plane.rotation.x = -Math.PI / 2;
    plane.position.y = floor - lift;
    this.group.add(plane);
    const trail = track.trail().map((p) => new THREE.Vector3(p.x, floor + lift, p.z));
    this.trail = new THREE.Line(new THREE.BufferGeometry().setFromPoints(trail),
                                new THREE.LineBasicMaterial({ color: TRAIL_COLOR }));
    this.group.add(this.trail);
    this.discs = track.feet.map((foot, side) => {
      const prints = [];
      for (let f = 0; f < track.frameCount; ++f) {
        if (foot.contact[f]) {
          const p = track.point(f, foot.joint);
          prints.push(new THREE.Vector3(p.x, floor + lift, p.z));
        }
      }
      const color = FOOT_COLORS[side];
      this.group.add(new THREE.Points(new THREE.BufferGeometry().setFromPoints(prints),
                                      new THREE.PointsMaterial({ color, size: 2, sizeAttenuation: false })));
      const disc = new THREE.Mesh(new THREE.CircleBufferGeometry(size / 14, 24),
                                  new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.8 }));
      disc.rotation.x = -Math.PI / 2;
      disc.position.y = floor + 2 * lift;
      this.group.add(disc);
      return disc;
    });
    this.scene.add(this.group);
  }

  // The requested ground path [[x, z]...] of a path-synthesis result, on the floor.
  // A ribbon, not a line: WebGL draws lines one pixel wide.
  showPath(points) {
    const y = this.track.floor + this.lift;
    const half = this.size / 80;
    const corners = [];
    for (let i = 0; i + 1 < points.length; ++i) {
      const [ax, az] = points[i];
      const [bx, bz] = points[i + 1];
      const length = Math.hypot(bx - ax, bz - az) || 1;
      const [nx, nz] = [(-(bz - az) / length) * half, ((bx - ax) / length) * half];
      corners.push(ax + nx, y, az + nz, ax - nx, y, az - nz, bx + nx, y, bz + nz,
                   ax - nx, y, az - nz, bx - nx, y, bz - nz, bx + nx, y, bz + nz);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.Float32BufferAttribute(corners, 3));
    this.group.add(new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: PATH_COLOR,
                                                                          side: THREE.DoubleSide })));
  }

  // The trail's points as [x, y, z] (a test hook).
  trailPoints() {
    const array = this.trail.geometry.attributes.position.array;
    return Array.from({ length: array.length / 3 }, (_, i) => [array[3 * i], array[3 * i + 1], array[3 * i + 2]]);
  }

  // Shows the discs of the feet planted at `frame`.
  update(frame) {
    if (!this.track) return;
    this.track.feet.forEach((foot, side) => {
      const disc = this.discs[side];
      disc.visible = foot.contact[frame] === 1;
      const p = this.track.point(frame, foot.joint);
      disc.position.x = p.x;
      disc.position.z = p.z;
    });
  }

  // The feet planted at `frame`, by role.
  plantedAt(frame) {
    return this.track ? this.track.feet.filter((foot) => foot.contact[frame]).map((foot) => foot.role) : [];
  }

  dispose() {
    if (!this.group) return;
    this.scene.remove(this.group);
    this.group.traverse((object) => {
      if (object.geometry) object.geometry.dispose();
      if (object.material) object.material.dispose();
    });
    this.group = null;
    this.track = null;
  }
}
