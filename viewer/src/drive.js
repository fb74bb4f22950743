// Drive mode: the user pushes the robot into the arm (mouse wheel/drag on the gauge,
// arrow keys or a gamepad's stick). A real-time session of the library steps at 1 kHz:
// each animation frame sends the ticks due since the last frame in one batch (each tick
// exact, docs/model.md §10), the force gauge shows the render force, a gamepad rumbles.
// The drive is recorded as (t, s, v) knots and saved as a profile CSV that
// `hrimpact simulate --motion profile` replays.

const TICK = 1e-3;           // [s] 1 kHz
// Real time down to 2 frames per second; a tab stalled longer (hidden, a breakpoint) does
// not queue its whole stall as ticks.
const MAX_TICKS_PER_FRAME = 500;

const el = (tag, attrs = {}) => Object.assign(document.createElement(tag), attrs);

export class Drive {
  constructor({ api, scene, controls, panel, button, viewer }) {
    Object.assign(this, { api, scene, controls, panel, button, viewer });
    this.active = false;
    this.target = -0.005;  // commanded tool position s [m] (negative: above the arm)
    this.speedCmd = 0;     // from keys / gamepad [m/s]
    this._pending = [];
    this.build();
    button.addEventListener('click', () => (this.active ? this.stop() : this.start()));
    if (!api.hasSession()) {
      button.disabled = true;
      button.title = 'drive mode needs the library\'s real-time session, not in this build';
    }
  }

  build() {
    const p = this.panel;
    const row = (label, input, unit) => {
      const l = el('label'); l.append(`${label} `, input, ` ${unit} `); return l;
    };
    this.kappa = el('input', { type: 'number', value: '0.5', step: '0.05', min: '0.05', max: '1', id: 'haptic_scale' });
    this.fmax = el('input', { type: 'number', value: '20', step: '1', min: '0.1', id: 'force_max' });
    this.gauge = el('div', { className: 'gauge' });
    this.bar = el('div');
    this.gauge.append(this.bar);
    this.readout = el('div', { className: 'detail' });
    this.save = el('button', { type: 'button', textContent: 'Save drive as profile CSV' });
    this.save.addEventListener('click', () => this.download());
    p.append(row('haptic scale κ', this.kappa, ''), row('device limit F_max', this.fmax, 'N'),
      el('div', { className: 'detail', textContent: 'Push: mouse wheel or drag up/down on the scene with Shift, ↑/↓ keys, gamepad left stick. Contact is unilateral.' }),
      this.gauge, this.readout, this.save);
    window.addEventListener('keydown', (e) => {
      if (!this.active) return;
      if (e.key === 'ArrowDown') this.speedCmd = 0.1;
      if (e.key === 'ArrowUp') this.speedCmd = -0.1;
    });
    window.addEventListener('keyup', (e) => {
      if (e.key === 'ArrowDown' || e.key === 'ArrowUp') this.speedCmd = 0;
    });
    this.scene.renderer.domElement.addEventListener('wheel', (e) => {
      if (!this.active) return;
      e.preventDefault();
      this.target += Math.sign(e.deltaY) * 0.0005;
    }, { passive: false });
  }

  /** Starts a session with the controls' model and parameters (unilateral contact). */
  start() {
    const req = this.controls.request();
    this.config = {
      model: req.model, params: req.params, contact: 'unilateral',
      haptic_scale: Number(this.kappa.value), force_max: Number(this.fmax.value),
    };
    this.api.sessionStart(this.config);
    this.active = true;
    this.panel.hidden = false;
    this.button.classList.add('on');
    this.target = -0.005;
    this.s = this.target; this.v = 0;
    this.k = -1;          // session tick index; -1: not in contact yet (no session time)
    this.knots = [];
    this._pending = [];
    this.wallDebt = 0;
    this.maxRender = 0;
    this.peak = 0;
    this.ticks = 0;
    this.last = null;
  }

