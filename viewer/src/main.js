// The viewer page: controls -> library (WebAssembly) -> scene + plots + verdict badge,
// slow-motion playback and drive mode.
import { api } from './api.js';
import { Controls } from './controls.js';
import { Plot } from './plots.js';
import { Scene } from './scene.js';
import { Drive } from './drive.js';
import { RenderScale } from './pacing.js';

window.hrimpact = api;

// State the tests and the benchmark read (window.hrimpactViewer).
// workMs: the page's own time in its animation frames (JavaScript and WebGL calls; the
// drawing itself happens in the browser's GPU process). adaptiveScale: false pins the
// scene at full resolution while animating (benchmarks compare both).
const viewer = { simulations: 0, frames: 0, renders: 0, fps: 0, workMs: 0, adaptiveScale: true,
  run: null, request: null, assessRequest: null, error: '' };
viewer.renderScale = () => scene.scale;
viewer.RenderScale = RenderScale;
window.hrimpactViewer = viewer;

const $ = (id) => document.getElementById(id);
let controls; let scene; let plots; let drive;
let playing = false; let tPlay = 0; let lastWall = 0;
const renderScale = new RenderScale();
let rate = 0.02; // playback speed (the #rate control)

// Linear interpolation of the samples at time t (display only, between 1 ms samples),
// into one reused object (a playback frame allocates nothing).
const SHOWN = ['s', 'x', 'force', 'disp', 'vel', 'phi1', 'phi2'];
const shownState = {};
function stateAt(samples, t) {
  const ts = samples.t;
  const n = ts.length;
  if (n === 0) return null;
  let i = Math.min(n - 2, Math.max(0, Math.floor((t - ts[0]) / (ts[1] - ts[0] || 1))));
  while (i > 0 && ts[i] > t) --i;
  while (i < n - 2 && ts[i + 1] < t) ++i;
  const u = n > 1 ? Math.max(0, Math.min(1, (t - ts[i]) / (ts[i + 1] - ts[i]))) : 0;
  const out = shownState;
  for (const k of SHOWN) {
    out[k] = samples[k][i] + u * (samples[k][Math.min(i + 1, n - 1)] - samples[k][i]);
  }
  return out;
}

// The badge shows the verdict, its governing limit and margin: the informative energy
// criteria (a second simulation on a 20 000-interval grid, ~95 % of an assessment's
// time) are not part of the verdict and are left out; window.hrimpact.assess has them.
function showBadge(req) {
  const badge = $('badge'); const detail = $('badge-detail');
  try {
    const a = api.assess({ ...req, energy: false });
    const verdict = a.verdict ?? (a.pass ? 'PASS' : 'FAIL');
    badge.className = `badge ${verdict}`;
    badge.textContent = verdict;
    const margin = typeof a.margin === 'number' ? `${a.margin >= 0 ? '+' : ''}${a.margin.toFixed(1)} %` : '';
    detail.textContent = a.governing ? `governing: ${a.governing}, margin ${margin}` : (a.reasons ?? []).join('; ');
    viewer.assessment = a;
  } catch (e) {
    badge.className = 'badge INVALID';
    badge.textContent = 'INVALID';
    detail.textContent = e.message;
    viewer.assessment = { verdict: 'INVALID', reason: e.message };
  }
}

function plotAll(run, experiment) {
  const s = run.samples; const tEnd = run.metrics.t_end;
  const model = (y) => ({ t: s.t, y, color: '#4fc3f7', label: 'model' });
  const meas = (ch) => (experiment && experiment[ch]
    ? [{ t: experiment.t, y: experiment[ch], color: '#b0bec5', label: `measured ${experiment.name}`, dots: true }] : []);
  plots.force.setSeries([...meas('force'), model(s.force)], tEnd);
  // The robot's speed beside the arm's: the contact closes while the robot is the
  // faster; a robot of finite mass (robot_mass) is visibly slowed by the arm.
  const robot = { t: s.t, y: s.sdot, color: '#ffb74d', label: 'robot speed' };
  plots.vel.setSeries([...meas('vel'), model(s.vel), robot], tEnd);
  plots.disp.setSeries([...meas('disp'), model(s.disp)], tEnd);
}

function showMetrics(m) {
  $('metrics').textContent =
    `peak force ${m.peak_force.toPrecision(5)} N at ${(m.t_peak_force * 1e3).toPrecision(4)} ms\n` +
    `max displacement ${(m.max_disp * 1e3).toPrecision(5)} mm, peak velocity ${m.peak_vel.toPrecision(4)} m/s\n` +
    `force at t_end ${m.final_force.toPrecision(5)} N; contact speed ${m.v_init.toPrecision(4)} m/s`;
}

