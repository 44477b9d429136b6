// A three.js scene for skeletons: a ground grid, lights, an orbit camera
// (OrbitControls from Debian's libjs-three) and figures whose bones are
// capsule-like cylinders between joint spheres. Renders on demand.
import * as THREE from "/vendor/three/build/three.module.js";
import { OrbitControls } from "/vendor/three/examples/jsm/controls/OrbitControls.js";

export const BACKGROUND = 0x1d2230;

export class Figure {
  constructor(scene, pointCount, bones, color) {
    this.bones = bones;
    this.group = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color });
    this.cylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 8);
    this.cylinder.translate(0, 0.5, 0);
    this.sphere = new THREE.SphereBufferGeometry(1, 10, 8);
    const addMesh = (geometry) => {
      const mesh = new THREE.Mesh(geometry, material);
      this.group.add(mesh);
      return mesh;
    };
    this.boneMeshes = bones.map(() => addMesh(this.cylinder));
    this.jointMeshes = Array.from({ length: pointCount }, () => addMesh(this.sphere));
    this.radius = 1;
    this._up = new THREE.Vector3(0, 1, 0);
    this._direction = new THREE.Vector3();
    scene.add(this.group);
  }

  // Places the bones between `positions` (SkeletonPose.compute), shifted by `shift`.
  pose(positions, shift = new THREE.Vector3()) {
    this.group.position.copy(shift);
    this.jointMeshes.forEach((mesh, i) => {
      mesh.position.copy(positions[i]);
      mesh.scale.setScalar(this.radius * 1.5);
    });
    this.bones.forEach(([child, parent], b) => {
      const mesh = this.boneMeshes[b];
      this._direction.subVectors(positions[child], positions[parent]);
      const length = this._direction.length();
      mesh.position.copy(positions[parent]);
      if (length > 0) mesh.quaternion.setFromUnitVectors(this._up, this._direction.divideScalar(length));
      mesh.scale.set(this.radius, Math.max(length, 1e-6), this.radius);
    });
  }

  dispose(scene) {
    scene.remove(this.group);
    this.cylinder.dispose();
    this.sphere.dispose();
  }
}

export class Stage {
  constructor(container) {
    this.container = container;
    // preserveDrawingBuffer keeps the last frame readable (screenshots, tests).
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(BACKGROUND);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444455, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 1e6);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.grid = null;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  // Puts the grid under the figure's feet and the camera in front of it, from
  // the bounding box of `positions` (one frame's points).
  frame(positions) {
    const box = new THREE.Box3().setFromPoints(positions);
    const size = box.getSize(new THREE.Vector3());
    const height = Math.max(size.y, size.x, size.z, 1e-3);
    const center = box.getCenter(new THREE.Vector3());
    if (this.grid) this.scene.remove(this.grid);
    this.gridCell = height / 2;
    this.grid = new THREE.GridHelper(this.gridCell * 24, 24, 0x6a7390, 0x3a4052);
    this.grid.position.set(center.x, box.min.y, center.z);
    this.scene.add(this.grid);
    this.followed = positions[0].clone();
    this.camera.near = height / 100;
    this.camera.far = height * 200;
    this.camera.position.set(center.x + height * 0.9, center.y + height * 0.45, center.z + height * 1.7);
    this.controls.target.copy(center);
    this.controls.update();
    this.camera.updateProjectionMatrix();
    return height;
  }

  // Keeps the camera on a walking figure: moves camera and target by the
  // ground-plane motion of `point` (the root) since the last call, and the grid
  // by whole cells, so that it looks fixed to the ground.
  follow(point) {
    if (!this.followed) return;
    const delta = new THREE.Vector3(point.x - this.followed.x, 0, point.z - this.followed.z);
    this.followed.copy(point);
    this.camera.position.add(delta);
    this.controls.target.add(delta);
    this.controls.update();
    const cell = this.gridCell;
    this.grid.position.x = Math.round(point.x / cell) * cell;
    this.grid.position.z = Math.round(point.z / cell) * cell;
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
