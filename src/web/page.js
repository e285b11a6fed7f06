// The gyrochain page: the design's inputs, the CLI's analyses through the module (src/web/
// bindings.cpp, JSON text in and out), the summary, plots and panels. Every result element
// carries data-key (the CLI's JSON key, dotted for nested keys) and data-value (full precision),
// inside a container whose data-command names the CLI command (docs/web.md).
'use strict';

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));

// ---- formatting: units on every number -------------------------------------------------------
const PREFIXES = [[1e12, 'T'], [1e9, 'G'], [1e6, 'M'], [1e3, 'k'], [1, ''], [1e-3, 'm'], [1e-6, 'µ'], [1e-9, 'n'], [1e-12, 'p'], [1e-15, 'f']];
function trim(s) { return s.includes('e') ? s : s.replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, ''); }
function eng(v, unit, digits = 4) {
  if (v === null || v === undefined) return '—';
  if (!isFinite(v)) return String(v) + ' ' + unit;
  if (v === 0) return '0 ' + unit;
  const a = Math.abs(v);
  for (const [s, p] of PREFIXES) if (a >= s * 0.9999995) return trim((v / s).toPrecision(digits)) + ' ' + p + unit;
  return v.toExponential(digits - 1) + ' ' + unit;
}
function num(v, unit, digits = 5) {
  if (v === null || v === undefined) return '—';
  return trim(Number(v).toPrecision(digits)) + (unit ? ' ' + unit : '');
}
const DPS = '°/s';

// ---- JSON pointers into the design object ----------------------------------------------------
function ptrParts(p) { return p.split('/').slice(1); }
function getPtr(obj, p) {
  let o = obj;
  for (const k of ptrParts(p)) { if (o === null || typeof o !== 'object' || !(k in o)) return undefined; o = o[k]; }
  return o;
}
function setPtr(obj, p, v) {
  const ks = ptrParts(p);
  let o = obj;
  for (const k of ks.slice(0, -1)) {
    if (typeof o[k] !== 'object' || o[k] === null) { if (v === undefined) return; o[k] = {}; }
    o = o[k];
  }
  if (v === undefined) delete o[ks[ks.length - 1]]; else o[ks[ks.length - 1]] = v;
}
function valueAt(obj, dotted) {
  let o = obj;
  for (const k of dotted.split('.')) { if (o === null || o === undefined) return undefined; o = o[k]; }
  return o;
}

// ---- state ----------------------------------------------------------------------------------
const G = window.gyrochain = { ready: false, timings: { info_ms: [], response_ms: [], step_ms: [], recompute_ms: [], step_metrics_ms: [], deferred_ms: [] } };
let M, parts, designs;
let state = null;        // {origin, design}: the last good design
let curves = { response: null, step: null };

function text() { return JSON.stringify(state.design); }
function call(name, ...args) { return JSON.parse(M[name](...args)); }

// ---- the inputs -----------------------------------------------------------------------------
function fillInputs(design) {
  fillPointerInputs(design);
  renderStageList();
}
function fillPointerInputs(design) {
  for (const el of $$('[data-pointer]')) {
    const p = el.dataset.pointer;
    if (p === '/part') { fillPartPicker(design.part); continue; }
    const v = getPtr(design, p);
    if (el.dataset.json) el.value = v === undefined ? '' : JSON.stringify(v, null, 1).replace(/\n\s*/g, ' ').replace(/\}, \{/g, '},\n{');
    else if (el.tagName === 'SELECT') el.value = v === undefined ? el.options[0].value : String(v);
    else el.value = v === undefined ? '' : String(v);
  }
}
function fillPartPicker(part) {
  const sel = $('#part');
  sel.innerHTML = '';
  for (const name of Object.keys(parts)) sel.add(new Option(JSON.parse(parts[name]).model + ' (' + name + ')', name));
  if (typeof part === 'string') sel.value = part;
  else { sel.add(new Option('embedded: ' + ((part && (part.model || part.base)) || 'part object'), '__embedded')); sel.value = '__embedded'; }
}
// The design the inputs describe: the last good one with the inputs' values written in. An empty
// optional value (REXT, RNULL) removes the component; an empty tolerance takes the default.
function designFromInputs() {
  const d = structuredClone(state.design);
  const jsonErrors = [];
  for (const el of $$('[data-pointer]')) {
    const p = el.dataset.pointer;
    if (p === '/part') { if (el.value !== '__embedded') d.part = el.value; continue; }
    const t = el.value.trim();
    if (el.dataset.json) {
      if (t === '') setPtr(d, p, undefined);
      else try { setPtr(d, p, JSON.parse(t)); } catch (e) { jsonErrors.push({ field: p, error: p.slice(1) + ': not valid JSON: ' + e.message }); }
    } else if (t === '') setPtr(d, p, undefined);
    else if (el.classList.contains('tol') && t !== '' && isFinite(Number(t))) setPtr(d, p, Number(t));
    else setPtr(d, p, t);
  }
  for (const el of $$('[data-optional]')) if (el.value.trim() === '') setPtr(d, el.dataset.optional, undefined);
  return { design: d, jsonErrors };
}

// ---- the stage list: the stages as fields, beside their JSON ---------------------------------
// Each row edits one element of the stages array (designs/README.md): its name, its nodes, its
// value (a VCVS's or op-amp's gain, an op-amp's GBW) and a resistor's or capacitor's tolerance.
// An edit writes the array into the stages' JSON textarea, which stays what the design is read
// from, and recomputes; a key the row does not show (an op-amp's swing, a source note) is kept.
const STAGE_FIELDS = {
  resistor: [['/nodes/0', 'node'], ['/nodes/1', 'node'], ['/value', 'value'], ['/tolerance_percent', 'tol']],
  capacitor: [['/nodes/0', 'node'], ['/nodes/1', 'node'], ['/value', 'value'], ['/tolerance_percent', 'tol']],
  vsource: [['/nodes/0', 'node'], ['/nodes/1', 'node'], ['/value', 'value']],
  isource: [['/nodes/0', 'node'], ['/nodes/1', 'node'], ['/value', 'value']],
  vcvs: [['/nodes/0', 'node'], ['/nodes/1', 'node'], ['/control/0', 'node'], ['/control/1', 'node'], ['/gain', 'value']],
  opamp: [['/in_p', 'node'], ['/in_n', 'node'], ['/out', 'node'], ['/gain', 'value'], ['/gbw_hz', 'value']],
};
const STAGE_LABEL = { '/nodes/0': 'node p', '/nodes/1': 'node n', '/control/0': 'control +', '/control/1': 'control −',
  '/in_p': 'in+', '/in_n': 'in−', '/out': 'out', '/value': 'value', '/gain': 'gain', '/gbw_hz': 'GBW (Hz)', '/tolerance_percent': 'tolerance (%)' };
