// A three.js scene for skeletons: a ground grid, lights, an orbit camera
// (OrbitControls from Debian's libjs-three) that can follow the figure or stay
// where it is put, and figures whose bones are capsule-like cylinders between
// joint spheres, found under the pointer by raycasting. Renders on demand.
import * as THREE from "/vendor/three/build/three.module.js";
import { OrbitControls } from "/vendor/three/examples/jsm/controls/OrbitControls.js";

export const BACKGROUND = 0x1d2230;

export class Figure {
  // options.opacity below 1 draws a ghost (see-through, not hiding the figure behind).
  constructor(scene, pointCount, bones, color, options = {}) {
    this.bones = bones;
    this.group = new THREE.Group();
    const opacity = options.opacity ?? 1;
    const material = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity,
                                                      depthWrite: opacity === 1 });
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

const raycaster = new THREE.Raycaster();

// A ground grid of `divisions` cells of `cell` a side, centred on the origin,
// its lines cut at every crossing: Chromium's software GL (SwiftShader) drops a
// whole line when one end is behind the camera, so long lines would vanish
// under the figure's feet.
function groundGrid(cell, divisions, centerColor, color) {
  const half = (cell * divisions) / 2;
  const points = [];
  const colors = [];
  const [center, other] = [new THREE.Color(centerColor), new THREE.Color(color)];
  for (let i = 0; i <= divisions; ++i) {
    const along = -half + i * cell;
    const tint = i === divisions / 2 ? center : other;
    for (let j = 0; j < divisions; ++j) {
      const a = -half + j * cell;
      points.push(along, 0, a, along, 0, a + cell, a, 0, along, a + cell, 0, along);
      for (let k = 0; k < 4; ++k) colors.push(tint.r, tint.g, tint.b);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.Float32BufferAttribute(points, 3));
  geometry.setAttribute("color", new THREE.Float32BufferAttribute(colors, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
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
    this.following = true;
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

  // Puts the grid at height `floor` (the lowest point, default this frame's)
  // and the camera in front of the figure, from the bounding box of
  // `positions` (one frame's points).
  frame(positions, floor = null) {
    const box = new THREE.Box3().setFromPoints(positions);
    const size = box.getSize(new THREE.Vector3());
    const height = Math.max(size.y, size.x, size.z, 1e-3);
    const center = box.getCenter(new THREE.Vector3());
    if (this.grid) this.scene.remove(this.grid);
    this.gridCell = height / 2;
    this.grid = groundGrid(this.gridCell, 48, 0x8a93b0, 0x4a5470);
    this.grid.position.set(center.x, floor ?? box.min.y, center.z);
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

  // While following, keeps the camera on a walking figure: moves camera and
  // target by the ground-plane motion of `point` (the root) since the last
  // call, and the grid by whole cells, so that it looks fixed to the ground.
  // Not following, the camera stays where the orbit controls put it.
  follow(point) {
    if (!this.followed || !this.following) return;
    const delta = new THREE.Vector3(point.x - this.followed.x, 0, point.z - this.followed.z);
    this.followed.copy(point);
    this.camera.position.add(delta);
    this.controls.target.add(delta);
    this.controls.update();
    const cell = this.gridCell;
    this.grid.position.x = Math.round(point.x / cell) * cell;
    this.grid.position.z = Math.round(point.z / cell) * cell;
  }

  setFollowing(following, point) {
    this.following = following;
    if (following && this.followed) this.followed.copy(point);
  }

  // The index of the first of `meshes` under the client point (x, y), or -1.
  pick(x, y, meshes) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1,
                                  -((y - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, this.camera);
    const hits = raycaster.intersectObjects(meshes);
    return hits.length ? meshes.indexOf(hits[0].object) : -1;
  }

  // The client coordinates of a world point (for the test hooks and labels).
  toClient(point) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const p = point.clone().project(this.camera);
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
