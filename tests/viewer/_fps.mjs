import { pathToFileURL } from 'node:url';
import { launchBrowser, openViewer } from './support.mjs';
const browser = await launchBrowser();
const { tab } = await openViewer(browser, pathToFileURL('/work/wt/viewer/out/viewer/index.html').href);
async function fps(label, setup) {
  const r = await tab.evaluate(async (setup) => {
    const v = window.hrimpactViewer;
    eval(setup);
    await new Promise((r) => setTimeout(r, 300));
    const f0 = v.frames; const t0 = performance.now();
    await new Promise((r) => setTimeout(r, 2000));
    return ((v.frames - f0) * 1000) / (performance.now() - t0);
  }, setup);
  console.log(label.padEnd(40), r.toFixed(1));
}
await fps('idle', '');
await fps('playing', 'v.play(true)');
await fps('playing, no plot cursor/DOM', 'window._dc = v.plots.force.drawCursor; for (const p of Object.values(v.plots)) p.drawCursor = () => {}');
await fps('playing, raw clear', 'const gl = v.scene.renderer.getContext(); v.scene.render = () => { gl.clearColor(Math.random(), 0, 0, 1); gl.clear(gl.COLOR_BUFFER_BIT); return true; }');
await fps('playing, no render', 'v.scene.render = () => false');
await browser.close();
