// The 3D scene: the arm built from the parameter file's geometry, the robot's end-effector
// on a link moving along the impact line (vertical, into the arm), the tissue under the
// tool and a force arrow. Poses come from the library's samples; nothing is computed here
// except placing meshes (angles positive clockwise, displacements away from the robot, as
// in docs/model.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

// Display-only sizes [m] (the models have no such geometry): the PMLA forearm is drawn
// with the human model's default forearm, the tissue pad is 8 mm thick.
const PMLA_FOREARM = { length: 0.27, radius: 0.035 };
const PAD_THICKNESS = 0.008;
const PAD_RADIUS = 0.022;
const ARROW_M_PER_N = 0.003;
const DOWN = new THREE.Vector3(0, -1, 0);
const UP = new THREE.Vector3(0, 1, 0);

function cylinderBetween(radius, length, material) {
  const geo = new THREE.CylinderGeometry(radius, radius, length, 32);
  geo.rotateZ(-Math.PI / 2); // along +x
  geo.translate(length / 2, 0, 0);
  return new THREE.Mesh(geo, material);
}

// Force colour: blue (0 N) -> yellow -> red (at `full` N).
export function forceColor(force, full, target = new THREE.Color()) {
  const u = Math.max(0, Math.min(1, force / full));
  return target.setHSL(0.62 * (1 - u), 0.85, 0.5);
}

export class Scene {
  constructor(container) {
    this.container = container;
    // No multisampling and Lambert shading: without a GPU (software WebGL) the scene
    // renders at display rate only so; with them it reached 13 of 60 fps.
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x20262e);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.005, 20);
    this.camera.position.set(0.45, 0.25, 0.95);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.12, -0.05, 0);
    this.controls.update();
    this.dirty = true;  // render() draws only after a change
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.scene.add(new THREE.HemisphereLight(0xdde8ff, 0x334055, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(0.5, 1, 0.8);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(1.2, 24, 0x3a4350, 0x2b323c);
    grid.position.y = -0.42;
    this.scene.add(grid);
    this.skin = new THREE.MeshLambertMaterial({ color: 0xd9a07a });
    this.metal = new THREE.MeshLambertMaterial({ color: 0x9aa7b4 });
    this.robotMat = new THREE.MeshLambertMaterial({ color: 0xf29d2b });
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

  buildRobot() {
    this.robot = new THREE.Group();
    const tip = new THREE.Mesh(new THREE.CylinderGeometry(0.012, 0.012, 0.04, 24), this.metal);
    tip.position.y = 0.02; // the tool's flat face is the group's origin
    const flange = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, 0.015, 32), this.metal);
    flange.position.y = 0.047;
    const link = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.32, 0.05), this.robotMat);
    link.position.y = 0.215;
    const joint = new THREE.Mesh(new THREE.CylinderGeometry(0.045, 0.045, 0.07, 32), this.robotMat);
    joint.rotation.x = Math.PI / 2;
    joint.position.y = 0.39;
    this.robot.add(tip, flange, link, joint);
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
    const elbow = new THREE.Group();
    elbow.add(cylinderBetween(forearm.radius, forearm.length, this.skin));
    const knob = new THREE.Mesh(new THREE.SphereGeometry(forearm.radius * 1.05, 24, 16), this.skin);
    elbow.add(knob);
    if (model === 'human') {
      // Shoulder at the origin, elbow at R = (-l1 cos phi0, -l1 sin phi0) (docs/model.md §4).
      const shoulder = new THREE.Group();
      const R = new THREE.Vector3(-p.l1 * Math.cos(p.phi0), -p.l1 * Math.sin(p.phi0), 0);
      const upper = cylinderBetween(p.r1, p.l1, this.skin);
      upper.rotation.z = Math.atan2(R.y, R.x);
      shoulder.add(upper, new THREE.Mesh(new THREE.SphereGeometry(p.r1 * 1.1, 24, 16), this.skin));
      elbow.position.copy(R);
      shoulder.add(elbow);
      root.add(shoulder);
      arm.shoulder = shoulder;
      arm.restY = R.y;
    } else {
      // The PMLA: its forearm on the elbow axis (a pneumatic-damped hinge on a stand).
      const axle = new THREE.Mesh(new THREE.CylinderGeometry(0.012, 0.012, 0.12, 20), this.metal);
      axle.rotation.x = Math.PI / 2;
      const stand = new THREE.Mesh(new THREE.BoxGeometry(0.06, 0.4, 0.03), this.metal);
      stand.position.set(0, -0.2, -0.06);
      root.add(axle, stand, elbow);
      arm.restY = 0;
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
    this.arrow.visible = Math.abs(f) > 1e-3;
    this.arrow.position.set(a.impactX, tipY + (f >= 0 ? 0.06 + Math.abs(f) * ARROW_M_PER_N : 0.06), 0.05);
    this.arrow.setDirection(f >= 0 ? DOWN : UP);
    this.arrow.setLength(Math.max(0.005, Math.abs(f) * ARROW_M_PER_N), 0.015, 0.01);
    this.dirty = true;
  }

  /** Draws the scene if it changed since the last draw; true when it drew. */
  render() {
    if (!this.dirty) return false;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    return true;
  }
}
