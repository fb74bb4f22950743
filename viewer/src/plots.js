// Time plots on a 2D canvas: the model's curve, an optional measured overlay and a time
// cursor. The curves are drawn once per simulation; the cursor is a thin element over
// the canvas that playback only moves (a compositor transform: no canvas is redrawn
// per frame).

const PAD = { l: 52, r: 10, t: 20, b: 26 };

function niceStep(range, target) {
  const raw = range / target;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const n = raw / mag;
  return (n < 1.5 ? 1 : n < 3.5 ? 2 : n < 7.5 ? 5 : 10) * mag;
}

export class Plot {
  constructor(canvas, { title, unit, scale = 1 }) {
    this.canvas = canvas;
    this.title = title;
    this.unit = unit;
    this.scale = scale; // display scale of the values (e.g. 1000 for m -> mm)
    this.series = [];
    this.cursor = 0;
    this.redraws = 0; // counts full redraws (tests: a control change redraws)
    const box = document.createElement('div');
    box.className = 'plotbox';
    canvas.replaceWith(box);
    box.append(canvas);
    this.cursorEl = document.createElement('div');
    this.cursorEl.className = 'cursor';
    box.append(this.cursorEl);
    this.cursorX = NaN;
  }

  /** series: [{t, y, color, label, dots}] (typed arrays or arrays, seconds / SI). */
  setSeries(series, tMax) {
    this.series = series;
    this.tMax = tMax;
    this.render();
  }

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(50, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(50, Math.round(this.canvas.clientHeight * dpr));
    this.canvas.width = w; this.canvas.height = h;
    this.dpr = dpr;
  }

  render() {
    this.resize();
    const g = this.canvas.getContext('2d');
    const { width: w, height: h } = this.canvas;
    const d = this.dpr;
    g.clearRect(0, 0, w, h);
    let yMin = Infinity; let yMax = -Infinity;
    for (const s of this.series) {
      for (let i = 0; i < s.t.length; ++i) {
        if (s.t[i] < 0 || s.t[i] > this.tMax) continue;
        const v = s.y[i] * this.scale;
        if (v < yMin) yMin = v;
        if (v > yMax) yMax = v;
      }
    }
    if (!Number.isFinite(yMin)) { yMin = 0; yMax = 1; }
    if (yMax - yMin < 1e-12) { yMax += 1; yMin -= 1; }
    const span = yMax - yMin;
    yMin -= 0.05 * span; yMax += 0.05 * span;
    const x0 = PAD.l * d; const x1 = w - PAD.r * d; const y0 = h - PAD.b * d; const y1 = PAD.t * d;
    this.map = { x0, x1, y0, y1 };
    const X = (t) => x0 + (t / this.tMax) * (x1 - x0);
    const Y = (v) => y0 - ((v - yMin) / (yMax - yMin)) * (y0 - y1);
    g.font = `${11 * d}px system-ui, sans-serif`;
    g.strokeStyle = '#2d3440'; g.fillStyle = '#8d99a8'; g.lineWidth = d;
    const ys = niceStep(yMax - yMin, 5);
    for (let v = Math.ceil(yMin / ys) * ys; v <= yMax; v += ys) {
      g.beginPath(); g.moveTo(x0, Y(v)); g.lineTo(x1, Y(v)); g.stroke();
      g.fillText(Number(v.toPrecision(6)).toString(), 4 * d, Y(v) + 4 * d);
    }
    const ts = niceStep(this.tMax * 1000, 6);
    for (let t = 0; t <= this.tMax * 1000 + 1e-9; t += ts) {
      g.beginPath(); g.moveTo(X(t / 1000), y0); g.lineTo(X(t / 1000), y1); g.stroke();
      g.fillText(`${Number(t.toPrecision(6))}`, X(t / 1000) - 8 * d, h - 8 * d);
    }
    g.fillStyle = '#cfd8e3';
    g.fillText(`${this.title} [${this.unit}]`, x0, 13 * d);
    g.fillText('t [ms]', x1 - 34 * d, y0 - 4 * d);
    let lx = x1;
    for (const s of [...this.series].reverse()) {
      const tw = g.measureText(s.label).width;
      lx -= tw + 22 * d;
      g.fillStyle = s.color; g.fillRect(lx, 6 * d, 12 * d, 3 * d);
      g.fillText(s.label, lx + 15 * d, 13 * d);
    }
    for (const s of this.series) {
      g.strokeStyle = s.color; g.fillStyle = s.color; g.lineWidth = 1.6 * d;
      if (s.dots) {
        for (let i = 0; i < s.t.length; ++i) {
          if (s.t[i] < 0 || s.t[i] > this.tMax) continue;
          g.fillRect(X(s.t[i]) - d, Y(s.y[i] * this.scale) - d, 2 * d, 2 * d);
        }
        continue;
      }
      g.beginPath();
      let started = false;
      for (let i = 0; i < s.t.length; ++i) {
        if (s.t[i] < 0 || s.t[i] > this.tMax) continue;
        const px = X(s.t[i]); const py = Y(s.y[i] * this.scale);
        if (started) g.lineTo(px, py); else { g.moveTo(px, py); started = true; }
      }
      g.stroke();
    }
    this.redraws += 1;
    const c = this.cursorEl.style;
    c.top = `${this.canvas.clientTop + y1 / d}px`;
    c.height = `${(y0 - y1) / d}px`;
    this.cursorX = NaN;
    this.drawCursor(this.cursor);
  }

  /** Moves the time cursor to t [s] (CSS pixels over the canvas; nothing redrawn). */
  drawCursor(t) {
    this.cursor = t;
    if (!this.map) return;
    const { x0, x1 } = this.map;
    const x = this.canvas.clientLeft + (x0 + (Math.min(t, this.tMax) / this.tMax) * (x1 - x0)) / this.dpr;
    const px = Math.round(x * 4) / 4;
    if (px === this.cursorX) return;
    this.cursorX = px;
    this.cursorEl.style.transform = `translateX(${px}px)`;
  }
}