// The stages as the textarea has them; null when its text is not a JSON array.
function stagesFromText() {
  const t = $('#stages').value.trim();
  if (t === '') return [];
  try { const a = JSON.parse(t); return Array.isArray(a) ? a : null; } catch (e) { return null; }
}
function stagesToText(stages) {
  $('#stages').value = stages.length ? JSON.stringify(stages, null, 1).replace(/\n\s*/g, ' ').replace(/\}, \{/g, '},\n{') : '';
}
function renderStageList() {
  const stages = stagesFromText();
  const tb = $('#stage-list tbody');
  tb.replaceChildren();
  $('#stage-list').classList.toggle('stale', stages === null);
  $('#stage-list').classList.toggle('empty', !stages || stages.length === 0);
  if (stages === null) return;
  stages.forEach((st, i) => {
    const tr = document.createElement('tr');
    const type = document.createElement('td');
    type.textContent = { resistor: 'R', capacitor: 'C', vsource: 'V', isource: 'I', vcvs: 'E', opamp: 'op' }[st.type] || String(st.type ?? '?');
    type.title = String(st.type ?? '');
    const name = document.createElement('td'); name.append(stageInput(i, '/name', st.name, 'name', `stage ${i + 1} name`));
    const nodes = document.createElement('td'), value = document.createElement('td'), tol = document.createElement('td');
    for (const [ptr, kind] of STAGE_FIELDS[st.type] || []) {
      const el = stageInput(i, ptr, getPtr(st, ptr), kind, `stage ${i + 1} (${st.name || st.type}) ${STAGE_LABEL[ptr]}`);
      (kind === 'node' ? nodes : kind === 'tol' ? tol : value).append(el);
    }
    const del = document.createElement('td'), b = document.createElement('button');
    b.type = 'button'; b.textContent = '✕'; b.title = 'Remove this stage';
    b.setAttribute('aria-label', `remove stage ${i + 1} (${st.name || st.type})`);
    b.addEventListener('click', () => { const a = stagesFromText(); if (a) { a.splice(i, 1); stagesToText(a); renderStageList(); onInput(); } });
    del.append(b);
    tr.append(type, name, nodes, value, tol, del);
    tb.append(tr);
  });
}
function stageInput(i, ptr, v, kind, label) {
  const el = document.createElement('input');
  el.value = v === undefined || v === null ? '' : String(v);
  el.dataset.stagePtr = `/stages/${i}${ptr}`;
  el.className = kind;
  el.setAttribute('aria-label', label);
  el.addEventListener('input', () => {
    const a = stagesFromText();
    if (!a || !a[i]) return;
    const t = el.value.trim();
    // A gain or a tolerance is a number in the file; a value keeps its engineering text ("10k").
    const numeric = ptr === '/gain' || ptr === '/tolerance_percent';
    setPtr(a[i], ptr, t === '' ? undefined : numeric && isFinite(Number(t)) ? Number(t) : t);
    stagesToText(a);
    onInput();
  });
  return el;
}
// A new element of `type`, on the output node, named with the first free NAME<n>.
function addStage(type) {
  const a = stagesFromText();
  if (!a) return;
  const names = new Set(a.map(e => String(e.name || '').toUpperCase()));
  const prefix = { resistor: 'R', capacitor: 'C', vsource: 'V', isource: 'I', vcvs: 'E', opamp: 'U' }[type];
  let n = 1;
  while (names.has(`${prefix}S${n}`)) n++;
  const name = `${prefix}S${n}`, node = state.design.output || 'rateout', fresh = `n${name.toLowerCase()}`;
  const e = { resistor: { type, name, nodes: [node, 'gnd'], value: '100k', tolerance_percent: 1 },
              capacitor: { type, name, nodes: [node, 'gnd'], value: '1n', tolerance_percent: 10 },
              vsource: { type, name, nodes: [fresh, 'gnd'], value: '2.5' },
              isource: { type, name, nodes: [node, 'gnd'], value: '0' },
              vcvs: { type, name, nodes: [fresh, 'gnd'], control: [node, 'gnd'], gain: 1 },
              opamp: { type, name, in_p: node, in_n: fresh, out: fresh, gain: 100000, gbw_hz: '1Meg' } }[type];
  a.push(e);
  stagesToText(a);
  renderStageList();
  onInput();
}

// ---- errors: the CLI's message next to its field ---------------------------------------------
function clearErrors(scope) {
  for (const e of $$('.err[data-for]')) if (!scope || scope(e.dataset.for)) e.textContent = '';
  for (const e of $$(".bad")) if (!scope || scope(e.dataset.pointer || e.dataset.stagePtr || e.id)) e.classList.remove("bad");
}
function showError(r) {
  const field = r.field || '';
  let best = null;
  for (const e of $$('.err[data-for]')) {
    const f = e.dataset.for;
    if (f && (field === f || field.startsWith(f + '/')) && (!best || f.length > best.dataset.for.length)) best = e;
  }
  (best || $('#design-error')).textContent = r.error;
  for (const el of $$('[data-pointer]')) if (field && (el.dataset.pointer === field || field.startsWith(el.dataset.pointer + '/'))) el.classList.add('bad');
  for (const el of $$('[data-stage-ptr]')) if (field && (el.dataset.stagePtr === field || field.startsWith(el.dataset.stagePtr + '/'))) el.classList.add('bad');
  G.lastError = r;
}

// ---- results --------------------------------------------------------------------------------
// A result element: the CLI's JSON key and its full-precision value (docs/web.md, the data-key
// contract), showing the rounded text.
function valueElement(tag, key, value, shown) {
  const e = document.createElement(tag);
  e.dataset.key = key;
  e.dataset.value = typeof value === 'string' ? value : JSON.stringify(value);
  e.textContent = shown;
  return e;
}
const cell = (key, value, shown) => valueElement('td', key, value, shown);
const valueSpan = (key, value, shown) => valueElement('span', key, value, shown);
function row(tbody, label, key, value, shown) {
  const tr = document.createElement('tr');
  const th = document.createElement('td');
  th.textContent = label;
  tr.append(th, cell(key, value, shown));
  tbody.append(tr);
}
function limitText(l) { return l ? `${l.limit} (${l.key} = ${num(l.limit_v, 'V', 4)} at node ${l.node})` : 'no limit'; }

