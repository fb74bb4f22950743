// The viewer's speed figures in headless Chromium (a benchmark, not a test):
//   node viewer/bench.mjs [PAGE] [CLI]
// 1. one simulation in the page (window.hrimpact.simulate, 1 kHz samples, the scenario
//    and tolerance of `hrimpact bench`) against the native tool's median; the JSON path
//    (simulateJson) and the page's own request (all parameters given) beside it;
// 2. playback: frame rate, scene renders, the page's work and the browser's CPU per frame
//    (slow motion from the impact), with the adaptive render scale and at full resolution;
// 3. drive mode: session ticks per second of wall time (real time is 1000), in the page
//    and of the session alone (ticks sent in one batch, no rendering).
import { execFileSync } from 'node:child_process';
import { readdirSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchBrowser, openViewer } from '../tests/viewer/support.mjs';

const page = resolve(process.argv[2] ?? 'out/viewer/index.html');
const cli = process.argv[3] ?? 'build/bin/hrimpact';
const REQUEST = { model: 'pmla', depth: 0.02, decel: 3, t_end: 0.5, rtol: 1e-6 };

function parentOf(pid) {
  try { return readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ')[1]; } catch { return '0'; }
}
// The browser's own processes (renderers, GPU process, ...: forked by its zygote), not
// another browser's on the same machine.
function browserProcesses(browserPid) {
  const descends = (pid) => {
    for (let p = pid, k = 0; p !== '0' && p !== '1' && k < 10; p = parentOf(p), ++k) if (p === String(browserPid)) return true;
    return false;
  };
  return readdirSync('/proc').filter((d) => /^\d+$/.test(d) && descends(d));
}
// CPU time [ns] of the renderer processes' main threads, where the page's JavaScript and
// WebAssembly run: the in-page figure comparable with the native tool's thread CPU time,
// whatever else the machine runs (Linux /proc schedstat; the main thread's id is the
// process id).
function rendererMainThreads(browserPid) {
  const found = [];
  for (const pid of browserProcesses(browserPid)) {
    try {
      const cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8');
      if (cmd.includes('--type=renderer')) found.push(`/proc/${pid}/task/${pid}/schedstat`);
    } catch { /* gone */ }
  }
  return found;
}
// CPU time [ms] of the browser's processes by type (renderer, gpu-process, ...): where a
// frame's drawing goes (the page submits WebGL calls; SwiftShader draws in the GPU
// process, the compositor presents).
function processCpuMs(browserPid) {
  const out = {};
  for (const pid of browserProcesses(browserPid)) {
    try {
      const type = (/--type=([a-z-]+)/.exec(readFileSync(`/proc/${pid}/cmdline`, 'utf8')) ?? [null, 'browser'])[1];
      const f = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
      out[type] = (out[type] ?? 0) + ((Number(f[11]) + Number(f[12])) * 1000) / 100;  // USER_HZ ticks
    } catch { /* gone */ }
  }
  return out;
}
function cpuNs(files) {
  return files.reduce((sum, f) => { try { return sum + Number(readFileSync(f, 'utf8').split(' ')[0]); } catch { return sum; } }, 0);
}

const native = JSON.parse(execFileSync(cli, ['bench', '--json', '--reps', '9'], { encoding: 'utf8' }));
const browser = await launchBrowser();
try {
  const { tab } = await openViewer(browser, pathToFileURL(page).href);
  // Warm-up first: the WebAssembly starts on V8's baseline tier and is optimized in
  // background threads once hot (seconds on a loaded machine). Then batches of 50 calls:
  // wall time per call (median, best batch) and the main thread's CPU time per call.
  const threads = rendererMainThreads(browser.process().pid);
  const timeCalls = async (name, req) => {
    await tab.evaluate(async (name, req) => {
      for (let k = 0; k < 15; ++k) {
        const w = performance.now();
        while (performance.now() - w < 200) window.hrimpact[name](req);
        await new Promise((r) => setTimeout(r, 50));
      }
    }, name, req);
    const c0 = cpuNs(threads);
    const wall = await tab.evaluate((name, req) => {
      const f = () => window.hrimpact[name](req);
      const times = [];
      for (let b = 0; b < 41; ++b) {
        const t0 = performance.now();
        for (let i = 0; i < 50; ++i) f();
        times.push(((performance.now() - t0) / 50) * 1000);
      }
      times.sort((a, b) => a - b);
      return { median_us: times[20], best_us: times[0] };
    }, name, req);
    return { ...wall, cpu_us: (cpuNs(threads) - c0) / 1e3 / (41 * 50) };
  };
  const sim = await timeCalls('simulate', REQUEST);
  const simJson = await timeCalls('simulateJson', REQUEST);
  // The page's own request (every parameter of the controls given, as a control change
  // sends it), over the native run's window.
  const pageRequest = await tab.evaluate(() => window.hrimpactViewer.request);
  const simPage = await timeCalls('simulate', { ...pageRequest, rtol: 1e-6, t_end: 0.5 });
  // Playback at 1/50 from t = 0 (the impact): frames per second (requestAnimationFrame
  // callbacks), scene renders per second, the page's own work per frame [ms], and the CPU
  // time of the browser's processes per frame [ms]; with the adaptive render scale and
  // pinned at full resolution.
  const playback = async (adaptive) => {
    const cpu0 = processCpuMs(browser.process().pid);
    const r = await tab.evaluate(async (adaptive) => {
      const v = window.hrimpactViewer;
      v.adaptiveScale = adaptive;
      v.seek(0);
      v.play(true);
      await new Promise((r) => setTimeout(r, 500));
      const f0 = v.frames; const r0 = v.renders; const w0 = v.workMs; const t0 = performance.now();
      await new Promise((r) => setTimeout(r, 3000));
      const scale = v.renderScale();
      v.play(false);
      v.adaptiveScale = true;
      const s = (performance.now() - t0) / 1000; const frames = v.frames - f0;
      return { frames_per_s: frames / s, scene_renders_per_s: (v.renders - r0) / s,
        page_work_ms_per_frame: (v.workMs - w0) / frames, render_scale: scale, frames };
    }, adaptive);
    const cpu1 = processCpuMs(browser.process().pid);
    // 3.5 s of playing, counted at the frame rate measured (the first 0.5 s included).
    const frames = r.frames_per_s * 3.5;
    r.cpu_ms_per_frame = Object.fromEntries(Object.keys(cpu1).map((k) => [k, +((cpu1[k] - (cpu0[k] ?? 0)) / frames).toFixed(2)]));
    delete r.frames;
    return r;
  };
  const fps = await playback(true);
  const fpsFull = await playback(false);
  const drive = await tab.evaluate(async () => {
    const v = window.hrimpactViewer;
    document.getElementById('drive').click();
    v.drive.target = 0.012;
    await new Promise((r) => setTimeout(r, 500));  // until contact
    const k0 = v.drive.ticks; const t0 = performance.now();
    await new Promise((r) => setTimeout(r, 3000));
    const rate = ((v.drive.ticks - k0) * 1000) / (performance.now() - t0);
    v.drive.stop();
    return { ticks_per_s: rate };
  });
  // The session alone, without the scene: 1000 driven ticks (1 s of a push at 0.1 m/s)
  // per sessionTicks call, as drive mode sends them.
  const session = await tab.evaluate(() => {
    const knots = new Float64Array(3000);
    for (let k = 0; k < 1000; ++k) { knots[3 * k] = k * 1e-3; knots[3 * k + 1] = 1e-4 * k; knots[3 * k + 2] = 0.1; }
    const rates = []; let last = null;
    for (let b = 0; b < 7; ++b) {
      window.hrimpact.sessionStart({ model: 'pmla', contact: 'unilateral', haptic_scale: 0.5, force_max: 20 });
      const t0 = performance.now();
      last = window.hrimpact.sessionTicks(knots);
      rates.push(1000 / ((performance.now() - t0) / 1000));
    }
    rates.sort((x, y) => x - y);
    return { median_ticks_per_s: rates[3], best_ticks_per_s: rates[6], ticks_accepted: last.count,
      final_force_N: last.last.force };
  });
  drive.session_alone = session;
  const nativeUs = native.models.pmla.samples;  // thread CPU time, median and best batch
  console.log(JSON.stringify({
    page_simulation_us: sim,
    page_simulation_json_path_us: simJson,
    page_simulation_page_request_us: simPage,
    native_simulation_us: { median_us: nativeUs.cpu_us, best_us: nativeUs.best_cpu_us },
    ratio_cpu: sim.cpu_us / nativeUs.cpu_us,
    ratio_median: sim.median_us / nativeUs.cpu_us,
    ratio_best: sim.best_us / nativeUs.best_cpu_us,
    ratio_cpu_page_request: simPage.cpu_us / nativeUs.cpu_us,
    renderer_main_threads: threads.length,
    playback_fps: fps,
    playback_fps_full_resolution: fpsFull,
    drive,
  }, null, 2));
} finally {
  await browser.close();
}
