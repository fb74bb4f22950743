// Shared by the viewer's browser test and benchmark: Debian's Chromium, headless, with
// software WebGL, and the page opened from file:// with every network request refused.
import puppeteer from 'puppeteer-core';

export const CHROMIUM = process.env.HRIMPACT_CHROMIUM || '/usr/bin/chromium';

export function launchBrowser() {
  return puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    // --no-sandbox: Chromium refuses to start its sandbox as root (CI containers);
    // SwiftShader for WebGL only (no GPU): with --use-angle=swiftshader the compositor
    // also runs on SwiftShader and every frame of the page costs ~3x more.
    args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader-webgl', '--enable-unsafe-swiftshader',
      '--window-size=1500,900', '--allow-file-access-from-files'],
    defaultViewport: { width: 1500, height: 900 },
  });
}

/** Opens the page offline; returns {tab, consoleErrors, blocked} once the viewer started. */
export async function openViewer(browser, url) {
  const tab = await browser.newPage();
  const consoleErrors = [];
  const blocked = [];
  tab.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  tab.on('pageerror', (e) => consoleErrors.push(String(e)));
  await tab.setOfflineMode(true);
  await tab.setRequestInterception(true);
  tab.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('file:') || u.startsWith('data:') || u.startsWith('blob:')) r.continue();
    else { blocked.push(u); r.abort(); }
  });
  await tab.goto(url, { waitUntil: 'load' });
  await tab.waitForFunction(() => window.hrimpactViewer && (window.hrimpactViewer.started ||
    document.getElementById('error').textContent), { timeout: 60000 });
  const err = await tab.evaluate(() => document.getElementById('error').textContent);
  if (err && !(await tab.evaluate(() => window.hrimpactViewer.started))) consoleErrors.push(err);
  // A few frames, so the scene has been drawn.
  await tab.evaluate(() => new Promise((r) => { let n = 0; const f = () => (++n >= 3 ? r() : requestAnimationFrame(f)); requestAnimationFrame(f); }));
  return { tab, consoleErrors, blocked };
}

export function relDiff(a, b) {
  if (a === b) return 0;
  return Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
}
