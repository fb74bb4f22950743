// The 3D scene: the arm built from the parameter file's geometry, the robot's end-effector
// on a link moving along the impact line (vertical, into the arm), the tissue under the
// tool and a force arrow. Poses come from the library's samples; nothing is computed here
// except placing meshes (angles positive clockwise, displacements away from the robot, as
// in docs/model.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';

// Display-only sizes [m] (the models have no such geometry): the PMLA forearm is drawn
// with the human model's default forearm, the tissue pad is 8 mm thick.
const PMLA_FOREARM = { length: 0.27, radius: 0.035 };
const PAD_THICKNESS = 0.008;
const PAD_RADIUS = 0.022;
const ARROW_M_PER_N = 0.003;
const DOWN = new THREE.Vector3(0, -1, 0);
const UP = new THREE.Vector3(0, 1, 0);
// Device pixels beyond 2 per CSS pixel are not drawn: on a high-density screen they cost
// fill time for no visible detail.
const MAX_PIXEL_RATIO = 2;
// A pose that moves nothing by this much on screen [device px] is not drawn again.
const SUBPIXEL = 0.5;
const SKIN = 0xd9a07a; const METAL = 0x9aa7b4; const ROBOT = 0xf29d2b;

function cylinderBetween(radius, length) {
  const geo = new THREE.CylinderGeometry(radius, radius, length, 32);
  geo.rotateZ(-Math.PI / 2); // along +x
  geo.translate(length / 2, 0, 0);
  return geo;
}

// One mesh of several parts [geometry, colour] that move together: one draw call instead
// of one per part (without a GPU, each draw call costs about a millisecond per frame),
// the colours as vertex colours of one material.
function rigid(material, ...parts) {
  const color = new THREE.Color();
  const geos = parts.map(([geo, hex]) => {
    color.setHex(hex);
    const n = geo.attributes.position.count;
    const rgb = new Float32Array(3 * n);
    for (let i = 0; i < n; ++i) rgb.set([color.r, color.g, color.b], 3 * i);
    geo.setAttribute('color', new THREE.BufferAttribute(rgb, 3));
    return geo;
  });
  const mesh = new THREE.Mesh(mergeGeometries(geos), material);
  for (const g of geos) g.dispose();
  return mesh;
}

// A geometry moved into place (part of a rigid mesh).
function placed(geo, { x = 0, y = 0, z = 0, rx = 0, rz = 0 }) {
  if (rx) geo.rotateX(rx);
  if (rz) geo.rotateZ(rz);
  return geo.translate(x, y, z);
}

// Force colour: blue (0 N) -> yellow -> red (at `full` N), in 64 steps: finer ones are
// not told apart on screen, and each step redraws the scene (pose()).
const COLOR_STEPS = 64;
export function forceColor(force, full, target = new THREE.Color()) {
  const u = Math.round(COLOR_STEPS * Math.max(0, Math.min(1, force / full))) / COLOR_STEPS;
  return target.setHSL(0.62 * (1 - u), 0.85, 0.5);
}