  stop() {
    this.active = false;
    this.button.classList.remove('on');
    this.panel.hidden = true;
  }

  // One 1 ms step of the commanded tool: it follows the target at up to 0.3 m/s. Until
  // the tool first reaches the arm (s = 0) nothing touches it, so the session starts
  // there: its first tick is (0, 0, v) at the crossing, then one tick per millisecond.
  // The knots are then exactly a profile of docs/model.md §9.3 (t_0 = 0, s_0 = 0).
  advanceCommand() {
    this.target += this.speedCmd * TICK;
    const pads = navigator.getGamepads ? navigator.getGamepads() : [];
    for (const g of pads) if (g && Math.abs(g.axes[1]) > 0.1) this.target += g.axes[1] * 0.1 * TICK;
    this.target = Math.max(-0.03, Math.min(0.04, this.target));
    const v = Math.max(-0.3, Math.min(0.3, (this.target - this.s) / 0.02));
    const next = this.s + v * TICK;
    this.v = v;
    if (this.k < 0) {
      if (next < 0 || v <= 0) { this.s = next; return; }
      this.s = 0; this.k = 0;  // contact: the crossing is the first knot
    } else {
      this.s = next; this.k += 1;
    }
    const t = this.k * TICK;
    this.knots.push(t, this.s, this.v);
    this._pending.push(t, this.s, this.v);
  }

  // Sends the queued ticks in one call; returns the last tick's result.
  flush() {
    if (this._pending.length === 0) return this.last;
    const batch = this.api.sessionTicks(new Float64Array(this._pending));
    this._pending = [];
    this.ticks += batch.count;
    this.maxRender = Math.max(this.maxRender, batch.max_render_force);
    this.peak = batch.peak_force;
    this.last = batch.last;
    return this.last;
  }

  /** Peak contact force of the drive so far [N] (the session's, on its dense output). */
  peakForce() { return this.peak; }

  /** One animation frame: the ticks due for `dtWall` seconds of wall time. */
  frame(dtWall) {
    this.wallDebt = Math.min(this.wallDebt + dtWall, MAX_TICKS_PER_FRAME * TICK);
    while (this.wallDebt >= TICK) {
      this.advanceCommand();
      this.wallDebt -= TICK;
    }
    const r = this.flush();
    const fmax = Number(this.fmax.value);
    // Before contact the arm rests: only the tool moves.
    const st = r ?? { s: this.s, x: 0, force: 0, render_force: 0, phi1: 0, phi2: 0, t: 0, status: 'approach' };
    if (!r) st.s = this.s;
    this.viewer.driveResult = st;
    this.scene.pose(st, fmax / Number(this.kappa.value));
    this.bar.style.width = `${Math.min(100, (100 * st.render_force) / fmax)}%`;
    this.readout.textContent = `t ${st.t.toFixed(3)} s   s ${(st.s * 1e3).toFixed(2)} mm   F ${st.force.toFixed(2)} N   render ${st.render_force.toFixed(2)} N (max ${this.maxRender.toFixed(2)})   ${st.status}`;
    this.rumble(st.render_force / fmax);
  }

  rumble(level) {
    if (level <= 0.02 || !navigator.getGamepads) return;
    for (const g of navigator.getGamepads()) {
      const act = g && g.vibrationActuator;
      if (act && act.playEffect) {
        act.playEffect('dual-rumble', { duration: 40, strongMagnitude: Math.min(1, level), weakMagnitude: Math.min(1, level) })
          .catch(() => {});
      }
    }
  }

  /** The drive's knots (t, s, v) from contact as a profile CSV. */
  profileCsv() {
    return this.api.profileCsv(new Float64Array(this.knots));
  }

  download() {
    const blob = new Blob([this.profileCsv()], { type: 'text/csv' });
    const a = el('a', { href: URL.createObjectURL(blob), download: 'drive-profile.csv' });
    a.click();
  }
}