function renderSummary(j) {
  const tb = $('#summary tbody');
  tb.innerHTML = '';
  $('#summary-design').textContent = `${j.design} (${j.model}), output at node ${j.output_node}`;
  row(tb, 'design', 'design', j.design, j.design);
  row(tb, 'part', 'model', j.model, j.model);
  row(tb, 'output node', 'output_node', j.output_node, j.output_node);
  row(tb, 'sensitivity', 'sensitivity_mv_per_dps', j.sensitivity_mv_per_dps, num(j.sensitivity_mv_per_dps, 'mV/(°/s)', 6));
  row(tb, 'null', 'null_v', j.null_v, num(j.null_v, 'V', 6));
  row(tb, `range min (node ${j.output_node})`, 'range_min_dps', j.range_min_dps, num(j.range_min_dps, DPS, 5));
  row(tb, `range max (node ${j.output_node})`, 'range_max_dps', j.range_max_dps, num(j.range_max_dps, DPS, 5));
  row(tb, 'min set by', 'range_limit_min', j.range_limit_min, limitText(j.range_limit_min));
  row(tb, 'max set by', 'range_limit_max', j.range_limit_max, limitText(j.range_limit_max));
  row(tb, 'bandwidth (chain −3 dB)', 'bandwidth_hz', j.bandwidth_hz, eng(j.bandwidth_hz, 'Hz'));
  row(tb, 'f_mid (CMID pole)', 'f_mid_hz', j.f_mid_hz, eng(j.f_mid_hz, 'Hz'));
  row(tb, 'f_out (output pole)', 'f_out_hz', j.f_out_hz, eng(j.f_out_hz, 'Hz'));
  row(tb, 'poles', 'poles_hz', j.poles_hz, j.poles_hz.length ? j.poles_hz.map(p => eng(p, 'Hz')).join(', ') : 'none');
  row(tb, "ROUT'", 'rout_eff_ohm', j.rout_eff_ohm, eng(j.rout_eff_ohm, 'Ω', 6));
  row(tb, 'noise', 'noise_rms_dps', j.noise_rms_dps, j.noise_rms_dps === null ? '—' : num(j.noise_rms_dps, '°/s rms', 4));
  row(tb, 'noise bandwidth', 'noise_bandwidth_hz', j.noise_bandwidth_hz, j.noise_bandwidth_hz === null ? '—' : eng(j.noise_bandwidth_hz, 'Hz'));
  if (j.adc) {
    const a = j.adc;
    row(tb, 'ADC', 'adc.bits', a.bits, `${a.bits} bits, ${num(a.min_v, 'V')} to ${num(a.max_v, 'V')}, node ${a.output_node}`);
    row(tb, 'ADC sample rate', 'adc.sample_rate_hz', a.sample_rate_hz, eng(a.sample_rate_hz, 'Hz'));
    row(tb, 'LSB', 'adc.lsb_v', a.lsb_v, eng(a.lsb_v, 'V'));
    row(tb, 'LSB (rate)', 'adc.lsb_dps', a.lsb_dps, num(a.lsb_dps, DPS, 4));
    row(tb, 'codes per °/s', 'adc.codes_per_dps', a.codes_per_dps, num(a.codes_per_dps, 'codes/(°/s)', 4));
    row(tb, 'null', 'adc.null_codes', a.null_codes, num(a.null_codes, 'codes', 6));
    row(tb, 'span used', 'adc.span_used_percent', a.span_used_percent, num(a.span_used_percent, '%', 4));
    row(tb, 'attenuation at fs/2', 'adc.attenuation_nyquist_db', a.attenuation_nyquist_db, num(a.attenuation_nyquist_db, 'dB', 4));
    row(tb, 'noise total', 'adc.noise_total_dps', a.noise_total_dps, num(a.noise_total_dps, '°/s rms', 4));
    row(tb, 'noise', 'adc.noise_rms_lsb', a.noise_rms_lsb, num(a.noise_rms_lsb, 'LSB rms', 4));
    row(tb, 'effective resolution', 'adc.effective_bits', a.effective_bits, num(a.effective_bits, 'bits', 3));
  }
  const w = $('#warnings');
  w.innerHTML = '';
  for (const t of j.warnings) { const li = document.createElement('li'); li.textContent = 'warning: ' + t; w.append(li); }
  w.dataset.key = 'warnings';
  w.dataset.value = JSON.stringify(j.warnings);
}

// ---- plots (SVG, no library) ----------------------------------------------------------------
function niceTicks(lo, hi, n = 5) {
  if (!(hi > lo)) { hi = lo + 1; lo -= 1; }
  const raw = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map(m => m * mag).find(s => s >= raw);
  const t = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return t;
}
// One panel: x (log or linear) against one or two y series, with its axes and units.
function panel(o) {
  const W = 620, H = o.height || 170, L = 58, R = 10, T = 8, B = 30;
  const xs = o.x, xl = o.logx ? Array.from(xs, Math.log10) : xs;
  const x0 = xl[0], x1 = xl[xl.length - 1];
  let y0 = Infinity, y1 = -Infinity;
  for (const ys1 of o.y) for (const v of ys1) if (isFinite(v)) { if (v < y0) y0 = v; if (v > y1) y1 = v; }
  const yt = niceTicks(y0, y1);
  y0 = Math.min(y0, yt[0]); y1 = Math.max(y1, yt[yt.length - 1]);
  const X = v => L + (v - x0) / (x1 - x0 || 1) * (W - L - R);
  const Y = v => T + (1 - (v - y0) / (y1 - y0 || 1)) * (H - T - B);
  let s = `<svg viewBox="0 0 ${W} ${H}" xmlns="http://www.w3.org/2000/svg">`;
  const xt = o.logx ? (() => { const t = []; for (let d = Math.ceil(x0); d <= Math.floor(x1); d++) t.push(d); return t; })() : niceTicks(x0, x1, 6);
  for (const t of xt) s += `<line class="grid" x1="${X(t)}" x2="${X(t)}" y1="${T}" y2="${H - B}"/><text x="${X(t)}" y="${H - B + 13}" text-anchor="middle">${o.logx ? eng(Math.pow(10, t), '') : num(t, '', 3)}</text>`;
  for (const t of yt) s += `<line class="grid" x1="${L}" x2="${W - R}" y1="${Y(t)}" y2="${Y(t)}"/><text x="${L - 4}" y="${Y(t) + 4}" text-anchor="end">${num(t, '', 4)}</text>`;
  s += `<rect class="axis" x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}"/>`;
  o.y.forEach((ys1, k) => {
    let pts = '';
    for (let i = 0; i < ys1.length; i++) pts += (i ? ' ' : '') + X(xl[i]).toFixed(1) + ',' + Y(ys1[i]).toFixed(1);
    s += `<polyline class="${k ? 'curve2' : 'curve'}" points="${pts}"/>`;
  });
  s += `<text x="${(L + W - R) / 2}" y="${H - 3}" text-anchor="middle">${o.xlabel}</text>`;
  s += `<text x="12" y="${(T + H - B) / 2}" transform="rotate(-90 12 ${(T + H - B) / 2})" text-anchor="middle">${o.ylabel}</text>`;
  return s + '</svg>';
}
// The Bode curve: bode()'s Float64Arrays (frequency_hz, magnitude_db, phase_deg).
function renderBode(b) {
  const f = b.frequency_hz;
  $('#bode').innerHTML =
    panel({ x: f, logx: true, y: [b.magnitude_db], xlabel: 'frequency (Hz)', ylabel: 'magnitude (dB re 1 V/(°/s))' }) +
    panel({ x: f, logx: true, y: [b.phase_deg], xlabel: 'frequency (Hz)', ylabel: 'phase (°)' });
}
// The step curve: stepCurve()'s Float64Arrays (time_s, output_v), drawn at once.
function renderStepCurve(c, rate) {
  $('#step-label').textContent = `(0 → ${num(rate, DPS, 4)} at t = 0)`;
  $('#step').innerHTML = panel({ x: Array.from(c.time_s, v => v * 1e3), y: [c.output_v], xlabel: 'time (ms)',
                                 ylabel: `output at ${state.design.output || 'rateout'} (V)`, height: 190 });
}
// The step figures: step()'s object, the CLI's step --json (simulated and analytic).
function renderStepMetrics(st) {
  const m = $('#step-metrics');
  m.dataset.command = 'step';
  m.innerHTML = '<table class="small"><tr><th></th><th>simulated</th><th>analytic</th></tr></table>';
  const tb = $('table', m);
  for (const [key, label, unit, scale] of [['rise_time_s', 'rise 10–90 %', 'ms', 1e3], ['settling_time_s', 'settling 2 %', 'ms', 1e3],
                                          ['overshoot_percent', 'overshoot', '%', 1], ['delay_s', 'delay 50 %', 'ms', 1e3]]) {
    const tr = document.createElement('tr');
    const th = document.createElement('td'); th.textContent = label; tr.append(th);
    for (const side of ['simulated', 'analytic']) tr.append(cell(side + '.' + key, st[side][key], num(st[side][key] * scale, unit, 4)));
    tb.append(tr);
  }
}

