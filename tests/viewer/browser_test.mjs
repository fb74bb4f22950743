// The viewer in a real browser: headless Chromium (Debian's, driven by puppeteer-core)
// opens out/viewer/index.html from file:// with the network off and checks the page
// against the native command-line tool.
//   node tests/viewer/browser_test.mjs PAGE CLI [SCREENSHOT]
// Exit 0 when every check passes; each failure is printed as "FAIL name: reason".
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchBrowser, openViewer, relDiff } from './support.mjs';

const [pageArg, cli, shotArg] = process.argv.slice(2);
if (!pageArg || !cli) {
  console.error('usage: browser_test.mjs PAGE CLI [SCREENSHOT]');
  process.exit(2);
}
const page = resolve(pageArg);
const screenshot = resolve(shotArg ?? join(page, '..', 'screenshot.png'));
let failures = 0;
const check = (name, ok, why) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${ok ? '' : `: ${why}`}`);
  if (!ok) failures += 1;
};
const cliJson = (args) => JSON.parse(execFileSync(cli, args, { encoding: 'utf8' }));

// Six scenarios: both models, both contact laws, decel and reactive; the page's request
// and the same impact as command-line flags.
const SCENARIOS = [
  { model: 'pmla', contact: 'bilateral', motion: 'decel', depth: 0.02, decel: 3 },
  { model: 'pmla', contact: 'unilateral', motion: 'decel', depth: 0.01, decel: 5 },
  { model: 'human', contact: 'bilateral', motion: 'decel', depth: 0.03, decel: 2 },
  { model: 'human', contact: 'unilateral', motion: 'decel', depth: 0.015, decel: 4 },
  { model: 'pmla', contact: 'unilateral', motion: 'reactive', speed: 0.3, detect_force: 25, latency: 0.01, brake: 4, t_end: 0.5 },
  { model: 'human', contact: 'bilateral', motion: 'reactive', speed: 0.25, detect_force: 30, latency: 0.005, brake: 5, t_end: 0.5 },
  // A robot of 10 kg the arm slows (docs/model.md §11), the same request in every front-end.
  { model: 'pmla', contact: 'bilateral', motion: 'reactive', speed: 0.3, detect_force: 50, latency: 0.01, brake: 5, robot_mass: 10 },
  { model: 'human', contact: 'bilateral', motion: 'decel', depth: 0.02, decel: 3, robot_mass: 20, drive_force: 10 },
];
function cliArgs(sc) {
  const a = ['simulate', '--model', sc.model, '--contact', sc.contact, '--metrics-json'];
  if (sc.t_end) a.push('--t-end', String(sc.t_end));
  if (sc.robot_mass) a.push('--robot-mass', String(sc.robot_mass));
  if (sc.drive_force) a.push('--drive-force', String(sc.drive_force));
  if (sc.motion === 'decel') return [...a, '--depth', String(sc.depth), '--decel', String(sc.decel)];
  return [...a, '--motion', 'reactive', '--speed', String(sc.speed), '--detect-force',
    String(sc.detect_force), '--latency', String(sc.latency), '--brake', String(sc.brake)];
}

const browser = await launchBrowser();
try {
  const { tab, consoleErrors, blocked } = await openViewer(browser, pathToFileURL(page).href);

  // 1. Loads from file:// with the network off, no console error.
  check('page loads without console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
  check('no network request', blocked.length === 0, blocked.join(' '));

  // 2. The WebGL canvas is not blank.
  // Drawn and read in one task: the page does not preserve its drawing buffer past the
  // frame that shows it.
  const variance = await tab.evaluate(() => {
    const v = window.hrimpactViewer;
    v.scene.dirty = true;
    v.scene.render();
    const gl = document.querySelector('#scene canvas');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const g = c.getContext('2d');
    g.drawImage(gl, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let s = 0; let s2 = 0; const n = d.length / 4;
    for (let i = 0; i < d.length; i += 4) { const y = (d[i] + d[i + 1] + d[i + 2]) / 3; s += y; s2 += y * y; }
    return s2 / n - (s / n) ** 2;
  });
  check('WebGL canvas not blank', variance > 20, `pixel variance ${variance}`);

  // 3. The page's simulate equals the CLI (1e-9 relative), for every motion the page's
  // library build offers (catalog().motions; reactive needs the library's motions).
  const caps = await tab.evaluate(() => ({ motions: window.hrimpact.catalog().motions,
    session: window.hrimpact.hasSession() }));
  for (const sc of SCENARIOS) {
    const name = `${sc.model} ${sc.contact} ${sc.motion}${sc.robot_mass ? ` ${sc.robot_mass} kg` : ''}`;
    if (!caps.motions.includes(sc.motion)) {
      console.log(`SKIP simulate = CLI: ${name} (motion not in this build: ${caps.motions})`);
      continue;
    }
    let page; let ref; let sdot;
    try {
      ({ page, sdot } = await tab.evaluate((r) => {
        const run = window.hrimpact.simulate(r);
        return { page: run.metrics, sdot: run.samples.sdot };
      }, sc));
      ref = cliJson(cliArgs(sc));
    } catch (e) {
      check(`simulate = CLI: ${name}`, false, e.message.split('\n')[0]);
      continue;
    }
    // The robot's speed column: the contact speed at contact; with a finite mass, the
    // CLI's sdot (its samples CSV, 12 digits) at 30 ms.
    const v0 = sc.motion === 'decel' ? Math.sqrt(2 * sc.depth * sc.decel) : sc.speed;
    check(`robot speed at contact: ${name}`, Array.isArray(sdot) && relDiff(sdot[0], v0) <= 1e-12,
      `sdot[0] ${sdot && sdot[0]}, contact speed ${v0}`);
    if (sc.robot_mass) {
      const csv = execFileSync(cli, [...cliArgs(sc).filter((a) => a !== '--metrics-json'),
        '--t-end', '0.03', '--dt', '30ms', '--output', '-'], { encoding: 'utf8' }).trim().split('\n');
      const col = csv[0].split(',').indexOf('sdot');
      const cliSdot = Number(csv[csv.length - 1].split(',')[col]);
      check(`robot speed = CLI at 30 ms: ${name}`, relDiff(sdot[30], cliSdot) <= 1e-9,
        `page ${sdot[30]}, CLI ${cliSdot}`);
    }
    const worst = Math.max(...['peak_force', 'max_disp', 'final_force'].map((k) => relDiff(page[k], ref[k])));
    check(`simulate = CLI: ${name}`, worst <= 1e-9, `largest relative difference ${worst}`);
    // Without t_end both take the motion's settled window (the robot's stop + 0.5 s).
    check(`same window as the CLI: ${name}`, page.t_end === ref.t_end, `page ${page.t_end} s, CLI ${ref.t_end} s`);
  }

  // 3b. The binary path (numbers in the module's memory, typed arrays back) gives the
  // same object as the JSON path (request and metrics as JSON text, MetricsJson()):
  // every metric key and value, every sample; and the same refusals.
  const EXTRA = [
    { model: 'pmla', motion: 'reactive', speed: 0.3, detect_force: 25, latency: 0.01, brake: 4, after: 'retract', retract_speed: 0.1 },
    { model: 'human', contact: 'unilateral', depth: 0.02, decel: 3, t_end: 0.3, dt: 5e-4, rtol: 1e-7, params: { Kr: 9000, r: 0.15 } },
    { model: 'pmla', depth: 0.02, decel: 3, params: { Kr: 7000, br: 40, J: 0.02 } },
  ];
  const REFUSED = [
    { model: 'pmla', depth: -0.02, decel: 3 },
    { model: 'pmla', depth: 0.02, decel: 3, rtol: 2 },
    { model: 'pmla', depth: 0.02, decel: 3, t_end: 1e9 },
    { model: 'pmla', depth: 0.02, decel: 3, params: { Kr: -5 } },
    { model: 'human', motion: 'reactive', speed: 0.2, brake: 3 },
    { depth: 0.02, decel: 3 },
    { model: 'pmla', depth: 0.02, decel: 3, contact: 'bilateral', speed: 0.4 },
  ];
  const paths = await tab.evaluate((cases, refused) => {
    const h = window.hrimpact;
    // Every parameter given (as the controls send them), one changed.
    for (const model of ['pmla', 'human']) {
      const params = Object.fromEntries(h.defaults(model).map((p) => [p.name, p.value]));
      params.Kr *= 1.3;
      cases.push({ model, depth: 0.015, decel: 4, params });
    }
    const b0 = h.paths.binary;
    const same = cases.map((r) => {
      const a = h.simulate(r); const j = h.simulateJson(r);
      const samples = Object.keys(j.samples).every((c) => a.samples[c].length === j.samples[c].length &&
        a.samples[c].every((x, i) => Object.is(x, j.samples[c][i])));
      return { metrics: JSON.stringify(a.metrics) === JSON.stringify(j.metrics), samples,
        keys: Object.keys(a.metrics).join(), text: JSON.stringify(a.metrics) };
    });
    const reason = (f) => { try { f(); return null; } catch (e) { return e.message; } };
    const refusals = refused.map((r) => ({ binary: reason(() => h.simulate(r)), json: reason(() => h.simulateJson(r)) }));
    return { same, refusals, binary: h.paths.binary - b0 };
  }, [...SCENARIOS, ...EXTRA], REFUSED);
  check('binary path taken for numeric requests', paths.binary === SCENARIOS.length + EXTRA.length + 2 + REFUSED.length,
    `${paths.binary} binary calls`);
  paths.same.forEach((x, i) => check(`binary = JSON path: case ${i + 1}`, x.metrics && x.samples,
    `metrics equal ${x.metrics}, samples equal ${x.samples}: ${x.text}`));
  paths.refusals.forEach((x, i) => check(`binary = JSON refusal: case ${i + 1}`, x.binary !== null && x.binary === x.json,
    `binary "${x.binary}", JSON "${x.json}"`));

  // 4. A control change re-simulates and redraws the plot.
  const change = await tab.evaluate(() => {
    const v = window.hrimpactViewer;
    const before = { sims: v.simulations, redraws: v.plots.force.redraws, peak: v.run.metrics.peak_force,
      binary: window.hrimpact.paths.binary };
    const kr = document.getElementById('p_Kr');
    kr.value = String(Number(kr.value) * 1.5);
    kr.dispatchEvent(new Event('change', { bubbles: true }));
    const binary = window.hrimpact.paths.binary;
    const direct = window.hrimpact.simulate(v.request).metrics.peak_force;
    return { before, sims: v.simulations, redraws: v.plots.force.redraws, peak: v.run.metrics.peak_force, direct, binary };
  });
  check('control change re-simulates', change.sims === change.before.sims + 1 && change.peak !== change.before.peak &&
    change.peak === change.direct, JSON.stringify(change));
  check('control change redraws the plot', change.redraws > change.before.redraws, JSON.stringify(change));
  check('the controls\' request takes the binary path', change.binary === change.before.binary + 1, JSON.stringify(change));

  // 4a. The robot-mass control (empty: ∞, prescribed) and the tissue-law select go into
  // the request as robot_mass and contact_law; the page's peak is the CLI's for that robot.
  const body = await tab.evaluate(() => {
    const v = window.hrimpactViewer;
    const set = (id, value) => {
      const e = document.getElementById(id);
      e.value = value;
      e.dispatchEvent(new Event('change', { bubbles: true }));
    };
    set('robot_mass', '10');
    const withMass = { request: v.request, peak: v.run.metrics.peak_force, mass: v.run.metrics.robot_mass };
    set('contact_law', 'hunt-crossley');
    const law = { request: v.request, params: Object.keys(v.request.params), peak: v.run.metrics.peak_force,
      key: v.run.metrics.contact_law };
    set('contact_law', 'kelvin-voigt');
    set('robot_mass', '');
    return { withMass, law, prescribed: v.request };
  });
  check('robot-mass control', body.withMass.request.robot_mass === 10 && body.withMass.mass === 10 &&
    !('robot_mass' in body.prescribed), JSON.stringify(body.withMass));
  check('tissue-law select', body.law.request.contact_law === 'hunt-crossley' && body.law.key === 'hunt-crossley' &&
    body.law.params.includes('Kh') && !body.law.params.includes('Kr'), JSON.stringify(body.law));
  {
    const r = body.withMass.request;
    const args = ['simulate', '--model', r.model, '--contact', r.contact, '--metrics-json', '--robot-mass', '10'];
    if (r.motion === 'decel') args.push('--depth', String(r.depth), '--decel', String(r.decel));
    else args.push('--motion', 'reactive', '--speed', String(r.speed), '--detect-force', String(r.detect_force),
      '--latency', String(r.latency), '--brake', String(r.brake));
    for (const [k, x] of Object.entries(r.params)) args.push('--set', `${k}=${x}`);
    const ref = cliJson(args);
    check('robot-mass control = CLI', relDiff(body.withMass.peak, ref.peak_force) <= 1e-9,
      `page ${body.withMass.peak}, CLI ${ref.peak_force}`);
  }

  // 4b. Playback draws the scene only when a pose moves something by half a pixel or
  // more; a pause returns to full resolution.
  const redraw = await tab.evaluate(async () => {
    const v = window.hrimpactViewer;
    const frames = (n) => new Promise((r) => { let k = 0; const f = () => (++k >= n ? r() : requestAnimationFrame(f)); requestAnimationFrame(f); });
    const t = v.run.metrics.t_peak_force;
    v.seek(0.5 * t); await frames(3);
    const r0 = v.renders;
    v.seek(0.5 * t + 1e-7); await frames(3);  // the tool moves ~0.04 µm
    const r1 = v.renders;
    v.seek(t); await frames(3);
    const r2 = v.renders;
    v.play(true); await frames(40); v.play(false); await frames(3);
    return { still: r1 - r0, moved: r2 - r1, scale: v.renderScale(),
      canvas: document.querySelector('#scene canvas').width, css: document.querySelector('#scene canvas').clientWidth };
  });
  check('a sub-pixel pose change is not redrawn', redraw.still === 0, JSON.stringify(redraw));
  check('a moved pose is redrawn once', redraw.moved === 1, JSON.stringify(redraw));
  check('paused: full resolution', redraw.scale === 1 && redraw.canvas === redraw.css, JSON.stringify(redraw));
  const pacing = await tab.evaluate(() => {
    const s = new window.hrimpactViewer.RenderScale({ min: 0.5 });
    const run = (dts) => dts.map((d) => s.frame(d)).at(-1);
    const steady = run(Array(90).fill(16.7));
    const dropped = run(Array.from({ length: 30 }, (_, i) => (i % 10 === 0 ? 50 : 16.7)));
    const stays = run(Array(300).fill(16.7));
    s.restart();
    return { steady, dropped, stays, restarted: s.value };
  });
  check('render scale: 1 while frames keep up, min after dropped frames until restarted',
    pacing.steady === 1 && pacing.dropped === 0.5 && pacing.stays === 0.5 && pacing.restarted === 1, JSON.stringify(pacing));

  // 5. The verdict badge shows the library's assessment, the CLI's `assess` verdict: the
  // controls set to a case (a contact area, so the pressures count), the badge against
  // `hrimpact assess --json` of the same flags.
  const badge = await tab.evaluate(() => {
    const set = (id, value) => {
      const e = document.getElementById(id);
      e.value = value;
      e.dispatchEvent(new Event('change', { bubbles: true }));
    };
    set('model', 'human'); set('depth', '25'); set('decel', '4'); set('area', '2');
    const v = window.hrimpactViewer;
    const shown = { text: document.getElementById('badge').textContent,
      detail: document.getElementById('badge-detail').textContent, a: v.assessment, req: v.assessRequest };
    set('area', '');
    return shown;
  });
  try {
    const r = badge.req;
    const sets = Object.entries(r.params).flatMap(([k, x]) => ['--set', `${k}=${x}`]);
    const ref = cliJson(['assess', '--model', r.model, '--contact', r.contact, '--depth', String(r.depth),
      '--decel', String(r.decel), '--region', r.region, '--area', String(r.area), ...sets, '--json']);
    check('verdict badge = CLI assess', badge.text === ref.verdict && badge.a.verdict === ref.verdict &&
      badge.a.governing === ref.governing && relDiff(badge.a.margin, ref.margin) <= 1e-9 &&
      badge.detail.includes(ref.governing),
      `badge ${badge.text} (${badge.detail}), CLI ${ref.verdict} ${ref.governing} ${ref.margin}`);
  } catch (e) {
    check('verdict badge = CLI assess', false, e.message.split('\n')[0]);
  }
  // The same request, the page's assess against `hrimpact assess --json`: the same
  // window (the settled default), verdict and figures, a decel and a reactive motion.
  const ASSESS = [
    [{ model: 'human', depth: 0.03, decel: 5, region: 'lower-arm', area: 0.5 },
      ['--model', 'human', '--depth', '0.03', '--decel', '5', '--region', 'lower-arm', '--area', '0.5']],
    [{ model: 'pmla', motion: 'reactive', speed: 0.25, detect_force: 30, latency: 0.01, brake: 3, region: 'lower-arm' },
      ['--model', 'pmla', '--motion', 'reactive', '--speed', '0.25', '--detect-force', '30', '--latency', '0.01',
        '--brake', '3', '--region', 'lower-arm']],
  ];
  for (const [req, flags] of ASSESS) {
    const name = `assess = CLI: ${req.model} ${req.motion ?? 'decel'}`;
    try {
      const a = await tab.evaluate((r) => window.hrimpact.assess(r), req);
      const ref = cliJson(['assess', ...flags, '--json']);
      const worst = Math.max(relDiff(a.margin, ref.margin), relDiff(a.peak_force, ref.peak_force));
      check(name, a.verdict === ref.verdict && a.governing === ref.governing && worst <= 1e-9 &&
        a.t_end === ref.t_end,
      `page ${a.verdict} ${a.governing} ${a.margin} t_end ${a.t_end}, CLI ${ref.verdict} ${ref.governing} ${ref.margin} t_end ${ref.t_end}`);
    } catch (e) {
      check(name, false, e.message.split('\n')[0]);
    }
  }

  // 6. Drive mode: pushed in, the render force is positive and within F_max.
  if (!caps.session) console.log('SKIP drive mode (no real-time session in this build)');
  else try {
    const drive = await tab.evaluate(async () => {
      const v = window.hrimpactViewer;
      document.getElementById('drive').click();
      const fmax = Number(document.getElementById('force_max').value);
      const t0 = performance.now();
      v.drive.target = 0.012;
      await new Promise((r) => setTimeout(r, 1500));
      const r = v.driveResult;
      return { fmax, render: r && r.render_force, max: v.drive.maxRender, ticks: v.drive.ticks,
        wall: (performance.now() - t0) / 1000, csv: v.drive.profileCsv(), peak: v.drive.peakForce(),
        model: v.drive.config.model, params: v.drive.config.params };
    });
    check('drive mode: 0 < render force <= F_max', drive.max > 0 && drive.max <= drive.fmax,
      `max render ${drive.max} N, F_max ${drive.fmax} N`);
    const dir = mkdtempSync(join(tmpdir(), 'hrimpact-viewer-'));
    writeFileSync(join(dir, 'drive.csv'), drive.csv);
    // The same arm as the drive's (the controls' parameters, changed above) and the
    // drive's duration.
    const sets = Object.entries(drive.params).flatMap(([k, x]) => ['--set', `${k}=${x}`]);
    const replay = cliJson(['simulate', '--model', drive.model, '--contact', 'unilateral', '--motion', 'profile',
      '--profile', join(dir, 'drive.csv'), '--t-end', String(drive.csv.trim().split('\n').pop().split(',')[0]),
      ...sets, '--metrics-json']);
    check('drive profile replays with the same peak', drive.peak > 0 &&
      relDiff(replay.peak_force, drive.peak) <= 1e-6, `CLI ${replay.peak_force} N, session ${drive.peak} N`);
    console.log(`drive: ${drive.ticks} ticks in ${drive.wall.toFixed(2)} s of wall time; max render ` +
      `${drive.max} N (F_max ${drive.fmax} N), peak ${drive.peak} N (CLI replay ${replay.peak_force} N, ` +
      `relative difference ${relDiff(replay.peak_force, drive.peak)})`);
  } catch (e) {
    check('drive mode', false, e.message.split('\n')[0]);
  }

  // 6b. Refusals carry the library's reason: a session outside its domain, a reactive
  // motion missing a field (named by its command-line flag).
  const refused = await tab.evaluate(() => {
    const reason = (f) => { try { f(); return null; } catch (e) { return e.message; } };
    return {
      session: reason(() => window.hrimpact.sessionStart({ model: 'pmla', haptic_scale: 2 })),
      motion: reason(() => window.hrimpact.simulate({ model: 'pmla', motion: 'reactive', speed: 0.2, brake: 3 })),
    };
  });
  // 6c. A refused session start leaks nothing: the module's heap in use (malloc's count)
  // is the same before and after 1000 refusals of each kind.
  const leaks = await tab.evaluate(() => {
    const h = window.hrimpact;
    const cases = {
      'haptic scale': { model: 'pmla', haptic_scale: 2 }, 'force max': { model: 'pmla', force_max: -1 },
      'parameter value': { model: 'pmla', params: { Kr: -5 } }, 'parameter name': { model: 'human', params: { nope: 1 } },
      'parameter type': { model: 'pmla', params: { Kr: 'stiff' } }, model: { model: 'elbow' },
      contact: { model: 'pmla', contact: 'sticky' }, 'not an object': [1],
    };
    const out = {};
    for (const [name, c] of Object.entries(cases)) {
      const start = () => { try { h.sessionStart(c); return null; } catch (e) { return e.message; } };
      const reason = start();
      const before = h.heapInUse();
      for (let i = 0; i < 1000; ++i) start();
      out[name] = { reason, bytes: h.heapInUse() - before };
    }
    return out;
  });
  for (const [name, x] of Object.entries(leaks)) {
    check(`1000 refused session starts (${name}) leak nothing`, x.reason !== null && x.bytes === 0,
      `${x.bytes} bytes more in use; refusal: ${x.reason}`);
  }
  check('refused session names the haptic scale', /haptic scale/.test(refused.session ?? ''), refused.session);
  check('refused reactive names detect_force', /^detect_force: required/.test(refused.motion ?? ''), refused.motion);

  // 6d. A field a call does not take, or a malformed one, is refused naming it (and the
  // fields expected); nothing falls back to a default.
  const fields = await tab.evaluate(() => {
    const h = window.hrimpact;
    const reason = (f) => { try { f(); return null; } catch (e) { return e.message; } };
    const sim = { model: 'pmla', depth: 0.02, decel: 3 };
    return {
      'simulate aera': [reason(() => h.simulate({ ...sim, aera: 0.05 })), /^aera: unknown field \(expected one of model, .*params\)$/],
      'assess aera': [reason(() => h.assess({ ...sim, region: 'lower-arm', aera: 0.05 })), /^aera: unknown field \(expected one of .*, area, .*energy\)$/],
      'simulate region': [reason(() => h.simulate({ ...sim, region: 'lower-arm' })), /^region: unknown field/],
      'session hapticscale': [reason(() => h.sessionStart({ model: 'pmla', hapticscale: 0.5 })), /^hapticscale: unknown field \(expected one of model, params, contact, haptic_scale, force_max\)$/],
      'area NaN': [reason(() => h.assess({ ...sim, region: 'lower-arm', area: NaN })), /^area: must be a finite number \(got NaN\)$/],
      'dt NaN': [reason(() => h.simulate({ ...sim, dt: NaN })), /^dt: must be a finite number \(got NaN\)$/],
      'rtol NaN': [reason(() => h.simulate({ ...sim, rtol: NaN })), /^rtol: must be a finite number \(got NaN\)$/],
      't_end Infinity': [reason(() => h.simulate({ ...sim, t_end: Infinity })), /^t_end: must be a finite number \(got Infinity\)$/],
      'depth NaN': [reason(() => h.simulate({ ...sim, depth: NaN })), /^depth: must be a finite number \(got NaN\)$/],
      'haptic_scale NaN': [reason(() => h.sessionStart({ model: 'pmla', haptic_scale: NaN })), /^haptic_scale: must be a finite number \(got NaN\)$/],
      'param NaN': [reason(() => h.simulate({ ...sim, params: { Kr: NaN } })), /^params\.Kr: must be a finite number \(got NaN\)$/],
    };
  });
  for (const [name, [reason, re]] of Object.entries(fields)) {
    check(`refused, naming the field: ${name}`, reason !== null && new RegExp(re).test(reason), reason);
  }

  // 6e. A refused request releases everything it allocated: the heap in use is the same
  // before and after 1000 refusals of each kind, large inputs included (128 kB strings:
  // before, a refused depth string kept twice its size).
  const LEAK_CASES = ['depth string', 'unknown field', 'region', 'area NaN', 'reactive missing brake',
    'parameter name', 'session parameter'];
  const bigLeaks = {};
  for (const kind of LEAK_CASES) {
    bigLeaks[kind] = await tab.evaluate((name) => {
      const h = window.hrimpact;
      const big = 'x'.repeat(1 << 17);
      const sim = { model: 'pmla', depth: 0.02, decel: 3 };
      const f = {
        'depth string': () => h.simulate({ ...sim, depth: big }),
        'unknown field': () => h.simulate({ ...sim, [big]: 1 }),
        region: () => h.assess({ ...sim, region: big }),
        'area NaN': () => h.assess({ ...sim, region: 'lower-arm', area: NaN }),
        'reactive missing brake': () => h.assess({ model: 'human', motion: 'reactive', speed: 0.2, detect_force: 30, region: 'lower-arm' }),
        'parameter name': () => h.simulate({ ...sim, params: { [big]: 1 } }),
        'session parameter': () => h.sessionStart({ model: 'pmla', params: { Kr: -5 }, contact: big }),
      }[name];
      const run = () => { try { f(); return null; } catch (e) { return e.message; } };
      const reason = run();
      const before = h.heapInUse();
      const t0 = performance.now();
      for (let i = 0; i < 1000; ++i) run();
      return { reason: reason && reason.slice(0, 120), bytes: h.heapInUse() - before,
        ms: (performance.now() - t0) / 1000 };
    }, kind);
  }
  for (const [name, x] of Object.entries(bigLeaks)) {
    check(`1000 refused requests (${name}) leak nothing`, x.reason !== null && x.bytes === 0,
      `${x.bytes} bytes more in use; refusal: ${x.reason}`);
  }
  console.log(`refusal cost [ms per call]: ${Object.entries(bigLeaks).map(([n, x]) => `${n} ${x.ms.toFixed(3)}`).join(', ')}`);

  // 7. A bundled experiment overlaid on the model with its fitted parameters; the
  // screenshot for the docs at the peak force.
  const overlay = await tab.evaluate(() => {
    const v = window.hrimpactViewer;
    if (v.drive.active) v.drive.stop();
    const sel = document.getElementById('experiment');
    sel.value = 'pmla|h20_a3';
    sel.dispatchEvent(new Event('change', { bubbles: true }));
    v.seek(v.run.metrics.t_peak_force);
    return { series: v.plots.force.series.map((x) => x.label), depth: v.request.depth, error: v.error };
  });
  check('experiment overlay', overlay.series.length === 2 && overlay.series[0].startsWith('measured'),
    JSON.stringify(overlay));
  await new Promise((r) => setTimeout(r, 300));
  await tab.screenshot({ path: screenshot });
  console.log(`screenshot: ${screenshot}`);
} finally {
  await browser.close();
}
process.exit(failures === 0 ? 0 : 1);
