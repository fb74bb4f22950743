// The control panel: scenario (with the tissue law and the robot's mass), motion, model parameters (with units), ISO region/site/area
// and the experiment overlay. It only builds the request object of window.hrimpact; the
// library validates every value (a refused value shows the library's message).

const el = (tag, attrs = {}, ...kids) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  for (const k of kids) e.append(k);
  return e;
};

function select(id, options, value) {
  const s = el('select', { id });
  for (const [v, label] of options) s.append(el('option', { value: v, text: label }));
  s.value = value;
  return s;
}

function row(label, input, unit = '') {
  return el('label', { class: 'row' }, el('span', { text: label }), input,
    el('span', { class: 'unit', text: unit }));
}

function number(id, value, step = 'any') {
  return el('input', { id, type: 'number', step, value: String(value) });
}

// Motion fields: [id, label, default, unit, request key, display -> request value].
const DECEL_FIELDS = [
  ['depth', 'stop depth h', 20, 'mm', (v) => v / 1000],  // SI numbers: the binary path
  ['decel', 'deceleration a', 3, 'm/s²', (v) => v],
];
const REACTIVE_FIELDS = [
  ['speed', 'contact speed v', 0.25, 'm/s', (v) => v],
  ['detect_force', 'detection force', 20, 'N', (v) => v],
  ['latency', 'latency', 10, 'ms', (v) => v / 1000],
  ['brake', 'braking decel.', 5, 'm/s²', (v) => v],
];

export class Controls {
  constructor(form, api, catalog, onChange) {
    this.form = form;
    this.api = api;
    this.catalog = catalog;
    this.onChange = onChange;
    this.build();
  }

  build() {
    const f = this.form;
    const scen = el('fieldset', {}, el('legend', { text: 'Scenario' }));
    scen.append(row('model', select('model', [['pmla', 'PMLA (1 DOF)'], ['human', 'human arm (2 DOF)']], 'pmla')));
    scen.append(row('contact', select('contact', [['bilateral', 'bilateral'], ['unilateral', 'unilateral']], 'bilateral')));
    scen.append(row('tissue law', select('contact_law', [['kelvin-voigt', 'Kelvin–Voigt (paper)'], ['hunt-crossley', 'Hunt–Crossley']], 'kelvin-voigt')));
    // Empty (∞): the prescribed robot of the paper; a mass makes it a body the arm slows.
    scen.append(row('robot mass', el('input', { id: 'robot_mass', type: 'number', step: 'any', min: '0', placeholder: '∞ (prescribed)' }), 'kg'));
    scen.append(row('drive force', el('input', { id: 'drive_force', type: 'number', step: 'any', min: '0', placeholder: '0' }), 'N'));
    const motionNames = { decel: 'decel (paper)', reactive: 'reactive (PFL)' };
    scen.append(row('motion', select('motion', this.catalog.motions.filter((m) => motionNames[m])
      .map((m) => [m, motionNames[m]]), 'decel')));
    // Empty: the library's settled window (the robot's stop + 0.5 s), as `simulate`
    // without --t-end.
    const tEnd = el('input', { id: 't_end', type: 'number', step: 'any', placeholder: 'settled' });
    scen.append(row('end time', tEnd, 's'));
    const decel = el('fieldset', { id: 'fs-decel' }, el('legend', { text: 'Motion: decel' }));
    for (const [id, label, v, unit] of DECEL_FIELDS) decel.append(row(label, number(id, v), unit));
    const reactive = el('fieldset', { id: 'fs-reactive' }, el('legend', { text: 'Motion: reactive' }));
    for (const [id, label, v, unit] of REACTIVE_FIELDS) reactive.append(row(label, number(`r_${id}`, v), unit));
    reactive.append(row('after stop', select('after', [['hold', 'hold'], ['retract', 'retract']], 'hold')));
    const params = el('fieldset', { id: 'fs-params' }, el('legend', { text: 'Model parameters' }));
    const iso = el('fieldset', {}, el('legend', { text: 'ISO/TS 15066 verdict' }));
    const regions = this.catalog.iso.regions;
    iso.append(row('body region', select('region', regions.map((r) => [r.id, r.name]), 'lower-arm')));
    iso.append(row('site', select('site', [], '')));
    iso.append(row('contact area', el('input', { id: 'area', type: 'number', step: 'any', placeholder: 'none' }), 'cm²'));
    const exp = el('fieldset', {}, el('legend', { text: 'Measured vs model' }));
    const opts = [['', 'no experiment']];
    for (const c of this.catalog.campaigns) {
      for (const n of c.experiments) opts.push([`${c.id}|${n}`, `${c.id} ${n}${c.synthetic ? ' (synthetic)' : ''}`]);
    }
    exp.append(row('experiment', select('experiment', opts, '')));
    exp.append(el('div', { class: 'detail', text: 'Choosing one loads its depth, deceleration and the fitted parameters.' }));
    f.append(scen, decel, reactive, params, iso, exp);
    this.fillSites();
    this.fillParams('pmla');
    this.showMotion();
    f.addEventListener('change', (ev) => this.changed(ev));
  }