// ---- the design questions -------------------------------------------------------------------
function kv(container, command, pairs) {
  container.dataset.command = command;
  const t = document.createElement('table'); t.className = 'small';
  for (const [label, key, value, shown] of pairs) {
    const tr = document.createElement('tr'); const th = document.createElement('td');
    th.textContent = label; th.style.textAlign = 'left'; tr.append(th, cell(key, value, shown)); t.append(tr);
  }
  container.replaceChildren(t);
}
function panelCall(id, flag, command, f, render) {
  const r = f();
  const box = $(id);
  $(`.err[data-for="${flag}"]`).textContent = r.error ? r.error : '';
  if (r.error) { box.classList.add('stale'); return; }
  box.classList.remove('stale');
  render(box, r);
}
function renderPanels() {
  const t = text(), o = state.origin;
  panelCall('#cout-result', '--bandwidth', 'cout', () => call('cout', t, o, $('#cout-target').value, $('#cout-series').value), (box, r) => {
    const pairs = [['COUT exact', 'cout_exact_f', r.cout_exact_f, eng(r.cout_exact_f, 'F', 6)],
                   ['max bandwidth', 'max_bandwidth_hz', r.max_bandwidth_hz, eng(r.max_bandwidth_hz, 'Hz')]];
    r.candidates.forEach((c, i) => pairs.push([`${c.series} ${c.side}`, `candidates.${i}.cout_f`, c.cout_f,
      `${eng(c.cout_f, 'F', 3)} → ${eng(c.bandwidth_hz, 'Hz')} (${c.error_percent >= 0 ? '+' : ''}${num(c.error_percent, '%', 3)})`]));
    kv(box, 'cout', pairs);
  });
  panelCall('#rnull-result', '--range', 'rnull', () => call('rnull', t, o, $('#rnull-min').value, $('#rnull-max').value), (box, r) => kv(box, 'rnull', [
    ['RNULL exact', 'rnull_exact_ohm', r.rnull_exact_ohm, r.rnull_exact_ohm === null ? 'none needed' : eng(r.rnull_exact_ohm, 'Ω', 6)],
    ['to', 'rnull_to', r.rnull_to, r.rnull_to || '—'],
    ['RNULL E96', 'rnull_e96_ohm', r.rnull_e96_ohm, r.rnull_e96_ohm === null ? '—' : eng(r.rnull_e96_ohm, 'Ω', 3)],
    ['null result (rateout)', 'null_result_v', r.null_result_v, num(r.null_result_v, 'V', 6)],
    ['range min', 'range_min_dps', r.range_min_dps, num(r.range_min_dps, DPS)],
    ['range max', 'range_max_dps', r.range_max_dps, num(r.range_max_dps, DPS)],
    ['fits', 'fits', r.fits, r.fits ? 'yes' : 'no'],
    ['REXT needed', 'rext_needed_ohm', r.rext_needed_ohm, r.rext_needed_ohm === null ? '—' : eng(r.rext_needed_ohm, 'Ω', 3)]]));
  const cal = calibrationInput(t, o);
  const rr = cal.error ? null : call('range', t, o, $('#range-fs').value, cal.text, cal.origin);
  // A message about the calibration (the file's name starts it) shows under its field, any
  // other under --full-scale.
  const calErr = cal.error ? cal : (rr.error && cal.origin && rr.error.startsWith(cal.origin + ': ') ? rr : null);
  $('.err[data-for="--calibration"]').textContent = calErr ? calErr.error : '';
  $('.err[data-for="--full-scale"]').textContent = rr && rr.error && !calErr ? rr.error : '';
  $('#range-result').classList.toggle('stale', !rr || !!rr.error);
  $('#range-cal-result').classList.toggle('stale', !rr || !!rr.error);
  if (!rr || rr.error) return;
  const r = rr;
  kv($('#range-result'), 'range', [
    ['REXT (E96)', 'rext_ohm', r.rext_ohm, eng(r.rext_ohm, 'Ω', 4)],
    ['REXT exact', 'rext_exact_ohm', r.rext_exact_ohm, r.rext_exact_ohm === null ? '—' : eng(r.rext_exact_ohm, 'Ω', 6)],
    ['sensitivity', 'sensitivity_mv_per_dps', r.sensitivity_mv_per_dps, num(r.sensitivity_mv_per_dps, 'mV/(°/s)', 6)],
    [`range min (${r.output_node})`, 'range_min_dps', r.range_min_dps, num(r.range_min_dps, DPS)],
    [`range max (${r.output_node})`, 'range_max_dps', r.range_max_dps, num(r.range_max_dps, DPS)],
    ['bandwidth', 'bandwidth_hz', r.bandwidth_hz, eng(r.bandwidth_hz, 'Hz')],
    ['COUT to restore (E12)', 'cout_restore_e12_f', r.cout_restore_e12_f, eng(r.cout_restore_e12_f, 'F', 3)],
    ['RNULL re-trim', 'rnull_retrim_ohm', r.rnull_retrim_ohm, r.rnull_retrim_ohm === null ? 'none needed' : eng(r.rnull_retrim_ohm, 'Ω', 5) + ' to ' + r.rnull_retrim_to]]);
  // The predicted calibration of the new range (range --json's predicted_calibration): scaled
  // from the measured calibration when one is given, else from the design.
  const pc = r.predicted_calibration, P = 'predicted_calibration.';
  $('#range-cal-source').textContent = pc.file ? `(from ${pc.source}, ${pc.file})` : `(from ${pc.source})`;
  kv($('#range-cal-result'), 'range', [
    ['source', P + 'source', pc.source, pc.source],
    ["k′ sensitivity", P + 'sensitivity_mv_per_dps', pc.sensitivity_mv_per_dps, num(pc.sensitivity_mv_per_dps, 'mV/(°/s)', 6)],
    ["  band low", P + 'band.sensitivity_low_mv_per_dps', pc.band.sensitivity_low_mv_per_dps, num(pc.band.sensitivity_low_mv_per_dps, 'mV/(°/s)', 6)],
    ["  band high", P + 'band.sensitivity_high_mv_per_dps', pc.band.sensitivity_high_mv_per_dps, num(pc.band.sensitivity_high_mv_per_dps, 'mV/(°/s)', 6)],
    ["a′ slope", P + 'slope_dps_per_v', pc.slope_dps_per_v, num(pc.slope_dps_per_v, '(°/s)/V', 6)],
    ["b′ intercept", P + 'intercept_dps', pc.intercept_dps, num(pc.intercept_dps, DPS, 6)],
    ['null after re-trim', P + 'null_retrimmed_v', pc.null_retrimmed_v, num(pc.null_retrimmed_v, 'V', 6)],
    ['null without re-trim', P + 'null_untrimmed_v', pc.null_untrimmed_v, num(pc.null_untrimmed_v, 'V', 6)],
    ['slope std error', P + 'slope_stderr_dps_per_v', pc.slope_stderr_dps_per_v,
     pc.slope_stderr_dps_per_v === null ? '—' : num(pc.slope_stderr_dps_per_v, '(°/s)/V', 3)]]);
}