export class Scene {
  constructor(container) {
    this.container = container;
    // No multisampling and Lambert shading: without a GPU (software WebGL) the scene
    // renders at display rate only so; with them it reached 13 of 60 fps. The drawing
    // buffer is not preserved: the browser may hand it over instead of copying it.
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: false });
    this.pixelRatio = Math.min(MAX_PIXEL_RATIO, window.devicePixelRatio || 1);
    this.scale = 1;  // the render scale (pacing.js), times the pixel ratio
    this.renderer.setPixelRatio(this.pixelRatio);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x20262e);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.005, 20);
    this.camera.position.set(0.45, 0.25, 0.95);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.12, -0.05, 0);
    this.controls.update();
    this.dirty = true;  // render() draws only after a change
    this.look = new Float64Array(7);  // the pose as seen on screen (pose())
    this.drawnLook = new Float64Array(7).fill(NaN);  // ... when last drawn
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.scene.add(new THREE.HemisphereLight(0xdde8ff, 0x334055, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(0.5, 1, 0.8);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(1.2, 24, 0x3a4350, 0x2b323c);
    grid.position.y = -0.42;
    this.scene.add(grid);
    this.parts = new THREE.MeshLambertMaterial({ vertexColors: true });
    this.padMat = new THREE.MeshLambertMaterial({ color: 0x3060ff });
    this.arm = null;
    this.buildRobot();
    this.arrow = new THREE.ArrowHelper(new THREE.Vector3(0, -1, 0), new THREE.Vector3(), 0.05, 0xff4040, 0.02, 0.012);
    this.scene.add(this.arrow);
    this.onResize();
    window.addEventListener('resize', () => this.onResize());
  }

  onResize() {
    const w = this.container.clientWidth || 640;
    const h = this.container.clientHeight || 480;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  /** Draws at `scale` of the full resolution per axis (the canvas keeps its size). */
  setScale(scale) {
    if (scale === this.scale) return;
    this.scale = scale;
    this.renderer.setPixelRatio(this.pixelRatio * scale);
    this.onResize();
  }

  buildRobot() {
    // The tool's flat face is the mesh's origin.
    this.robot = rigid(this.parts,
      [placed(new THREE.CylinderGeometry(0.012, 0.012, 0.04, 24), { y: 0.02 }), METAL],
      [placed(new THREE.CylinderGeometry(0.03, 0.03, 0.015, 32), { y: 0.047 }), METAL],
      [placed(new THREE.BoxGeometry(0.05, 0.32, 0.05), { y: 0.215 }), ROBOT],
      [placed(new THREE.CylinderGeometry(0.045, 0.045, 0.07, 32), { y: 0.39, rx: Math.PI / 2 }), ROBOT]);
    this.scene.add(this.robot);
  }

  /** Rebuilds the arm for a model ("pmla" | "human") and its parameter values. */
  setArm(model, p) {
    if (this.arm) {
      this.scene.remove(this.arm.root);
      this.arm.root.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
    }
    const root = new THREE.Group();
    const arm = { model, root };
    const forearm = model === 'human' ? { length: p.l2, radius: p.r2 } : PMLA_FOREARM;
    const elbow = rigid(this.parts, [cylinderBetween(forearm.radius, forearm.length), SKIN],
      [new THREE.SphereGeometry(forearm.radius * 1.05, 24, 16), SKIN]);
    if (model === 'human') {
      // Shoulder at the origin, elbow at R = (-l1 cos phi0, -l1 sin phi0) (docs/model.md §4).
      const R = new THREE.Vector3(-p.l1 * Math.cos(p.phi0), -p.l1 * Math.sin(p.phi0), 0);
      const shoulder = rigid(this.parts, [placed(cylinderBetween(p.r1, p.l1), { rz: Math.atan2(R.y, R.x) }), SKIN],
        [new THREE.SphereGeometry(p.r1 * 1.1, 24, 16), SKIN]);
      elbow.position.copy(R);
      shoulder.add(elbow);
      root.add(shoulder);
      arm.shoulder = shoulder;
      arm.restY = R.y;
      arm.reach = [p.l1 + forearm.length, forearm.length]; // lever arms of phi1, phi2
    } else {
      // The PMLA: its forearm on the elbow axis (a pneumatic-damped hinge on a stand).
      root.add(rigid(this.parts, [placed(new THREE.CylinderGeometry(0.012, 0.012, 0.12, 20), { rx: Math.PI / 2 }), METAL],
        [placed(new THREE.BoxGeometry(0.06, 0.4, 0.03), { y: -0.2, z: -0.06 }), METAL]), elbow);
      arm.restY = 0;
      arm.reach = [forearm.length, 0];
    }
    // The tissue pad at the impact point (r from the elbow), on the forearm's top.
    const pad = new THREE.Mesh(new THREE.CylinderGeometry(PAD_RADIUS, PAD_RADIUS, 1, 32), this.padMat);
    const padBase = new THREE.Group();
    padBase.position.set(p.r, forearm.radius * 0.9, 0);
    padBase.add(pad);
    elbow.add(padBase);
    arm.elbow = elbow;
    arm.pad = pad;
    arm.surface = arm.restY + forearm.radius * 0.9 + PAD_THICKNESS; // pad top at rest
    arm.impactX = (model === 'human' ? -p.l1 * Math.cos(p.phi0) : 0) + p.r;
    this.arm = arm;
    this.scene.add(root);
    this.controls.target.set(arm.impactX, arm.surface - 0.05, 0);
    this.controls.update();
    this.dirty = true;
  }

  /** Poses the scene at one state {s, x, force, phi1, phi2}; `fullScale` [N] colours. */
  pose(state, fullScale) {
    const a = this.arm;
    if (!a) return;
    if (a.model === 'human') {
      a.shoulder.rotation.z = -state.phi1;
      a.elbow.rotation.z = -state.phi2;
    } else {
      a.elbow.rotation.z = -state.phi1;
    }
    const squeeze = Math.max(0, Math.min(PAD_THICKNESS * 0.9, state.x));
    a.pad.scale.y = PAD_THICKNESS - squeeze;
    a.pad.position.y = (PAD_THICKNESS - squeeze) / 2;
    forceColor(Math.max(0, state.force), fullScale, this.padMat.color);
    const tipY = a.surface - state.s;
    this.robot.position.set(a.impactX, tipY, 0);
    const f = state.force;
    const length = Math.max(0.005, Math.abs(f) * ARROW_M_PER_N);
    this.arrow.visible = Math.abs(f) > 1e-3;
    this.arrow.position.set(a.impactX, tipY + (f >= 0 ? 0.06 + Math.abs(f) * ARROW_M_PER_N : 0.06), 0.05);
    this.arrow.setDirection(f >= 0 ? DOWN : UP);
    this.arrow.setLength(length, 0.015, 0.01);
    // What the pose changes on screen: lengths [m] (converted to pixels below) and
    // exact values (the pad's 8-bit colour, the arrow's visibility and direction).
    const look = this.look;
    look[0] = tipY; look[1] = squeeze; look[2] = length;
    look[3] = state.phi1 * a.reach[0]; look[4] = state.phi2 * a.reach[1];
    look[5] = this.padMat.color.getHex(); look[6] = this.arrow.visible ? Math.sign(f) || 1 : 0;
    if (this.moved()) this.dirty = true;
  }

  // Whether the pose differs from the drawn one by SUBPIXEL or more on screen (lengths at
  // the camera's distance from its target, where the impact is), or in a colour.
  moved() {
    const h = this.renderer.domElement.height;
    const d = this.camera.position.distanceTo(this.controls.target);
    const pxPerM = h / (2 * d * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2));
    const look = this.look; const drawn = this.drawnLook;
    for (let i = 0; i < 5; ++i) if (!(Math.abs(look[i] - drawn[i]) * pxPerM < SUBPIXEL)) return true;
    return look[5] !== drawn[5] || look[6] !== drawn[6];
  }

  /** Draws the scene if it changed since the last draw; true when it drew. */
  render() {
    if (!this.dirty) return false;
    this.dirty = false;
    this.drawnLook.set(this.look);
    this.renderer.render(this.scene, this.camera);
    return true;
  }
}
