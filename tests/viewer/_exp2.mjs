import { pathToFileURL } from 'node:url';
import { launchBrowser, openViewer } from './support.mjs';
const browser = await launchBrowser();
const { tab } = await openViewer(browser, pathToFileURL('/work/wt/viewer/out/viewer/index.html').href);
const fn = () => {
  const T = (name, f, n = 2000) => { for (let i = 0; i < 200; ++i) f(); const t0 = performance.now(); for (let i = 0; i < n; ++i) f(); return `${name} ${((performance.now() - t0) / n * 1000).toFixed(2)} us`; };
  const out = [];
  let x = 0;
  out.push(T('js loop 1e5', () => { for (let i = 0; i < 1e5; ++i) x += i * 0.5; }, 200));
  out.push(T('new F64(500)', () => new Float64Array(500)));
  out.push(T('new F64(5010)', () => new Float64Array(5010)));
  out.push(T('new F64(50000)', () => new Float64Array(50000), 500));
  out.push(T('new Array(5010) fill', () => new Array(5010).fill(0)));
  return out.join('\n');
};
console.log('page:\n' + await tab.evaluate(fn));
console.log('node:\n' + fn.call());
await browser.close();
