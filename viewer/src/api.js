// window.hrimpact: the page's scripting API over the library compiled to WebAssembly.
// Every number comes from the C++ (bindings.cpp); this file only moves JSON and arrays.
import createHrimpactModule from 'hrimpact-wasm';

let mod = null;

// JSON has no NaN or Infinity (JSON.stringify writes null, which means "absent"): a
// non-finite number goes as its text, which the module refuses naming the field.
const finiteOrText = (key, v) => (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v);

// Calls a JSON-in / JSON-out binding; a {"error": ...} answer becomes a thrown Error.
function call(name, request) {
  if (!mod) throw new Error('hrimpact: not ready (await window.hrimpact.ready)');
  const text = mod[name](typeof request === 'string' ? request : JSON.stringify(request, finiteOrText));
  const out = JSON.parse(text);
  if (out && typeof out === 'object' && !Array.isArray(out) && 'error' in out &&
      Object.keys(out).length === 1) {
    throw new Error(out.error);
  }
  return out;
}

let columns = null;   // the sample columns, in the module's order
let layout = null;    // the binary request/answer layout (binary.hpp)
let codes = null;     // request field -> Map(name -> index)
let paramIndex = null; // model -> Map(parameter -> index)
let fieldSet = null;   // the request buffer's fields
const decoder = new TextDecoder();

function init(m) {
  mod = m;
  columns = JSON.parse(mod.sampleColumns());
  layout = call('binaryLayout', '{}');
  fieldSet = new Set(layout.request);
  codes = {};
  for (const [field, names] of Object.entries(layout.names)) codes[field] = new Map(names.map((n, i) => [n, i]));
  paramIndex = {};
  for (const [model, names] of Object.entries(layout.params)) paramIndex[model] = new Map(names.map((n, i) => [n, i]));
}

// Samples (count n, column-major at byte address ptr) as named arrays of numbers, copied
// out of the module's memory (a view would die with the next run or a memory growth).
// Plain arrays, not Float64Arrays: Chromium allocates a typed array's memory outside
// the JavaScript heap, which cost ~10x the copy itself per simulation.
function readSamples(ptr, n) {
  const h = mod.HEAPF64;
  const samples = {};
  for (let c = 0; c < columns.length; ++c) {
    const first = ptr / 8 + c * n;
    const col = new Array(n);
    for (let i = 0; i < n; ++i) col[i] = h[first + i];
    samples[columns[c]] = col;
  }
  return samples;
}

// The last JSON simulation's samples.
function lastSamples() {
  const flat = mod.samples();
  return readSamples(flat.byteOffset, mod.sampleCount());
}

// Writes a request into the module's request buffer (binary.hpp); false when a field is
// not one the buffer carries (a field it does not know, a string with a unit, an unknown
// name, a number that is not finite, a parameter that is not a number): such a request
// goes as JSON text, whose parser gives the same result or the refusal naming the field.
function encode(req) {
  if (typeof req !== 'object' || req === null || Array.isArray(req)) return false;
  for (const key of Object.keys(req)) if (key !== 'params' && !fieldSet.has(key)) return false;
  const heap = mod.HEAPF64;
  const base = layout.request_buffer / 8;
  const fields = layout.request;
  for (let i = 0; i < fields.length; ++i) {
    const v = req[fields[i]];
    let x = NaN;
    if (v === undefined || v === null) x = NaN;
    else if (i < 4) {
      const code = typeof v === 'string' ? codes[fields[i]].get(v) : undefined;
      if (code === undefined) return false;
      x = code;
    } else if (typeof v === 'number' && Number.isFinite(v)) x = v === 0 ? 0 : v;
    else return false;
    heap[base + i] = x;
  }
  const pbase = base + fields.length;
  heap.fill(NaN, pbase, pbase + layout.max_params);
  const params = req.params;
  if (params === undefined || params === null) return true;
  if (typeof params !== 'object' || Array.isArray(params)) return false;
  const index = paramIndex[req.model];
  for (const name of Object.keys(params)) {
    const v = params[name];
    if (v === undefined) continue;
    const i = index && index.get(name);
    if (i === undefined || typeof v !== 'number' || !Number.isFinite(v)) return false;
    heap[pbase + i] = v === 0 ? 0 : v;
  }
  return true;
}