// ---- the measured calibration of the range panel --------------------------------------------
// The calibration range --calibration reads: the text in #range-cal (pasted, or an uploaded
// file's), a calibration JSON (`calibrate --out`) as it is, or a readings CSV fitted here by
// calibrate() with the page's design (`calibrate READINGS --design`) into that JSON. Returns
// {text, origin} ('' for none) or the fit's error object.
let calName = '';
function calibrationInput(t, o) {
  const raw = $('#range-cal').value;
  if (raw.trim() === '') return { text: '', origin: '' };
  if (raw.trim().startsWith('{')) return { text: raw, origin: calName || 'calibration.json' };
  const csvName = calName || 'readings.csv';
  const fit = call('calibrate', raw, csvName, t, o, '');
  if (fit.error) return fit;
  return { text: JSON.stringify(fit), origin: csvName.replace(/\.[^./]*$/, '') + '_calibration.json' };
}

// ---- recompute ------------------------------------------------------------------------------
function sweepLimits(bw, fmid) {
  const lo = Math.pow(10, Math.floor(Math.log10(Math.min(bw, fmid) / 100)));
  const hi = Math.pow(10, Math.ceil(Math.log10(Math.max(bw, fmid) * 30)));
  return [lo, hi];
}
// The step's plot span: 10 time constants of the slowest pole (poles_hz), 1 s without a pole.
function stepSpan(poles_hz) {
  const slowest = poles_hz.length ? Math.min(...poles_hz.map(Math.abs)) : 0;
  return slowest > 0 ? 10 / (2 * Math.PI * slowest) : 1;
}
// Try a design: on success it becomes the state and the summary, the Bode plot and the step
// curve are redrawn at once (the recompute, timed in G.timings.recompute_ms); on a bad field its
// message shows next to the field and every result keeps its last good value. The URL fragment
// (history.replaceState costs Chromium about 8 ms), the step's figures (step(): the CLI's 100 kHz
// simulation, the largest cost) and the three panels follow in the next task, once the new plots
// are on screen, and are skipped when another input arrived in between (docs/performance.md
// "The page").
let generation = 0;
function lap(name, t0) { (G.timings[name] = G.timings[name] || []).push(performance.now() - t0); }
function tryDesign(design, origin) {
  const t0 = performance.now();
  const t = JSON.stringify(design);
  const ti = performance.now();
  const info = call('info', t, origin);
  G.timings.info_ms.push(performance.now() - ti);
  clearErrors(f => f && !f.startsWith('--'));
  $('#design-error').textContent = '';
  if (info.error) { showError(info); $('#results').classList.add('stale'); return false; }
  $('#results').classList.remove('stale');
  G.lastError = null;
  state = { origin, design };
  $('#tol-result').classList.toggle('stale', tolFor !== null && tolFor !== t);
  $('#summary').dataset.command = 'info';
  const tsum = performance.now();
  renderSummary(info);
  lap('summary_draw_ms', tsum);
  const [lo, hi] = sweepLimits(info.bandwidth_hz, info.f_mid_hz);
  const tr = performance.now();
  const bode = M.bode(t, origin, lo, hi, 500);
  G.timings.response_ms.push(performance.now() - tr);
  const tb = performance.now();
  if (!bode.error) { curves.response = { lo, hi, points: 500 }; renderBode(bode); }
  lap('bode_draw_ms', tb);
  const rate = Math.min(100, 0.5 * Math.min(Math.abs(info.range_min_dps), Math.abs(info.range_max_dps)));
  const ts = performance.now();
  const curve = M.stepCurve(t, origin, rate, stepSpan(info.poles_hz), 600);
  G.timings.step_ms.push(performance.now() - ts);
  const tsd = performance.now();
  if (!curve.error) { curves.step = curve; renderStepCurve(curve, rate); }
  lap('step_draw_ms', tsd);
  G.timings.recompute_ms.push(performance.now() - t0);
  const mine = ++generation;
  $('#step-metrics').classList.add('pending');
  G.pending = true;
  setTimeout(() => {
    if (mine !== generation) return;
    const tu = performance.now();
    history.replaceState(null, '', '#' + encodeURIComponent(JSON.stringify({ origin, design })));
    lap('url_ms', tu);
    const td = performance.now();
    const st = call('step', t, origin, rate);
    G.timings.step_metrics_ms.push(performance.now() - td);
    $('#step-metrics').classList.toggle('stale', !!st.error);
    if (!st.error) renderStepMetrics(st);
    renderPanels();
    $('#step-metrics').classList.remove('pending');
    G.timings.deferred_ms.push(performance.now() - td);
    G.pending = false;
  }, 0);
  return true;
}
function onInput() {
  const { design, jsonErrors } = designFromInputs();
  if (jsonErrors.length) { clearErrors(f => f && !f.startsWith('--')); showError(jsonErrors[0]); return; }
  tryDesign(design, state.origin);
}
function load(design, origin) {
  state = state || { origin, design };
  fillInputs(design);
  if (!tryDesign(design, origin)) state = { origin, design };
}

