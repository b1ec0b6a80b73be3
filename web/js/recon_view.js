// The 3D view of one mission: point cloud, object outline, true and estimated trajectories,
// NBVs and the vehicle, with orbit controls. World frame is z-up. Renders on demand (a frame
// after each change or camera move), not in a loop, so an idle page costs no CPU.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { cloudColours } from './colours.js';
import { objectOutline } from './outline.js';

export const COLOURS = {
  background: 0x11151c,
  outline: 0x8a96a8,
  trueTrajectory: 0x3ddc84,
  estTrajectory: 0xff9f43,
  nbv: 0xe056fd,
  nbvLatest: 0xff4d6d,
  vehicle: 0xffffff,
  mesh: 0xb8c2cf,
};

export class ReconView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(COLOURS.background);
    container.append(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(9, -9, 7);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 2);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());

    const grid = new THREE.GridHelper(12, 12, 0x2f3a4a, 0x222a36);
    grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; the ground is x-y.
    this.scene.add(grid, new THREE.AxesHelper(1));

    // The three models, one shown at a time (setModel): SLAM's sparse map, the dense model's
    // points and its mesh (lit, so the only objects the lights affect).
    this.cloud = new THREE.Points(new THREE.BufferGeometry(),
      new THREE.PointsMaterial({ size: 3, sizeAttenuation: false, vertexColors: true }));
    this.denseCloud = new THREE.Points(new THREE.BufferGeometry(),
      new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: true }));
    this.mesh = new THREE.Mesh(new THREE.BufferGeometry(),
      new THREE.MeshLambertMaterial({ color: COLOURS.mesh, side: THREE.DoubleSide }));
    this.denseCloud.visible = false;
    this.mesh.visible = false;
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(6, -4, 9);
    this.scene.add(this.denseCloud, this.mesh, sun, new THREE.HemisphereLight(0xdde6f0, 0x3a3228, 1.2));
    this.outline = this.#lines(COLOURS.outline);
    this.trueTrajectory = this.#polyline(COLOURS.trueTrajectory);
    this.estTrajectory = this.#polyline(COLOURS.estTrajectory);
    this.nbvs = new THREE.Group();
    this.vehicle = this.#vehicleMarker();
    this.vehicle.visible = false;
    this.scene.add(this.cloud, this.outline, this.trueTrajectory, this.estTrajectory, this.nbvs, this.vehicle);

    this.colourMode = 'height';
    this.model = 'sparse';
    this.cloudData = null;
    this.denseData = null;
    this.pointCount = 0;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  #lines(colour) {
    return new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colour }));
  }

  #polyline(colour) {
    return new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colour }));
  }

  #vehicleMarker() {
    const group = new THREE.Group();
    group.add(new THREE.Mesh(new THREE.SphereGeometry(0.15, 16, 12),
      new THREE.MeshBasicMaterial({ color: COLOURS.vehicle })));
    // Body axes (FLU): forward red, left green, up blue.
    const axes = new THREE.AxesHelper(0.6);
    group.add(axes);
    return group;
  }

  resize() {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(width, height, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.pending) return;
    this.pending = requestAnimationFrame(() => {
      this.pending = 0;
      this.renderer.render(this.scene, this.camera);
    });
  }

  /** cloud: {count, positions, observations} from parsePly. */
  setCloud(cloud) {
    this.cloudData = cloud;
    this.pointCount = cloud.count;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(cloud.positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(cloudColours(cloud, this.colourMode), 3));
    this.cloud.geometry.dispose();
    this.cloud.geometry = geometry;
    this.render();
  }

  /** cloud: parsePly of dense_cloud.ply (coloured by height: it has no observations). */
  setDenseCloud(cloud) {
    this.denseData = cloud;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(cloud.positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(cloudColours(cloud, 'height'), 3));
    this.denseCloud.geometry.dispose();
    this.denseCloud.geometry = geometry;
    this.render();
  }

  /** mesh: parsePly of mesh.ply (positions, normals, triangle indices). */
  setMesh(mesh) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
    if (mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
    geometry.setIndex(new THREE.BufferAttribute(mesh.indices || new Uint32Array(0), 1));
    if (!mesh.normals) geometry.computeVertexNormals();
    this.mesh.geometry.dispose();
    this.mesh.geometry = geometry;
    this.render();
  }

  /** model: 'sparse' | 'dense' | 'mesh', the one shown. */
  setModel(model) {
    this.model = model;
    this.cloud.visible = model === 'sparse';
    this.denseCloud.visible = model === 'dense';
    this.mesh.visible = model === 'mesh';
    this.render();
  }

  setColourMode(mode) {
    this.colourMode = mode;
    if (this.cloudData) this.setCloud(this.cloudData);
  }

  setPointSize(pixels) {
    this.cloud.material.size = pixels;
    this.denseCloud.material.size = Math.max(1, pixels - 1);
    this.render();
  }

  setObject(object) {
    const { vertices } = objectOutline(object);
    this.#setPositions(this.outline, vertices);
    const top = vertices.reduce((m, v, i) => (i % 3 === 2 ? Math.max(m, v) : m), 0);
    if (top > 0) {
      this.controls.target.set(0, 0, top / 2);
      this.controls.update();
    }
  }

  /** which: 'true' | 'est'; points: [{x, y, z}]. */
  setTrajectory(which, points) {
    const flat = new Float32Array(points.length * 3);
    points.forEach((p, i) => { flat[3 * i] = p.x; flat[3 * i + 1] = p.y; flat[3 * i + 2] = p.z; });
    this.#setPositions(which === 'true' ? this.trueTrajectory : this.estTrajectory, flat);
  }

  setTrajectoryVisible(which, visible) {
    (which === 'true' ? this.trueTrajectory : this.estTrajectory).visible = visible;
    this.render();
  }

  /** views: [{round, position_m, yaw_deg, pitch_deg}]; the latest round is drawn brighter. */
  setNbvs(views) {
    this.nbvs.clear();
    if (views.length === 0) { this.render(); return; }
    const latest = Math.max(...views.map((v) => v.round || 0));
    const buckets = { old: [], latest: [] };
    for (const view of views) {
      const p = view.position_m || {};
      const yaw = ((view.yaw_deg || 0) * Math.PI) / 180;
      const pitch = ((view.pitch_deg || 0) * Math.PI) / 180; // positive looks down
      const d = [Math.cos(pitch) * Math.cos(yaw), Math.cos(pitch) * Math.sin(yaw), -Math.sin(pitch)];
      const [x, y, z] = [p.x || 0, p.y || 0, p.z || 0];
      (view.round === latest ? buckets.latest : buckets.old).push(x, y, z, x + 0.5 * d[0], y + 0.5 * d[1], z + 0.5 * d[2]);
    }
    for (const [key, colour] of [['old', COLOURS.nbv], ['latest', COLOURS.nbvLatest]]) {
      if (buckets[key].length === 0) continue;
      const rays = this.#lines(colour);
      this.#setPositions(rays, buckets[key]);
      const heads = new THREE.Points(new THREE.BufferGeometry(),
        new THREE.PointsMaterial({ color: colour, size: 5, sizeAttenuation: false }));
      this.#setPositions(heads, buckets[key].filter((_, i) => i % 6 < 3));
      this.nbvs.add(rays, heads);
    }
    this.render();
  }

  /** pose: proto Pose {position_m, orientation} or null to hide. */
  setVehicle(pose) {
    if (!pose) { this.vehicle.visible = false; this.render(); return; }
    const p = pose.position_m || {};
    const q = pose.orientation || {};
    this.vehicle.position.set(p.x || 0, p.y || 0, p.z || 0);
    this.vehicle.quaternion.set(q.x || 0, q.y || 0, q.z || 0, q.w ?? 1);
    this.vehicle.visible = true;
    this.render();
  }

  #setPositions(object, vertices) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(vertices), 3));
    object.geometry.dispose();
    object.geometry = geometry;
    this.render();
  }
}