// The answer of simulateBinary() (binary.hpp): the metrics object with the keys and
// values of `simulate --metrics-json`, and the samples.
function decode() {
  const h = mod.HEAPF64; const u8 = mod.HEAPU8;
  const hb = layout.header / 8;
  const [sp, n, np, kp, ep, ne, tp, tl] = h.subarray(hb, hb + 8);
  const texts = tl > 0 ? decoder.decode(u8.subarray(tp, tp + tl)).split('\x1f') : [];
  const keys = layout.metrics;
  const m = {};
  let ti = 0;
  for (let k = 0; k < keys.length; ++k) {
    const value = h[np / 8 + k];
    switch (u8[kp + k]) {
      case 1: m[keys[k]] = value; break;
      case 2: m[keys[k]] = null; break;
      case 3: m[keys[k]] = texts[ti++]; break;
      case 4: m[keys[k]] = texts.slice(ti, ti + value); ti += value; break;
      case 5: {
        const events = [];
        for (let e = 0; e < ne; ++e) {
          events.push({ joint: h[ep / 8 + 2 * e + 1], kind: texts[ti++], t: h[ep / 8 + 2 * e] });
        }
        m[keys[k]] = events;
        break;
      }
      default: break;
    }
  }
  return { metrics: m, samples: readSamples(sp, n) };
}

export const api = {
  /** How many simulations went through each path (binary request / JSON text). */
  paths: { binary: 0, json: 0 },
  ready: createHrimpactModule().then((m) => { init(m); return api; }),
  /** {model, contact, motion, depth, decel, speed, detect_force, latency, brake, after,
   *  retract_speed, t_end, dt, rtol, params} -> {metrics (simulate --metrics-json keys),
   *  samples {t, force, disp, vel, ...}}. Any other field is refused, naming it.
   *  Numbers and names go through the binary request; anything else as JSON text. */
  simulate(request) {
    if (!mod) throw new Error('hrimpact: not ready (await window.hrimpact.ready)');
    if (!encode(request)) return api.simulateJson(request);
    api.paths.binary += 1;
    const reason = mod.simulateBinary();
    if (reason) throw new Error(reason);
    return decode();
  },
  /** The same through the JSON request and the metrics' JSON text (MetricsJson()). */
  simulateJson(request) {
    api.paths.json += 1;
    const metrics = call('simulate', request);
    return { metrics, samples: lastSamples() };
  },
  /** The simulate request plus {region, site, area, allow_other_region, energy} -> the
   *  keys of `assess --json`. */
  assess(request) { return call('assess', request); },
  /** A model's parameters: [{name, unit, meaning, fitted, value}]. */
  defaults(model, contactLaw) {
    return call('defaults', contactLaw ? JSON.stringify({ model, contact_law: contactLaw }) : model);
  },
  /** Names of the bundled campaign experiments, their fitted parameters and ISO regions. */
  catalog() { return call('catalog', '{}'); },
  /** One bundled experiment, aligned on its contact onset: {name, depth, decel, t, force, ...}. */
  experiment(request) { return call('experiment', request); },
  /** Whether this build has the real-time session (drive mode). */
  hasSession() { return Boolean(mod && mod.sessionStart); },
  /** Drive mode: a real-time session {model, params, contact, haptic_scale, force_max}. */
  sessionStart(config) { return call('sessionStart', config); },
  /** Ticks (t, s, v) x n in one Float64Array -> {count, max_render_force, peak_force, last}. */
  sessionTicks(knots) {
    const k = knots instanceof Float64Array ? knots : Float64Array.from(knots);
    const n = Math.floor(k.length / 3);
    const chunk = mod.knotBuffer().length / 3;
    let out = null;
    let i = 0;
    do {
      // The ticks go through the module's knot buffer, a chunk at a time (no conversion).
      const m = Math.min(chunk, n - i);
      mod.knotBuffer().set(k.subarray(3 * i, 3 * (i + m)));
      const r = JSON.parse(mod.sessionTicksBuffered(m));
      if (r.error !== undefined) return r;
      out = out === null ? r : { count: out.count + r.count,
        max_render_force: Math.max(out.max_render_force, r.max_render_force),
        peak_force: r.peak_force, last: r.last };
      if (r.count < m) break;
      i += m;
    } while (i < n);
    return out;
  },
  /** Bytes of the module's heap in use (malloc's count; tests look for leaks). */
  heapInUse() { return mod.heapInUse(); },
  /** The drive's knots as a profile CSV. */
  profileCsv(knots) { return mod.profileCsv(knots); },
};
