import { pathToFileURL } from 'node:url';
import { launchBrowser, openViewer } from './support.mjs';
const browser = await launchBrowser();
const { tab } = await openViewer(browser, pathToFileURL('/work/wt/viewer/out/viewer/index.html').href);
console.log(await tab.evaluate(async () => {
  const m = window.__mod;
  window.hrimpact.simulate({ model: 'pmla', depth: 0.02, decel: 3, t_end: 0.5, rtol: 1e-6 });
  const flat = m.samples(); const p = flat.byteOffset / 8; const N = flat.length; const n = N / 10;
  const opts = {
    f64set: () => { const a = new Float64Array(N); a.set(m.HEAPF64.subarray(p, p + N)); return a; },
    f64cols: () => { const o = []; for (let c = 0; c < 10; ++c) o.push(m.HEAPF64.slice(p + c * n, p + (c + 1) * n)); return o; },
    arrayloop: () => { const h = m.HEAPF64; const o = []; for (let c = 0; c < 10; ++c) { const a = new Array(n); for (let i = 0; i < n; ++i) a[i] = h[p + c * n + i]; o.push(a); } return o; },
    arrayfrom: () => { const o = []; for (let c = 0; c < 10; ++c) o.push(Array.from(m.HEAPF64.subarray(p + c * n, p + (c + 1) * n))); return o; },
    sim: () => m.simulateBinary(),
  };
  const res = {};
  for (let r = 0; r < 4; ++r) {
    for (const [k, f] of Object.entries(opts)) {
      for (let i = 0; i < 100; ++i) f();
      const t0 = performance.now(); for (let i = 0; i < 500; ++i) f();
      (res[k] ||= []).push(((performance.now() - t0) / 500 * 1000).toFixed(1));
      await new Promise((r) => setTimeout(r, 20));
    }
  }
  return JSON.stringify(res);
}));
await browser.close();