  $(id) { return this.form.querySelector(`#${id}`); }

  fillSites() {
    const region = this.catalog.iso.regions.find((r) => r.id === this.$('region').value);
    const s = this.$('site');
    s.replaceChildren(el('option', { value: '', text: 'lowest pressure' }));
    for (const site of region.sites) s.append(el('option', { value: site.id, text: site.name }));
  }

  fillParams(model, values = null) {
    const fs = this.$('fs-params');
    fs.replaceChildren(el('legend', { text: `Model parameters (${model})` }));
    const law = this.$('contact_law').value;
    this.paramInfo = this.api.defaults(model, law === 'kelvin-voigt' ? undefined : law);
    for (const p of this.paramInfo) {
      const input = number(`p_${p.name}`, values ? values[p.name] : p.value);
      const r = row(p.name, input, p.unit);
      r.title = p.meaning;
      fs.append(r);
    }
  }

  showMotion() {
    const reactive = this.$('motion').value === 'reactive';
    this.$('fs-decel').hidden = reactive;
    this.$('fs-reactive').hidden = !reactive;
  }

  changed(ev) {
    const id = ev.target.id;
    if (id === 'model' || id === 'contact_law') this.fillParams(this.$('model').value);
    if (id === 'motion') this.showMotion();
    if (id === 'region') this.fillSites();
    if (id === 'experiment') this.loadExperiment();
    this.onChange();
  }

  loadExperiment() {
    const v = this.$('experiment').value;
    this.experiment = null;
    if (!v) return;
    const [campaign, name] = v.split('|');
    const c = this.catalog.campaigns.find((x) => x.id === campaign);
    const e = this.api.experiment({ campaign, name });
    this.experiment = e;
    this.$('model').value = c.model;
    this.$('motion').value = 'decel';
    this.$('contact_law').value = 'kelvin-voigt';  // the fits are of the paper's law
    this.$('depth').value = String(e.depth * 1000);
    this.$('decel').value = String(e.decel);
    this.fillParams(c.model, c.fitted);
    this.showMotion();
  }

  /** Parameter values as displayed ({name: number}). */
  params() {
    const out = {};
    for (const p of this.paramInfo) out[p.name] = Number(this.$(`p_${p.name}`).value);
    return out;
  }

  /** The request of window.hrimpact.simulate. */
  request() {
    const req = {
      model: this.$('model').value,
      contact: this.$('contact').value,
      motion: this.$('motion').value,
      params: this.params(),
    };
    if (this.$('t_end').value !== '') req.t_end = Number(this.$('t_end').value);
    // Only what differs from the paper's: a prescribed robot and Kelvin–Voigt are the
    // defaults of the request.
    if (this.$('contact_law').value !== 'kelvin-voigt') req.contact_law = this.$('contact_law').value;
    if (this.$('robot_mass').value !== '') req.robot_mass = Number(this.$('robot_mass').value);
    if (this.$('drive_force').value !== '') req.drive_force = Number(this.$('drive_force').value);
    const fields = req.motion === 'reactive' ? REACTIVE_FIELDS : DECEL_FIELDS;
    const prefix = req.motion === 'reactive' ? 'r_' : '';
    for (const [id, , , , toReq] of fields) req[id] = toReq(Number(this.$(`${prefix}${id}`).value));
    if (req.motion === 'reactive') req.after = this.$('after').value;
    return req;
  }

  /** The request of window.hrimpact.assess: simulate's and the body region's. */
  assessRequest() {
    const req = this.request();
    req.region = this.$('region').value;
    if (this.$('site').value) req.site = this.$('site').value;
    if (this.$('area').value !== '') req.area = Number(this.$('area').value);
    return req;
  }
}