// ---- tolerance Monte Carlo ------------------------------------------------------------------
// Runs on its button only (10^4 trials of a design with stages take seconds in the page), on the
// page's design; the result is marked stale when the design changes afterwards.
const TOL_FIGURES = [['bandwidth_hz', 'bandwidth', 'Hz', '#tol-bw'], ['sensitivity_mv_per_dps', 'sensitivity', 'mV/(°/s)', '#tol-s'],
                     ['null_v', 'null', 'V', '#tol-n']];
let tolFor = null;
function toleranceSpecs() {
  const specs = [];
  for (const [key, , , id] of TOL_FIGURES) {
    const lo = $(id + '-lo').value.trim(), hi = $(id + '-hi').value.trim();
    if (lo !== '' || hi !== '') specs.push(`${key}=${lo}:${hi}`);
  }
  return specs;
}
function histogramSvg(h, nominal, spec, label) {
  const W = 300, H = 150, L = 36, R = 6, T = 6, B = 30, n = h.counts.length;
  const x0 = h.lo, x1 = h.lo + n * h.width, ymax = Math.max(1, ...h.counts);
  const X = v => L + (v - x0) / (x1 - x0 || 1) * (W - L - R), Y = c => T + (1 - c / ymax) * (H - T - B);
  let s = `<svg viewBox="0 0 ${W} ${H}" xmlns="http://www.w3.org/2000/svg">`;
  for (const t of niceTicks(0, ymax, 4)) if (t <= ymax) s += `<line class="grid" x1="${L}" x2="${W - R}" y1="${Y(t)}" y2="${Y(t)}"/><text x="${L - 3}" y="${Y(t) + 4}" text-anchor="end">${t}</text>`;
  h.counts.forEach((c, i) => { if (c) s += `<rect class="bar" x="${X(h.lo + i * h.width).toFixed(2)}" y="${Y(c).toFixed(2)}" width="${(X(h.lo + (i + 1) * h.width) - X(h.lo + i * h.width)).toFixed(2)}" height="${(Y(0) - Y(c)).toFixed(2)}"/>`; });
  for (const t of niceTicks(x0, x1, 4)) if (t >= x0 && t <= x1) s += `<text x="${X(t)}" y="${H - B + 12}" text-anchor="middle">${num(t, '', 4)}</text>`;
  if (nominal >= x0 && nominal <= x1) s += `<line class="nominal" x1="${X(nominal)}" x2="${X(nominal)}" y1="${T}" y2="${H - B}"/>`;
  if (spec) for (const v of [spec.lo, spec.hi]) if (v !== null && v >= x0 && v <= x1) s += `<line class="limit" x1="${X(v)}" x2="${X(v)}" y1="${T}" y2="${H - B}"/>`;
  s += `<rect class="axis" x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}"/>`;
  s += `<text x="${(L + W - R) / 2}" y="${H - 3}" text-anchor="middle">${label}</text>`;
  return s + '</svg>';
}
async function runTolerance() {
  for (const f of ['--trials', '--seed', '--spec']) $(`.err[data-for="${f}"]`).textContent = '';
  const t = text(), o = state.origin;
  const t0 = performance.now();
  const r = await slowCall('#tol-run', '#tol-status', 'tolerance', t, o, $('#tol-trials').value.trim(), $('#tol-seed').value.trim(),
                           JSON.stringify(toleranceSpecs()));
  const ms = performance.now() - t0;
  (G.timings.tolerance_ms = G.timings.tolerance_ms || []).push(ms);
  const box = $('#tol-result');
  if (r.error) {
    const e = $(`.err[data-for="${r.field}"]`) || $('.err[data-for="--trials"]');
    e.textContent = r.error;
    box.classList.add('stale');
    $('#tol-status').textContent = '';
    return r;
  }
  tolFor = t;
  box.classList.toggle('stale', text() !== t);  // the design changed while the trials ran
  box.dataset.command = 'tolerance';
  $('#tol-status').textContent = `${r.trials} trials, seed ${r.seed}, ${r.method} path, ${num(ms / 1e3, 's', 3)} in the page`;
  const stats = [['nominal', 'nominal'], ['mean', 'mean'], ['std', 'std'], ['p01', '1 %'], ['p50', 'median'], ['p99', '99 %'],
                 ['min', 'min'], ['max', 'max'], ['worst_low', 'corner low'], ['worst_high', 'corner high']];
  let html = '<table class="small"><tr><th class="left">figure</th>' + stats.map(([, l]) => `<th>${l}</th>`).join('') + '</tr></table>';
  box.innerHTML = html + '<div class="specs"></div><div class="hists"></div>';
  const tb = $('table', box);
  for (const [key, label, unit] of TOL_FIGURES) {
    const tr = document.createElement('tr');
    const th = document.createElement('td'); th.className = 'left'; th.textContent = `${label} (${unit})`; tr.append(th);
    for (const [st] of stats) tr.append(cell(`figures.${key}.${st}`, r.figures[key][st], num(r.figures[key][st], '', 5)));
    tb.append(tr);
  }
  const sp = $('.specs', box);
  const st = document.createElement('table'); st.className = 'small';
  r.specs.forEach((x, i) => {
    const tr = document.createElement('tr'); const th = document.createElement('td'); th.className = 'left';
    th.textContent = `${x.figure} in [${x.lo === null ? '−∞' : x.lo}, ${x.hi === null ? '+∞' : x.hi}]`;
    tr.append(th, cell(`specs.${i}.yield_percent`, x.yield_percent, num(x.yield_percent, '% pass', 5))); st.append(tr);
  });
  const tr = document.createElement('tr'); const th = document.createElement('td'); th.className = 'left'; th.textContent = 'yield (every limit)';
  tr.append(th, cell('yield_percent', r.yield_percent, r.yield_percent === null ? 'no limits given' : num(r.yield_percent, '%', 5))); st.append(tr);
  sp.append(st);
  const hs = $('.hists', box);
  for (const [key, label, unit] of TOL_FIGURES) {
    const d = document.createElement('div');
    d.className = 'plot';
    d.setAttribute('role', 'img');
    d.setAttribute('aria-label', `histogram of ${label}`);
    d.dataset.key = `histograms.${key}.counts`;
    d.dataset.value = JSON.stringify(r.histograms[key].counts);
    const spec = r.specs.find(x => x.figure === key);
    d.innerHTML = histogramSvg(r.histograms[key], r.figures[key].nominal, spec, `${label} (${unit}), ${r.trials} trials`);
    hs.append(d);
  }
  return r;
}

// ---- requirements -> design -----------------------------------------------------------------
// The requirements JSON in #req-json is what is designed (its text goes to design() as the file's
// text, so a bad one gets the CLI's message); the fields edit it and follow it. Runs on its
// button only: the 10^4-trial yield takes seconds in the page (the CLI about 0.7 s).
let reqOrigin = 'requirements.json', requirementsFiles = {}, lastDesign = null;
const REQ_KEY_FIELD = { range_min_dps: '/range_dps', range_max_dps: '/range_dps', bandwidth_min_hz: '/bandwidth_hz',
  bandwidth_max_hz: '/bandwidth_hz', alias_rejection_db: '/alias_rejection_db', yield_percent: '/yield' };
