import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';
for (const extra of [[], ['--js-flags=--no-liftoff']]) {
  const browser = await puppeteer.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader-webgl', '--enable-unsafe-swiftshader', '--window-size=1500,900', ...extra], defaultViewport: { width: 1500, height: 900 } });
  const tab = await browser.newPage();
  await tab.goto(pathToFileURL('/work/wt/viewer/out/viewer/index.html').href);
  await tab.waitForFunction(() => window.hrimpactViewer && window.hrimpactViewer.started, { timeout: 60000 });
  console.log(extra.join(' ') || 'default', await tab.evaluate(async () => {
    const m = window.__mod;
    window.hrimpact.simulate({ model: 'pmla', depth: 0.02, decel: 3, t_end: 0.5, rtol: 1e-6 });
    const T = (f, n = 1000) => { const t0 = performance.now(); for (let i = 0; i < n; ++i) f(); return ((performance.now() - t0) / n * 1000).toFixed(1); };
    const out = [];
    for (let r = 0; r < 6; ++r) { out.push(T(() => m.simulateBinary())); await new Promise((r) => setTimeout(r, 300)); }
    return out.join(' ');
  }));
  await browser.close();
}
