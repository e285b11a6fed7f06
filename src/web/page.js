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

// ---- errors: the CLI's message next to its field ---------------------------------------------
function clearErrors(scope) {
  for (const e of $$('.err[data-for]')) if (!scope || scope(e.dataset.for)) e.textContent = '';
  for (const e of $$('.bad')) if (!scope || scope(e.dataset.pointer || e.id)) e.classList.remove('bad');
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
  G.lastError = r;
}

// ---- results --------------------------------------------------------------------------------
function cell(key, value, shown) {
  const td = document.createElement('td');
  td.dataset.key = key;
  td.dataset.value = typeof value === 'string' ? value : JSON.stringify(value);
  td.textContent = shown;
  return td;
}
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
  panelCall('#range-result', '--full-scale', 'range', () => call('range', t, o, $('#range-fs').value), (box, r) => kv(box, 'range', [
    ['REXT (E96)', 'rext_ohm', r.rext_ohm, eng(r.rext_ohm, 'Ω', 4)],
    ['REXT exact', 'rext_exact_ohm', r.rext_exact_ohm, r.rext_exact_ohm === null ? '—' : eng(r.rext_exact_ohm, 'Ω', 6)],
    ['sensitivity', 'sensitivity_mv_per_dps', r.sensitivity_mv_per_dps, num(r.sensitivity_mv_per_dps, 'mV/(°/s)', 6)],
    [`range min (${r.output_node})`, 'range_min_dps', r.range_min_dps, num(r.range_min_dps, DPS)],
    [`range max (${r.output_node})`, 'range_max_dps', r.range_max_dps, num(r.range_max_dps, DPS)],
    ['bandwidth', 'bandwidth_hz', r.bandwidth_hz, eng(r.bandwidth_hz, 'Hz')],
    ['COUT to restore (E12)', 'cout_restore_e12_f', r.cout_restore_e12_f, eng(r.cout_restore_e12_f, 'F', 3)],
    ['RNULL re-trim', 'rnull_retrim_ohm', r.rnull_retrim_ohm, r.rnull_retrim_ohm === null ? 'none needed' : eng(r.rnull_retrim_ohm, 'Ω', 5) + ' to ' + r.rnull_retrim_to]]));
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