/** Re-simulates with the controls' values and redraws everything. */
function rerun() {
  const req = controls.request();
  viewer.request = req;
  viewer.assessRequest = controls.assessRequest();
  $('error').textContent = '';
  let run;
  try {
    run = api.simulate(req);
  } catch (e) {
    viewer.error = e.message;
    $('error').textContent = e.message;
    showBadge(viewer.assessRequest);
    return;
  }
  viewer.error = '';
  viewer.run = run;
  viewer.simulations += 1;
  scene.setArm(req.model, req.params);
  plotAll(run, controls.experiment);
  showMetrics(run.metrics);
  showBadge(viewer.assessRequest);
  tPlay = Math.min(tPlay, run.metrics.t_end);
  drawAt(tPlay);
}

// One playback instant: the scene's transforms, the plots' cursors (an overlay moved, the
// curves stay drawn) and the clock. Nothing is simulated or rebuilt here.
let shownClock = ''; let shownScrub = '';
function drawAt(t) {
  const run = viewer.run;
  if (!run) return;
  const st = stateAt(run.samples, t);
  if (st) scene.pose(st, Math.max(1, run.metrics.peak_force));
  for (const p of Object.values(plots)) p.drawCursor(t);
  const clock = `t = ${(t * 1e3).toFixed(1)} ms`;
  const scrub = String(Math.round((t / run.metrics.t_end) * 1000));
  if (clock !== shownClock) { $('clock').textContent = clock; shownClock = clock; }
  if (scrub !== shownScrub) { $('scrub').value = scrub; shownScrub = scrub; }
}

function frame(now) {
  const t0 = performance.now();
  const dtWall = lastWall ? (now - lastWall) / 1000 : 0;
  lastWall = now;
  viewer.frames += 1;
  if (dtWall > 0) viewer.fps = 0.9 * viewer.fps + 0.1 / dtWall;
  const animating = drive.active || (playing && viewer.run);
  if (animating && viewer.adaptiveScale) scene.setScale(renderScale.frame(dtWall * 1000));
  else if (scene.scale !== 1) { renderScale.restart(); scene.setScale(1); }
  if (drive.active) {
    drive.frame(dtWall);
  } else if (playing && viewer.run) {
    tPlay += dtWall * rate;
    if (tPlay > viewer.run.metrics.t_end) tPlay = 0;
    drawAt(tPlay);
  }
  // The scene is drawn only when something in it moved (a pose, the camera, a resize).
  if (scene.render()) viewer.renders += 1;
  viewer.workMs += performance.now() - t0;
  requestAnimationFrame(frame);
}

async function start() {
  await api.ready;
  const catalog = api.catalog();
  scene = new Scene($('scene'));
  plots = {
    force: new Plot($('plot-force'), { title: 'contact force F', unit: 'N' }),
    vel: new Plot($('plot-vel'), { title: 'impact point and robot speed', unit: 'm/s' }),
    disp: new Plot($('plot-disp'), { title: 'impact point displacement', unit: 'mm', scale: 1000 }),
  };
  viewer.plots = plots;
  viewer.scene = scene;
  controls = new Controls($('form'), api, catalog, rerun);
  drive = new Drive({ api, scene, controls, panel: $('drivepanel'), button: $('drive'), viewer });
  viewer.drive = drive;
  rate = Number($('rate').value);
  $('rate').addEventListener('change', () => { rate = Number($('rate').value); });
  $('play').addEventListener('click', () => {
    playing = !playing;
    $('play').textContent = playing ? 'Pause' : 'Play';
  });
  $('scrub').addEventListener('input', () => {
    if (!viewer.run) return;
    tPlay = (Number($('scrub').value) / 1000) * viewer.run.metrics.t_end;
    drawAt(tPlay);
  });
  window.addEventListener('resize', () => { for (const p of Object.values(plots)) p.render(); });
  rerun();
  viewer.seek = (t) => { tPlay = t; drawAt(t); };
  viewer.play = (on) => { playing = on; $('play').textContent = playing ? 'Pause' : 'Play'; };
  viewer.started = true;
  requestAnimationFrame(frame);
}

start().catch((e) => {
  console.error(e);
  document.getElementById('error').textContent = `viewer failed to start: ${e.message}`;
});