function fillReqFields(req) {
  for (const el of $$('[data-req]')) {
    const v = getPtr(req, el.dataset.req);
    el.value = v === undefined ? '' : String(v);
  }
}
function reqFromFields() {
  let req;
  try { req = JSON.parse($('#req-json').value); } catch (e) { req = {}; }
  if (req === null || typeof req !== 'object' || Array.isArray(req)) req = {};
  for (const el of $$('[data-req]')) {
    const t = el.value.trim();
    if (t === '') { setPtr(req, el.dataset.req, undefined); continue; }
    setPtr(req, el.dataset.req, el.dataset.req === '/part' || el.tagName === 'SELECT' || !isFinite(Number(t)) ? t : Number(t));
  }
  return req;
}
function clearReqErrors() { for (const e of $$('[data-rfor]')) e.textContent = ''; for (const e of $$('[data-req].bad')) e.classList.remove('bad'); }
function showReqError(r) {
  let field = r.field || '';
  if (REQ_KEY_FIELD[field]) field = REQ_KEY_FIELD[field];
  let best = null;
  for (const e of $$('[data-rfor]')) {
    const f = e.dataset.rfor;
    if (f && (field === f || field.startsWith(f + '/')) && (!best || f.length > best.dataset.rfor.length)) best = e;
  }
  (best || $('#req-error')).textContent = r.error;
  for (const el of $$('[data-req]')) if (field && (el.dataset.req === field || el.dataset.req.startsWith(field + '/') || field.startsWith(el.dataset.req + '/'))) el.classList.add('bad');
}
function loadRequirements(name) {
  reqOrigin = `designs/requirements/${name}.json`;
  $('#req-json').value = requirementsFiles[name];
  fillReqFields(JSON.parse(requirementsFiles[name]));
  clearReqErrors();
}
function table(headers, rows) {
  const t = document.createElement('table'); t.className = 'small';
  const h = document.createElement('tr');
  for (const x of headers) { const th = document.createElement('th'); th.textContent = x; th.className = 'left'; h.append(th); }
  t.append(h);
  for (const r of rows) { const tr = document.createElement('tr'); for (const c of r) tr.append(c); t.append(tr); }
  return t;
}
function textCell(s) { const td = document.createElement('td'); td.className = 'left'; td.textContent = s; return td; }
async function runDesign() {
  clearReqErrors();
  const t0 = performance.now();
  const r = await slowCall('#req-run', '#req-status', 'design', $('#req-json').value, reqOrigin);
  const ms = performance.now() - t0;
  (G.timings.design_ms = G.timings.design_ms || []).push(ms);
  const box = $('#req-result');
  $('#req-status').textContent = '';
  if (r.error) { showReqError(r); box.classList.add('stale'); $('#req-load').disabled = true; lastDesign = null; return r; }
  lastDesign = r;
  box.classList.remove('stale');
  $('#req-load').disabled = false;
  $('#req-status').textContent = `designed in ${num(ms / 1e3, 's', 3)} in the page`;
  box.dataset.command = 'design';
  const head = document.createElement('p');
  head.textContent = `${r.design}, output at node ${r.output_node}: ${r.pass ? 'every requirement passes' : 'a requirement fails'}`;
  head.dataset.key = 'pass'; head.dataset.value = JSON.stringify(r.pass);
  const h3 = x => { const e = document.createElement('h3'); e.textContent = x; return e; };
  const reqRows = r.requirements.map((q, i) => {
    const res = cell(`requirements.${i}.pass`, q.pass, q.pass ? 'pass' : 'FAIL');
    if (!q.pass) res.classList.add('fail');
    const name = textCell(q.requirement); name.dataset.key = `requirements.${i}.key`; name.dataset.value = q.key;
    return [name, cell(`requirements.${i}.achieved`, q.achieved, num(q.achieved, '', 6)),
            cell(`requirements.${i}.margin`, q.margin, (q.margin >= 0 ? '+' : '') + num(q.margin, '', 4)), res];
  });
  const y = r.yield;
  const yieldP = document.createElement('p');
  yieldP.append('yield ', valueSpan('yield.percent', y.percent, num(y.percent, '%', 5)),
    ` (95 % interval ${num(y.low_percent, '%', 4)} to ${num(y.high_percent, '%', 4)}; target ${num(y.target_percent, '%', 4)}), ${y.trials} trials, seed ${y.seed}`);
  const bomRows = r.bill_of_materials.map((b, i) => {
    const v = textCell(b.value_text); v.dataset.key = `bill_of_materials.${i}.value`; v.dataset.value = JSON.stringify(b.value);
    const ref = textCell(b.ref); ref.dataset.key = `bill_of_materials.${i}.ref`; ref.dataset.value = b.ref;
    return [ref, textCell(b.kind), v, cell(`bill_of_materials.${i}.tolerance_percent`, b.tolerance_percent, b.tolerance_percent ? num(b.tolerance_percent, '%', 3) : '—'),
            textCell(b.series || '—'), textCell(b.role)];
  });
  const choiceRows = r.choices.map((c, i) => {
    const ch = textCell(c.choice); ch.dataset.key = `choices.${i}.choice`; ch.dataset.value = c.choice;
    return [textCell(c.part), ch, textCell(c.reason)];
  });
  const warn = document.createElement('ul'); warn.className = 'warnings';
  warn.dataset.key = 'warnings'; warn.dataset.value = JSON.stringify(r.warnings);
  for (const w of r.warnings) { const li = document.createElement('li'); li.textContent = 'warning: ' + w; warn.append(li); }
  box.replaceChildren(head, h3('Requirements'), table(['requirement', 'achieved', 'margin', 'result'], reqRows), yieldP,
    h3('Bill of materials'), table(['ref', 'kind', 'value', 'tol', 'series', 'role'], bomRows),
    h3('Choices'), table(['part', 'choice', 'why'], choiceRows), warn);
  return r;
}
// ---- the slow calls: design and tolerance in a worker ---------------------------------------
// design() (the 10^4-trial yield: seconds) and tolerance() run in a Web Worker holding a second
// instance of the module, so the page keeps recomputing while they run. The worker is made on
// first use from the module's own factory function (GyrochainModule.toString(): the one file
// holds the WebAssembly, so a blob: worker needs no fetch and works from file://). Where no
// worker can be made, the call runs on the page's thread after the status has painted.
let worker, workerCalls = new Map(), workerSeq = 0;
function makeWorker() {
  const src = 'var _scriptDir = undefined;\nvar GyrochainModule = ' + GyrochainModule.toString() + ';\n' +
    'const ready = GyrochainModule();\n' +
    'onmessage = async e => {\n' +
    '  const M = await ready, { id, fn, args } = e.data;\n' +
    '  let r;\n' +
    '  try { r = M[fn](...args); } catch (x) { r = JSON.stringify({ error: "internal error: " + x, field: "" }); }\n' +
    '  postMessage({ id, r });\n' +
    '};\n';
  const w = new Worker(URL.createObjectURL(new Blob([src], { type: 'text/javascript' })));
  w.onmessage = e => { const f = workerCalls.get(e.data.id); workerCalls.delete(e.data.id); if (f) f.resolve(JSON.parse(e.data.r)); };
  w.onerror = e => {
    // The worker failed (it could not start, say): its calls run here instead, and so do later ones.
    e.preventDefault();
    worker = null;
    for (const [, f] of workerCalls) f.resolve(call(f.fn, ...f.args));
    workerCalls.clear();
  };
  return w;
}
function slowCall(button, status, fn, ...args) {
  $(button).disabled = true;
  $(status).textContent = 'running…';
  const done = r => { $(button).disabled = false; return r; };
  if (worker === undefined) {
    try { worker = makeWorker(); } catch (e) { worker = null; }
  }
  G.worker = !!worker;
  if (!worker) return new Promise(res => requestAnimationFrame(() => setTimeout(() => res(done(call(fn, ...args))), 0)));
  return new Promise(resolve => {
    const id = ++workerSeq;
    workerCalls.set(id, { resolve: r => resolve(done(r)), fn, args });
    worker.postMessage({ id, fn, args });
  });
}

// ---- import and export ----------------------------------------------------------------------
function download(name, content, type) {
  G.lastExport = { name, content };
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([content], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
function exportDesign() {
  const r = call('designFile', text(), state.origin);
  if (r.error) return showError(r);
  download((state.design.name || 'design') + '.json', r.design_json, 'application/json');
}
function exportSpice() {
  const r = call('spice', text(), state.origin);
  if (r.error) return showError(r);
  download((state.design.name || 'design') + '.cir', r.deck, 'text/plain');
}
function exportCsv() {
  let csv = 'frequency_hz,gain_mv_per_dps,magnitude_db,phase_deg,group_delay_s\n';
  const c = curves.response, resp = call('response', text(), state.origin, c.lo, c.hi, c.points);
  if (resp.error) return showError(resp);
  for (const p of resp.points) csv += [p.frequency_hz, p.gain_mv_per_dps, p.magnitude_db, p.phase_deg, p.group_delay_s].join(',') + '\n';
  csv += '\ntime_s,output_v\n';
  for (let i = 0; i < curves.step.time_s.length; i++) csv += curves.step.time_s[i] + ',' + curves.step.output_v[i] + '\n';
  download((state.design.name || 'design') + '_curves.csv', csv, 'text/csv');
}
G.importText = (content, fileName) => {
  let d;
  try { d = JSON.parse(content); } catch (e) { $('#design-error').textContent = fileName + ': not valid JSON: ' + e.message; return false; }
  load(d, fileName);
  return true;
};

// ---- start ----------------------------------------------------------------------------------
async function start() {
  M = await GyrochainModule();
  G.module = M;
  parts = call('parts');
  designs = call('designs');
  $('#version').textContent = 'v' + M.version();
  const sel = $('#start');
  for (const n of Object.keys(designs)) sel.add(new Option(n, n));
  sel.addEventListener('change', () => load(JSON.parse(designs[sel.value]), `designs/${sel.value}.json`));
  for (const el of $$('[data-pointer]')) el.addEventListener(el.tagName === 'SELECT' ? 'change' : 'input', onInput);
  for (const id of ['#cout-target', '#cout-series', '#rnull-min', '#rnull-max', '#range-fs'])
    $(id).addEventListener(id.endsWith('series') ? 'change' : 'input', renderPanels);
  $('#range-cal').addEventListener('input', () => { if ($('#range-cal').value.trim() === '') { calName = ''; $('#range-cal-name').textContent = ''; } renderPanels(); });
  $('#range-cal-btn').addEventListener('click', () => $('#range-cal-file').click());
  $('#range-cal-file').addEventListener('change', async e => {
    const f = e.target.files[0];
    if (!f) return;
    G.setCalibration(await f.text(), f.name);
  });
  G.setCalibration = (content, fileName) => {
    calName = fileName || '';
    $('#range-cal-name').textContent = calName;
    $('#range-cal').value = content;
    renderPanels();
  };
  $('#tol-run').addEventListener('click', runTolerance);
  G.runTolerance = runTolerance;
  requirementsFiles = call('requirements');
  const rsel = $('#req-start');
  for (const n of Object.keys(requirementsFiles)) rsel.add(new Option(n, n));
  const rpart = $('[data-req="/part"]');
  for (const name of Object.keys(parts)) rpart.add(new Option(JSON.parse(parts[name]).model + ' (' + name + ')', name));
  rsel.addEventListener('change', () => loadRequirements(rsel.value));
  for (const el of $$('[data-req]')) el.addEventListener(el.tagName === 'SELECT' ? 'change' : 'input', () => {
    $('#req-json').value = JSON.stringify(reqFromFields(), null, 1);
  });
  $('#req-json').addEventListener('input', () => {
    let req = null;
    try { req = JSON.parse($('#req-json').value); } catch (e) { req = null; }
    if (req && typeof req === 'object') fillReqFields(req);
  });
  $('#req-run').addEventListener('click', runDesign);
  $('#req-load').addEventListener('click', () => { if (lastDesign) load(JSON.parse(lastDesign.design_json), lastDesign.design + '.json'); });
  G.runDesign = runDesign;
  G.loadRequirements = loadRequirements;
  rsel.value = 'adxrs150_300dps_12bit';
  loadRequirements(rsel.value);
  $('#stages').addEventListener('input', renderStageList);
  $('#stage-add').addEventListener('click', () => addStage($('#stage-type').value));
  $('#import-btn').addEventListener('click', () => $('#import').click());
  $('#import').addEventListener('change', async e => { const f = e.target.files[0]; if (f) G.importText(await f.text(), f.name); });
  $('#export-design').addEventListener('click', exportDesign);
  $('#export-spice').addEventListener('click', exportSpice);
  $('#export-csv').addEventListener('click', exportCsv);
  let fromUrl = null;
  if (location.hash.length > 1) try { fromUrl = JSON.parse(decodeURIComponent(location.hash.slice(1))); } catch (e) { fromUrl = null; }
  if (fromUrl && fromUrl.design) { sel.value = (fromUrl.origin.match(/^designs\/(.*)\.json$/) || [])[1] || sel.value; load(fromUrl.design, fromUrl.origin || 'design.json'); }
  else { sel.value = 'adxrs150'; load(JSON.parse(designs.adxrs150), 'designs/adxrs150.json'); }
  G.load = load;
  G.state = () => state;
  G.ready = true;
  document.body.dataset.ready = '1';
}
start();
