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
  // Past the prefixes' ends (below 1 f, from 1000 T) a prefix reads as nonsense: plain exponent form.
  if (a >= 1e15 * 0.9999995) return v.toExponential(digits - 1) + ' ' + unit;
  for (const [s, p] of PREFIXES) if (a >= s * 0.9999995) return trim((v / s).toPrecision(digits)) + ' ' + p + unit;
  return v.toExponential(digits - 1) + ' ' + unit;
}
function num(v, unit, digits = 5) {
  if (v === null || v === undefined) return '—';
  return trim(Number(v).toPrecision(digits)) + (unit ? ' ' + unit : '');
}
const DPS = '°/s';
// The module's texts in the summary's units: °/s, Ω, ±, µ (the CLI prints ASCII: deg/s, kohm).
const UNIT_WORDS = [[/\+\/-/g, '±'], [/\bdeg\/s\b/g, '°/s'], [/\bdeg C\b/g, '°C'], [/\b([kMG]?)[oO]hms?\b/g, '$1Ω'],
                    [/\bu([FHVA])\b/g, 'µ$1'], [/\brtHz\b/g, '√Hz']];
function pageUnits(t) { for (const [re, w] of UNIT_WORDS) t = t.replace(re, w); return t; }

// ---- committing a value: on Enter, on leaving the field, or after a pause in typing ----------
// A half-typed value ("4" on the way to "47n", "1" on the way to "1e999") is never the design,
// the URL or a message: typing only schedules the commit, PAUSE_MS after the last keystroke.
const PAUSE_MS = 700;
let pendingCommit = null;  // {fn, timer}: the commit that waits for the pause
function flushPending() {
  if (!pendingCommit) return;
  const { fn, timer } = pendingCommit;
  clearTimeout(timer);
  pendingCommit = null;
  fn();
}
function commitOn(el, fn) {
  const run = () => { if (pendingCommit && pendingCommit.fn === run) { clearTimeout(pendingCommit.timer); pendingCommit = null; } fn(); };
  el.addEventListener('input', () => {
    if (pendingCommit && pendingCommit.fn !== run) flushPending();
    if (pendingCommit) clearTimeout(pendingCommit.timer);
    pendingCommit = { fn: run, timer: setTimeout(run, PAUSE_MS) };
  });
  el.addEventListener('change', run);
  if (el.tagName === 'INPUT') el.addEventListener('keydown', e => { if (e.key === 'Enter') run(); });
}

// ---- the terms: a short help text each, with its equation in docs/theory.md -------------------
const TERMS = {
  CMID: ['CMID', 'The capacitor on the CMID pin (ADXRS150/300/401): with RSEN1 ∥ RSEN2 it sets the demodulator\'s low-pass f_mid (docs/theory.md Eq. 1.5). The ADXRS6xx parts have no CMID pin.'],
  COUT: ['COUT', 'The capacitor from RATEOUT to SUMJ: with ROUT′ it sets the output pole f_out (Eq. 1.6), and with f_mid the bandwidth (Eq. 1.7).'],
  REXT: ['REXT', 'An optional resistor from RATEOUT to SUMJ, in parallel with the internal ROUT: it lowers ROUT′, which lowers the sensitivity and widens the range (Eqs. 1.2, 1.3, 1.16; sizing Eq. 7.8). Empty for none.'],
  RNULL: ['RNULL', 'An optional resistor from SUMJ to ground (raises the null) or to the supply (lowers it): it moves the null, so the range can be off-centre (Eq. 1.4; sizing Eq. 7.6). Empty for none.'],
  ROUT: ['ROUT′', 'ROUT ∥ REXT, the effective output resistor (Eq. 1.2; ROUT alone without REXT); the sensitivity scales with ROUT′/ROUT (Eq. 1.3).'],
  f_mid: ['f_mid', 'The CMID pole, 1/(2π·(RSEN1 ∥ RSEN2)·CMID) (Eq. 1.5); on a part without CMID pin, its internal pole (Eq. 1.12).'],
  f_out: ['f_out', 'The output pole, 1/(2π·ROUT′·COUT) (Eq. 1.6).'],
  bandwidth: ['bandwidth', 'The chain\'s −3 dB frequency (Eq. 1.7; with stages, solved on the netlist, Eq. 2.7).'],
  sensitivity: ['sensitivity', 'Output volts per °/s at the output node: S = S0·ROUT′/ROUT (Eq. 1.3), times the stages\' gain.'],
  null: ['null', 'The output at zero rate (Eq. 1.4, with RNULL\'s shift).'],
  rated: ['rated range', 'The part\'s rated range after REXT, ±ω_R·ROUT/ROUT′, capped at its rate limit (Eq. 1.16): past it the linearity is not specified.'],
  swing: ['swing range', 'The rates that keep every node within its output swing (or the ADC\'s span): (V_out,limit − V_null)/S (Eqs. 1.9, 8.2).'],
  usable: ['usable range', 'The smaller of the rated and the swing range, side by side (Eq. 1.16).'],
  noise: ['noise', 'The rate noise in the chain\'s band, n·√ENBW (Eqs. 1.8, 1.10; with stages Eq. 2.8).'],
  stages: ['stages', 'Extra elements after RATEOUT (resistors, capacitors, sources, VCVS, op-amps) as designs/README.md describes; the chain is then solved as a netlist (docs/theory.md §2–3).'],
};
// Summary labels that name a term (their title is its help).
const TERM_OF = { sensitivity: 'sensitivity', null: 'null', 'bandwidth (chain −3 dB)': 'bandwidth', 'f_mid (CMID pole)': 'f_mid',
  'f_out (output pole)': 'f_out', "ROUT'": 'ROUT', "ROUT′": 'ROUT', noise: 'noise', 'usable range': 'usable', 'rated range (part)': 'rated' };
function renderTerms() {
  const dl = $('#terms');
  for (const [k, [name, help]] of Object.entries(TERMS)) {
    const dt = document.createElement('dt'); dt.id = 'term-' + k.toLowerCase(); dt.textContent = name;
    const dd = document.createElement('dd'); dd.textContent = help;
    dl.append(dt, dd);
  }
  for (const a of $$('a.term, #intro a')) {
    const t = TERMS[a.textContent.trim()];
    if (t) a.title = t[1];
    a.addEventListener('click', () => { $('#glossary').open = true; });  // the link's target is inside the closed list
  }
}
// The design's description and the sources of its part and components.
function renderNotes(design) {
  $('#design-desc').textContent = pageUnits(design.description || '');
  const ul = $('#sources');
  ul.replaceChildren();
  const add = (what, src) => { if (typeof src === 'string' && src) { const li = document.createElement('li'); li.textContent = `${what}: ${pageUnits(src)}`; ul.append(li); } };
  let part = design.part;
  if (typeof part === 'string') try { part = JSON.parse(parts[part]); } catch (e) { part = null; }
  if (part && typeof part === 'object') {
    add(`part ${part.model || part.base || ''}`, part.source);
    for (const [k, v] of Object.entries(part.internal || {})) add(`${part.model || 'part'} ${k.toUpperCase()}`, v && v.source);
  }
  for (const [k, v] of Object.entries(design.external || {})) add(k.toUpperCase(), v && v.source);
  if (Array.isArray(design.stages)) for (const e of design.stages) add(`stage ${e && e.name}`, e && e.source);
  $('#design-sources').hidden = ul.children.length === 0;
}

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
      else try { setPtr(d, p, JSON.parse(t)); } catch (e) { jsonErrors.push({ pointer: p, detail: 'not valid JSON: ' + e.message, error: p + ': not valid JSON: ' + e.message }); }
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
    // The stage's message, under its row.
    const er = document.createElement('tr'), etd = document.createElement('td'), ed = document.createElement('div');
    er.className = 'errline'; etd.colSpan = 6; ed.className = 'err'; ed.id = `err-stage-${i}`; ed.dataset.for = `/stages/${i}`;
    etd.append(ed); er.append(etd);
    tb.append(tr, er);
  });
}
function stageInput(i, ptr, v, kind, label) {
  const el = document.createElement('input');
  el.value = v === undefined || v === null ? '' : String(v);
  el.dataset.stagePtr = `/stages/${i}${ptr}`;
  el.className = kind;
  el.setAttribute('aria-label', label);
  commitOn(el, () => {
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

// ---- errors: a message under its field, in the words of the form ------------------------------
// The module gives each error as data (src/web/bindings.cpp's error_object): "detail" (what is
// wrong and the fix, in no CLI flag's words), "file", "line", "column" and "column_name" (a CSV
// line's field), "pointer" (the JSON pointer of the bad value), "field" (the request's field,
// e.g. "bandwidth_hz") and "forceable", beside "error", the CLI's message. The page
// reads no message text: it shows the field's name in the form's words and the detail, in the
// summary's units, keeps the CLI's text in data-cli (the test compares it with the CLI's), marks
// the field aria-invalid with aria-describedby pointing at the message, and announces it.
const FIELD_NAMES = { bandwidth_hz: 'Target bandwidth', series: 'Series', range_dps: 'RNULL range', full_scale_dps: 'Full scale',
  rext_ohm: 'REXT', calibration: 'Measured calibration', trials: 'Trials', seed: 'Seed', spec: 'Limits',
  column: 'Column', sample_rate_hz: 'fs', taus: 'τ', design: 'Volts through the page\'s design', null_v: 'Null' };
// The key an error object is shown under: its JSON pointer, else its field.
const errKey = r => r.pointer || r.field || '';
function fieldName(field) {
  const m = field.match(/^\/external\/(cmid|cout|rext|rnull)(?:\/(value|tolerance_percent|to))?/);
  if (m) return m[1].toUpperCase() + (m[2] === 'tolerance_percent' ? ' tolerance' : m[2] === 'to' ? ' rail' : '');
  const st = field.match(/^\/stages\/(\d+)(\/.*)?$/);
  if (st) {
    const e = (stagesFromText() || [])[Number(st[1])];
    return `Stage ${Number(st[1]) + 1}${e && e.name ? ' (' + e.name + ')' : ''}` + (st[2] ? ' ' + (STAGE_LABEL[st[2]] || st[2].slice(1).replace(/\//g, ' ')) : '');
  }
  if (field === '/stages') return 'Stages';
  if (field === '/output') return 'Output node';
  if (field.startsWith('/part')) return 'Part';
  if (field.startsWith('/simulation/adc')) return 'ADC' + (field.length > 16 ? ' ' + field.slice(16).replace(/_/g, ' ') : '');
  if (field.startsWith('/vratio_v')) return 'VRATIO';
  if (!field.startsWith('/')) return FIELD_NAMES[field] || field.replace(/_/g, ' ');
  return field.slice(1).replace(/\//g, ' ').replace(/_/g, ' ');
}
// The form's words for the module's error object: "COUT: <what is wrong and the fix>". `name`
// (a string, '' for none) replaces the field's name; the file is said only when it is not the
// form's own (the design, the requirements, or `formFile`): a calibration or a log beside it,
// with where in it (its line, and column with its name, JSON pointer or field).
function formMessage(r, name, formFile) {
  const other = r.file && r.file !== formFile && r.file !== (state && state.origin) && r.file !== reqOrigin;
  const where = [];
  if (other) where.push(r.file);
  if (r.line) where.push(`line ${r.line}` + (r.column ? `, column ${r.column}` : '') + (r.column_name ? ` (${r.column_name})` : ''));
  if (other) where.push(r.pointer, r.field);
  const n = typeof name === 'string' ? name : other ? '' : fieldName(errKey(r));
  return pageUnits([n, ...where, r.detail].filter(Boolean).join(': '));
}
// Show r (the module's error object, or null to clear) in the message element el, marking
// `inputs`; `name`: formMessage's.
function setErr(el, r, inputs = [], name) {
  for (const x of $$(`[aria-describedby="${el.id}"]`)) { x.removeAttribute('aria-invalid'); x.removeAttribute('aria-describedby'); x.classList.remove('bad'); }
  if (!r) { el.textContent = ''; delete el.dataset.cli; return; }
  const words = formMessage(r, name);
  G.shownError = r;  // the last error shown, as the module gave it (the page test reads its fields)
  el.textContent = words;
  el.dataset.cli = r.error;
  for (const x of inputs) { x.classList.add('bad'); x.setAttribute('aria-invalid', 'true'); if (el.id) x.setAttribute('aria-describedby', el.id); }
  $('#announce').textContent = words;
}
function clearErrors(scope) {
  for (const e of $$('.err[data-for]')) if (!scope || scope(e.dataset.for)) setErr(e, null);
  for (const e of $$('.bad')) if (!scope || scope(e.dataset.pointer || e.dataset.stagePtr || e.id)) {
    e.classList.remove('bad'); e.removeAttribute('aria-invalid'); e.removeAttribute('aria-describedby');
  }
}
function showError(r) {
  const field = errKey(r);
  let best = null;
  for (const e of $$('.err[data-for]')) {
    const f = e.dataset.for;
    if (f && (field === f || field.startsWith(f + '/')) && (!best || f.length > best.dataset.for.length)) best = e;
  }
  const inputs = [];
  for (const el of $$('[data-pointer]')) if (field && (el.dataset.pointer === field || field.startsWith(el.dataset.pointer + '/'))) inputs.push(el);
  for (const el of $$('[data-stage-ptr]')) if (field && (el.dataset.stagePtr === field || field.startsWith(el.dataset.stagePtr + '/'))) inputs.push(el);
  // A stage field's message names the stage; the stages' JSON is marked with it.
  if (field.startsWith('/stages') && !inputs.length) inputs.push($('#stages'));
  setErr(best || $('#design-error'), r, inputs);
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
const ROW_CONCERN = { bandwidth_hz: 'bandwidth', f_mid_hz: 'bandwidth', f_out_hz: 'bandwidth', poles_hz: 'bandwidth',
  noise_rms_dps: 'noise', noise_bandwidth_hz: 'noise', range_limit_min: 'range', range_limit_max: 'range', 'adc.effective_bits': 'adc' };
function row(tbody, label, key, value, shown) {
  const tr = document.createElement('tr');
  const th = document.createElement('td');
  th.textContent = label;
  if (TERM_OF[label]) th.title = TERMS[TERM_OF[label]][1];
  if (ROW_CONCERN[key]) tr.dataset.concern = ROW_CONCERN[key];
  tr.append(th, cell(key, value, shown));
  tbody.append(tr);
  return tr;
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
  // The ranges as info prints them (Eq. 1.16): the usable range, the smaller of the part's rated
  // range and the swing, with what binds on each side; then the two it comes from.
  const rr = j.rated_range, R = 'rated_range.';
  const usable = rowSpans(tb, 'usable range', [[R + 'usable_min_dps', rr.usable_min_dps], [R + 'usable_max_dps', rr.usable_max_dps]],
    spanText(rr.usable_min_dps, rr.usable_max_dps) + ' — ' + bindingText(j), 'range');
  usable.classList.add('binding');
  // info's "rated" line, in °/s.
  let rated = `±${g4(rr.rated_dps)} °/s`;
  if (rr.rated_typ_dps !== null) rated += ` (typ ±${g4(rr.rated_typ_dps)})`;
  if (rr.multiplier !== 1) rated += `, x${g4(rr.multiplier)} by REXT`;
  if (rr.capped_at_rate_limit) rated += ' (capped at the part\'s rate_limit_dps)';
  rowSpans(tb, 'rated range (part)', [[R + 'rated_dps', rr.rated_dps]], rated, 'range');
  rowSpans(tb, `swing range (node ${j.output_node})`, [[R + 'swing_min_dps', rr.swing_min_dps], [R + 'swing_max_dps', rr.swing_max_dps]],
    spanText(rr.swing_min_dps, rr.swing_max_dps) + ' (output swing or ADC span)', 'range');
  row(tb, `swing min`, 'range_min_dps', j.range_min_dps, num(j.range_min_dps, DPS, 5));
  row(tb, `swing max`, 'range_max_dps', j.range_max_dps, num(j.range_max_dps, DPS, 5));
  row(tb, 'min set by', 'range_limit_min', j.range_limit_min, limitText(j.range_limit_min));
  row(tb, 'max set by', 'range_limit_max', j.range_limit_max, limitText(j.range_limit_max));
  row(tb, 'bandwidth (chain −3 dB)', 'bandwidth_hz', j.bandwidth_hz, eng(j.bandwidth_hz, 'Hz'));
  row(tb, 'f_mid (CMID pole)', 'f_mid_hz', j.f_mid_hz, eng(j.f_mid_hz, 'Hz'));
  row(tb, 'f_out (output pole)', 'f_out_hz', j.f_out_hz, eng(j.f_out_hz, 'Hz'));
  row(tb, 'poles', 'poles_hz', j.poles_hz, j.poles_hz.length ? j.poles_hz.map(p => eng(p, 'Hz')).join(', ') : 'none');
  row(tb, "ROUT′", 'rout_eff_ohm', j.rout_eff_ohm, eng(j.rout_eff_ohm, 'Ω', 6));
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
  // The error budget at the ADC node (docs/theory.md Eqs. 10.3-10.8), as info --json gives it.
  if (j.error_budget) {
    const b = j.error_budget;
    // A figure not given has no value (null, not 0): shown as the core's note, "not given" with
    // the figure to add.
    b.contributors.forEach((c, i) =>
      row(tb, `${c.name} (${c.effect})`, `error_budget.contributors.${i}.dps`, c.dps,
          c.dps === null ? c.note : `${num(c.dps, DPS, 4)}, ${num(c.lsb, 'LSB', 3)}`));
    // The totals leave out the figures not given, and say which.
    const without = b.excluded.length ? ` (excludes ${b.excluded.join(', ')}: not given)` : '';
    row(tb, 'error budget RSS', 'error_budget.rss_dps', b.rss_dps, `${num(b.rss_dps, DPS, 4)}, ${num(b.rss_lsb, 'LSB', 3)}${without}`);
    row(tb, 'error budget worst case', 'error_budget.worst_dps', b.worst_dps,
        `${num(b.worst_dps, DPS, 4)}, ${num(b.worst_lsb, 'LSB', 3)}${without}`);
  }
  placeWarnings(tb, j.warnings);
}
// A number as C's %.4g prints it (the CLI's figures in info's range lines).
function g4(v) {
  if (v === 0 || !isFinite(v)) return String(v);
  const e = Math.floor(Math.log10(Math.abs(Number(v.toPrecision(4)))));
  if (e < -4 || e >= 4) return v.toExponential(3).replace(/\.?0+e/, 'e').replace(/e([+-])(\d)$/, 'e$10$2');
  const t = v.toPrecision(4);
  return t.includes('.') ? t.replace(/0+$/, '').replace(/\.$/, '') : t;
}
// "±150 °/s" for a symmetric span, "-80 to +280 °/s" otherwise: the CLI's span_text in °/s.
function spanText(lo, hi) {
  if (Math.abs(lo + hi) < 1e-6 * Math.abs(hi)) return `±${g4(hi)} °/s`;
  return `${g4(lo)} to ${hi >= 0 ? '+' : ''}${g4(hi)} °/s`;
}
// What sets the usable range on each side, in the core's words (info --json's usable_set_by).
function bindingText(j) {
  const lo = pageUnits(j.usable_set_by.min), hi = pageUnits(j.usable_set_by.max);
  return lo === hi ? `set by ${lo}` : `min set by ${lo}, max by ${hi}`;
}
// A summary row whose cell holds several keyed values (hidden spans) and one shown text.
function rowSpans(tbody, label, keyed, shown, concern) {
  const tr = document.createElement('tr');
  const th = document.createElement('td'), td = document.createElement('td');
  th.textContent = label;
  for (const [key, value] of keyed) { const sp = valueSpan(key, value, ''); sp.hidden = true; td.append(sp); }
  td.append(shown);
  if (concern) tr.dataset.concern = concern;
  tr.append(th, td);
  tbody.append(tr);
  return tr;
}
// Each warning the module returns, as a row under the figure it concerns (the range, the
// bandwidth, the noise, the ADC), in the summary's units; one it cannot place goes first.
const CONCERNS = [['adc', /\bADC\b|alias|LSB|Nyquist|fs\/2/i], ['noise', /noise/i],
                  ['range', /range|swing|rated|REXT|ROUT|span|rail|null|saturat|clip/i],
                  ['bandwidth', /bandwidth|COUT|CMID|pole|band-pass|passband|Hz/i]];
function concernOf(text) { for (const [c, re] of CONCERNS) if (re.test(text)) return c; return ''; }
function placeWarnings(tb, warnings) {
  warnings.forEach((t, i) => {
    const c = concernOf(t);
    const rows = c ? $$(`tr[data-concern="${c}"]`, tb) : [];
    const tr = document.createElement('tr'); tr.className = 'warn';
    const td = document.createElement('td'); td.colSpan = 2;
    td.append(valueSpan(`warnings.${i}`, t, 'warning: ' + pageUnits(t)));
    tr.append(td);
    if (rows.length) rows[rows.length - 1].after(tr); else tb.prepend(tr);
  });
}
// A panel's warnings (the module's, as the CLI prints them) under its result.
function panelWarnings(box, warnings) {
  if (!warnings || !warnings.length) return;
  const ul = document.createElement('ul'); ul.className = 'warnings';
  warnings.forEach((t, i) => { const li = document.createElement('li'); li.append(valueSpan(`warnings.${i}`, t, 'warning: ' + pageUnits(t))); ul.append(li); });
  box.append(ul);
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
  // Drawn at the container's width in CSS pixels (so the 11 px text stays 11 px on a phone);
  // R leaves room for half of the last frequency label ("100 k").
  const W = o.width || 620, H = o.height || 170, L = 58, R = 22, T = 8, B = 30;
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
// The plots' widths, read once and again on a resize (reading clientWidth during a recompute
// would force a layout between the summary's and the plots' redraws).
const plotWidths = {};
function plotWidth(id) {
  if (plotWidths[id] === undefined) plotWidths[id] = Math.max(280, Math.min(900, Math.round($(id).clientWidth || 620)));
  return plotWidths[id];
}
let lastPlots = null;  // what the plots show, to redraw them at a new width
function renderBode(b) {
  const f = b.frequency_hz, width = plotWidth('#bode');
  $('#bode').innerHTML =
    panel({ x: f, logx: true, y: [b.magnitude_db], xlabel: 'frequency (Hz)', ylabel: 'magnitude (dB re 1 V/(°/s))', width }) +
    panel({ x: f, logx: true, y: [b.phase_deg], xlabel: 'frequency (Hz)', ylabel: 'phase (°)', width });
  lastPlots = { ...lastPlots, bode: b };
}
// The step curve: stepCurve()'s Float64Arrays (time_s, output_v), drawn at once.
function renderStepCurve(c, rate) {
  $('#step-label').textContent = `(0 → ${num(rate, DPS, 4)} at t = 0)`;
  $('#step').innerHTML = panel({ x: Array.from(c.time_s, v => v * 1e3), y: [c.output_v], xlabel: 'time (ms)',
                                 ylabel: `output at ${state.design.output || 'rateout'} (V)`, height: 190, width: plotWidth('#step') });
  lastPlots = { ...lastPlots, step: [c, rate] };
}
// The step figures: step()'s object, the CLI's step --json (simulated and analytic).
// The schematic, the SVG the report shows (the library draws it; the page only inserts it).
function renderSchematic(r) {
  const box = $('#schematic');
  box.classList.toggle('stale', !!r.error);
  if (r.error) return;
  box.innerHTML = r.svg.slice(r.svg.indexOf('<svg'));
}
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
const FIELD_INPUTS = { bandwidth_hz: ['#cout-target'], series: ['#cout-series'], range_dps: ['#rnull-min', '#rnull-max'], full_scale_dps: ['#range-fs'],
  calibration: ['#range-cal'], trials: ['#tol-trials'], seed: ['#tol-seed'], spec: [] };
// The message of a panel's request field (its data-for), marking the field's inputs.
function fieldErr(field, r) { setErr($(`.err[data-for="${field}"]`), r, (FIELD_INPUTS[field] || []).map(x => $(x))); }
function panelCall(id, field, command, f, render) {
  const r = f();
  const box = $(id);
  fieldErr(field, r.error ? r : null);
  if (r.error) { box.classList.add('stale'); return; }
  box.classList.remove('stale');
  render(box, r);
  panelWarnings(box, r.warnings);
}
function renderPanels() {
  const t = text(), o = state.origin;
  panelCall('#cout-result', 'bandwidth_hz', 'cout', () => call('cout', t, o, $('#cout-target').value, $('#cout-series').value), (box, r) => {
    const pairs = [['COUT exact', 'cout_exact_f', r.cout_exact_f, eng(r.cout_exact_f, 'F', 6)],
                   ['max bandwidth', 'max_bandwidth_hz', r.max_bandwidth_hz, eng(r.max_bandwidth_hz, 'Hz')]];
    r.candidates.forEach((c, i) => pairs.push([`${c.series} ${c.side}`, `candidates.${i}.cout_f`, c.cout_f,
      `${eng(c.cout_f, 'F', 3)} → ${eng(c.bandwidth_hz, 'Hz')} (${c.error_percent >= 0 ? '+' : ''}${num(c.error_percent, '%', 3)})`]));
    kv(box, 'cout', pairs);
  });
  panelCall('#rnull-result', 'range_dps', 'rnull', () => call('rnull', t, o, $('#rnull-min').value, $('#rnull-max').value), (box, r) => kv(box, 'rnull', [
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
  // A message about the calibration (its file is the error's) shows under its field, any other
  // under the full scale.
  const calErr = cal.error ? cal : (rr.error && cal.origin && rr.file === cal.origin ? rr : null);
  // The calibration's message keeps its file's name (the user's file, not the design).
  setErr($('.err[data-for="calibration"]'), calErr, [$('#range-cal')], FIELD_NAMES.calibration);
  fieldErr('full_scale_dps', rr && rr.error && !calErr ? rr : null);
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
  panelWarnings($('#range-result'), r.warnings);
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
  const tc = performance.now();
  clearErrors(f => f && f.startsWith('/'));
  setErr($('#design-error'), null);
  lap('errors_ms', tc);
  if (info.error) { showError(info); $('#results').classList.add('stale'); return false; }
  $('#results').classList.remove('stale');
  G.lastError = null;
  state = { origin, design, label: state && state.label };
  const tn = performance.now();
  renderNotes(design);
  updatePartRows(design);
  lap('notes_ms', tn);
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
  if (!curve.error) { curves.step = curve; curve.rate = rate; curve.span = stepSpan(info.poles_hz); renderStepCurve(curve, rate); }
  lap('step_draw_ms', tsd);
  G.timings.recompute_ms.push(performance.now() - t0);
  const mine = ++generation;
  $('#step-metrics').classList.add('pending');
  G.pending = true;
  setTimeout(() => {
    if (mine !== generation) return;
    const tu = performance.now();
    writeUrl();
    lap('url_ms', tu);
    const td = performance.now();
    const st = call('step', t, origin, rate);
    G.timings.step_metrics_ms.push(performance.now() - td);
    $('#step-metrics').classList.toggle('stale', !!st.error);
    if (!st.error) renderStepMetrics(st);
    renderSchematic(call('schematic', t, origin));
    renderPanels();
    if (typeof allanDesignChanged === 'function') allanDesignChanged();  // allan_view.js
    $('#step-metrics').classList.remove('pending');
    G.timings.deferred_ms.push(performance.now() - td);
    G.pending = false;
  }, 0);
  return true;
}
// A committed edit: the design the inputs describe, tried; the page now holds edits.
function onInput() {
  const { design, jsonErrors } = designFromInputs();
  (G.commits = G.commits || []).push(JSON.stringify(design));
  if (text() !== JSON.stringify(design)) markEdited();
  if (jsonErrors.length) { clearErrors(f => f && f.startsWith('/')); showError(jsonErrors[0]); return; }
  tryDesign(design, state.origin);
}
// Load a design into the inputs; `label` is what "Start from" shows for it ("adxrs150", or
// "imported: my.json", "designed: ..."). A design that fails is still shown (its message under
// its field) but an import is checked first and refused (importText).
function load(design, origin, label) {
  flushPending();
  state = state || { origin, design };
  fillInputs(design);
  if (!tryDesign(design, origin)) state = { origin, design };
  edited = false;
  state.label = label || origin;
  G.commits = [];
  updateStart();
}

// ---- "Start from" tells the truth: the shipped design as loaded, or what the page holds -------
let edited = false;
function markEdited() { if (!edited) { edited = true; updateStart(); } }
function updateStart() {
  const sel = $('#start');
  const shipped = state && (state.origin.match(/^designs\/([^/]*)\.json$/) || [])[1];
  let cur = $('#start-current');
  const exact = shipped && designs[shipped] !== undefined && !edited && state.label === state.origin;
  if (exact) { if (cur) cur.remove(); sel.value = shipped; return; }
  if (!cur) { cur = new Option('', ''); cur.id = 'start-current'; sel.prepend(cur); }
  const what = state.label && state.label !== state.origin ? state.label : shipped || state.origin;
  cur.textContent = `${what}${edited ? ' (edited)' : ''}`;
  sel.value = '';
}
// Picking a shipped design: asks before it discards edits.
function startFrom(name) {
  if (!designs[name]) return;
  if (edited && !confirm(`Discard your edits (${$('#start-current') ? $('#start-current').textContent : 'the page\'s design'}) and start from ${name}?`)) {
    updateStart();
    return;
  }
  load(JSON.parse(designs[name]), `designs/${name}.json`);
  status(`Started from ${name}.`);
}
function status(t) { $('#status').textContent = t; }

// ---- the part: a switch drops or adds the pins the part has, and says what changed ------------
// Whether the part (a design's "part" member) has the pin, as the core's part reader says; null
// when it cannot tell.
function partHasPin(part, pin) { const r = call('partPins', JSON.stringify(part), state ? state.origin : ''); return r.error ? null : r.pins.includes(pin); }
function partObject(p) { if (typeof p === 'string') { try { return JSON.parse(parts[p]); } catch (e) { return null; } } return p; }
function switchPart(name) {
  flushPending();
  if (name === '__embedded') return;
  const { design: d } = designFromInputs();
  const old = partObject(d.part), p = partObject(name);
  if (!p) return;
  const changes = [];
  d.part = name;
  d.external = d.external || {};
  const hasCmid = partHasPin(name, 'CMID') !== false;
  if (!hasCmid && d.external.cmid) { delete d.external.cmid; changes.push(`CMID removed (the ${p.model} has no CMID pin)`); }
  if (hasCmid && !d.external.cmid) { d.external.cmid = { value: '100n', tolerance_percent: 10 }; changes.push(`CMID 100 nF added (the ${p.model} needs one; the family default)`); }
  if (d.vratio_v !== undefined) {
    const lo = p.vratio_min_v || 0, hi = p.vratio_max_v !== undefined ? p.vratio_max_v : p.supply_v;
    if (!p.ratiometric) { delete d.vratio_v; changes.push(`VRATIO removed (the ${p.model} is not ratiometric)`); }
    else if (!(d.vratio_v > lo && d.vratio_v <= hi)) { delete d.vratio_v; changes.push(`VRATIO set to the ${p.model}'s ${p.vratio_ref_v || p.supply_v} V`); }
  }
  fillInputs(d);
  const ok = tryDesign(d, state.origin);
  if (!ok) state = { origin: state.origin, design: d, label: state.label };
  markEdited();
  status(`Part ${old ? old.model : '?'} → ${p.model}: ${changes.length ? changes.join('; ') : 'the same pins'}.`);
}
// The CMID row on a part without a CMID pin: no field, a note.
function updatePartRows(design) {
  const p = partObject(design.part), none = !!p && partHasPin(design.part, 'CMID') === false;
  for (const el of $$('#row-cmid input')) { el.disabled = !!none; if (none) el.value = ''; }
  $('#part-note').textContent = none ? `The ${p.model} has no CMID pin: its demodulator's pole is internal (theory Eq. 1.12).` : '';
}

// ---- the URL fragment: the design and the panels' inputs -------------------------------------
const PANEL_INPUTS = ['#cout-target', '#cout-series', '#rnull-min', '#rnull-max', '#range-fs', '#tol-trials', '#tol-seed',
  '#tol-bw-lo', '#tol-bw-hi', '#tol-s-lo', '#tol-s-hi', '#tol-n-lo', '#tol-n-hi'];
function urlState() {
  const panels = {};
  for (const id of PANEL_INPUTS) panels[id.slice(1)] = $(id).value;
  return { origin: state.origin, design: state.design, label: state.label !== state.origin ? state.label : undefined, edited: edited || undefined, panels };
}
function writeUrl() { if (state) history.replaceState(null, '', '#' + encodeURIComponent(JSON.stringify(urlState()))); }
function restorePanels(panels) {
  if (!panels || typeof panels !== 'object') return;
  for (const id of PANEL_INPUTS) if (typeof panels[id.slice(1)] === 'string') $(id).value = panels[id.slice(1)];
}
async function copyLink() {
  flushPending();
  writeUrl();
  const link = location.href;
  G.lastLink = link;
  let ok = false;
  try { await navigator.clipboard.writeText(link); ok = true; } catch (e) {
    const ta = document.createElement('textarea'); ta.value = link; document.body.append(ta); ta.select();
    try { ok = document.execCommand('copy'); } catch (x) { ok = false; }
    ta.remove();
  }
  status(ok ? 'Link copied: it opens the page with this design and the panels\' inputs.' : 'Copy the link from the address bar: this browser refused the clipboard.');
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
  flushPending();
  for (const f of ['trials', 'seed', 'spec']) fieldErr(f, null);
  const t = text(), o = state.origin;
  const t0 = performance.now();
  const r = await slowCall('#tol-run', '#tol-status', 'tolerance', t, o, $('#tol-trials').value.trim(), $('#tol-seed').value.trim(),
                           JSON.stringify(toleranceSpecs()));
  const ms = performance.now() - t0;
  (G.timings.tolerance_ms = G.timings.tolerance_ms || []).push(ms);
  const box = $('#tol-result');
  if (r.error) {
    fieldErr($(`.err[data-for="${r.field}"]`) ? r.field : 'trials', r);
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
  panelWarnings(sp, r.warnings);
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
function clearReqErrors() { for (const e of $$('[data-rfor]')) setErr(e, null); for (const e of $$('[data-req].bad')) e.classList.remove('bad'); }
const REQ_NAMES = { '/part': 'Part', '/range_dps': 'Rate range', '/range_dps/margin_percent': 'Range margin', '/bandwidth_hz': 'Bandwidth min',
  '/adc': 'ADC', '/alias_rejection_db': 'Alias rejection', '/yield': 'Yield target', '/series': 'Series' };
function showReqError(r) {
  let field = errKey(r);
  if (REQ_KEY_FIELD[field]) field = REQ_KEY_FIELD[field];
  let best = null;
  for (const e of $$('[data-rfor]')) {
    const f = e.dataset.rfor;
    if (f && (field === f || field.startsWith(f + '/')) && (!best || f.length > best.dataset.rfor.length)) best = e;
  }
  const inputs = $$('[data-req]').filter(el => field && (el.dataset.req === field || el.dataset.req.startsWith(field + '/') || field.startsWith(el.dataset.req + '/')));
  const el = best || $('#req-error');
  // The form's words: the requirement's name and the error's detail (the CLI's message in data-cli).
  setErr(el, r, inputs, REQ_NAMES[best ? best.dataset.rfor : ''] || '');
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
// A text cell of the design's result, in the summary's units (its data-value, where it has one, keeps the CLI's text).
function textCell(s) { const td = document.createElement('td'); td.className = 'left'; td.textContent = pageUnits(String(s)); return td; }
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
  // A tolerance the part's sheet does not print is null: the CLI's words, "not given"; a part
  // with none (0: the gyro, an op-amp, a connection) shows the page's dash for the CLI's "-".
  const bomRows = r.bill_of_materials.map((b, i) => {
    const v = textCell(b.value_text); v.dataset.key = `bill_of_materials.${i}.value`; v.dataset.value = JSON.stringify(b.value);
    const ref = textCell(b.ref); ref.dataset.key = `bill_of_materials.${i}.ref`; ref.dataset.value = b.ref;
    return [ref, textCell(b.kind), v, cell(`bill_of_materials.${i}.tolerance_percent`, b.tolerance_percent,
      b.tolerance_percent === null ? 'not given' : b.tolerance_percent > 0 ? num(b.tolerance_percent, '%', 3) : '—'),
            textCell(b.series || '—'), textCell(b.role)];
  });
  const choiceRows = r.choices.map((c, i) => {
    const ch = textCell(c.choice); ch.dataset.key = `choices.${i}.choice`; ch.dataset.value = c.choice;
    return [textCell(c.part), ch, textCell(c.reason)];
  });
  const warn = document.createElement('ul'); warn.className = 'warnings';
  warn.dataset.key = 'warnings'; warn.dataset.value = JSON.stringify(r.warnings);
  for (const w of r.warnings) { const li = document.createElement('li'); li.textContent = 'warning: ' + pageUnits(w); warn.append(li); }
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
    '  try { r = M[fn](...args); } catch (x) { r = JSON.stringify({ error: "internal error: " + x, detail: "internal error: " + x, field: "" }); }\n' +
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
// The SPICE deck with the CLI's analyses (`gyrochain spice --ac FROM:TO:50` over the Bode
// plot's sweep, or `--tran STEP:STOP --rate RATE` over the step plot's span) and `--wrdata`, so
// `ngspice -b NAME_ac.cir` runs it and writes NAME_ac.txt (tests/web/page_test.mjs runs both).
function spiceDeck(kind) {
  const name = state.design.name || 'design', c = curves.response, st = curves.step;
  const r = kind === 'tran'
    ? call('spiceRun', text(), state.origin, 0, 0, 0, st.span / 1000, st.span, st.rate, `${name}_tran.txt`)
    : call('spiceRun', text(), state.origin, c.lo, c.hi, 50, 0, 0, 100, `${name}_ac.txt`);
  return r.error ? r : { name: `${name}_${kind}.cir`, deck: r.deck };
}
function exportSpice() {
  flushPending();
  const r = spiceDeck($('#spice-analysis').value);
  if (r.error) return showError(r);
  download(r.name, r.deck, 'text/plain');
  status(`${r.name}: run it with ngspice -b ${r.name}; it writes the output's curve to ${r.name.replace(/\.cir$/, '.txt')}.`);
}
// One tidy CSV per curve: the Bode sweep (response --json's columns) and the step curve.
function exportCsv() {
  flushPending();
  const c = curves.response, resp = call('response', text(), state.origin, c.lo, c.hi, c.points);
  if (resp.error) return showError(resp);
  let csv = 'frequency_hz,gain_mv_per_dps,magnitude_db,phase_deg,group_delay_s\n';
  for (const p of resp.points) csv += [p.frequency_hz, p.gain_mv_per_dps, p.magnitude_db, p.phase_deg, p.group_delay_s].join(',') + '\n';
  download((state.design.name || 'design') + '_bode.csv', csv, 'text/csv');
}
function exportStepCsv() {
  flushPending();
  let csv = 'time_s,output_v\n';
  for (let i = 0; i < curves.step.time_s.length; i++) csv += curves.step.time_s[i] + ',' + curves.step.output_v[i] + '\n';
  download((state.design.name || 'design') + '_step.csv', csv, 'text/csv');
}
// What a file that is not a design looks like, and where it belongs; '' for a design.
function wrongKind(v, content) {
  if (v === undefined) {
    const first = content.trim().split(/\r?\n/)[0] || '';
    if (/,/.test(first)) return 'this looks like a CSV file (readings or a log), not a design: a readings CSV goes in the REXT panel\'s "Measured calibration"';
    return null;
  }
  if (Array.isArray(v)) return 'this is a JSON array, not a design: a list of stages goes in "Stages as JSON"';
  if (v === null || typeof v !== 'object') return 'this is not a design: a design is a JSON object with "part" and "external" (designs/README.md)';
  if (v.external && typeof v.external === 'object' || typeof v.part === 'string' && !('range_dps' in v)) return '';
  if ('range_dps' in v && ('bandwidth_hz' in v || 'adc' in v || 'yield' in v))
    return 'this is a requirements file: open it in the "Requirements → design" panel (paste it in its Requirements JSON)';
  if ('model' in v && ('sensitivity_mv_per_dps' in v || 'supply_v' in v))
    return 'this is a part file: pick a shipped part in "Part", or give it as a design\'s "part" object';
  if ('slope_dps_per_v' in v || 'intercept_dps' in v || 'fit' in v || 'inverse_fit' in v)
    return 'this is a calibration file (calibrate --out): paste or upload it in the REXT panel\'s "Measured calibration"';
  if ('segments' in v) return 'this is a rate profile (simulate --profile), not a design';
  return 'this is not a design: a design is a JSON object with "part" and "external" (designs/README.md)';
}
// An import: a design is checked by the module before it replaces anything; a wrong kind of
// file or a bad design is refused with what it is, and the page keeps its last good state.
G.importText = (content, fileName) => {
  flushPending();
  let d;
  try { d = JSON.parse(content); } catch (e) { d = undefined; }
  const kind = wrongKind(d, content);
  const refuse = why => { setErr($('#design-error'), { error: `${fileName}: ${why}`, file: fileName, detail: why }, [], ''); status(`Not imported: ${fileName}.`); return false; };
  if (kind === null) return refuse('not valid JSON, and not a design');
  if (kind) return refuse(kind);
  const r = call('info', JSON.stringify(d), fileName);
  if (r.error) return refuse('not imported, the design has an error: ' + formMessage(r, undefined, fileName));
  if (edited && !confirm(`Discard your edits and open ${fileName}?`)) return false;
  load(d, fileName, `imported: ${fileName}`);
  status(`Imported ${fileName}${d.name ? ' (' + d.name + ')' : ''}.`);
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
  sel.addEventListener('change', () => startFrom(sel.value));
  renderTerms();
  for (const el of $$('[data-pointer]')) {
    if (el.id === 'part') el.addEventListener('change', () => switchPart(el.value));
    else if (el.tagName === 'SELECT') el.addEventListener('change', onInput);
    else commitOn(el, onInput);
  }
  const panelChanged = () => { renderPanels(); writeUrl(); };
  for (const id of ['#cout-target', '#rnull-min', '#rnull-max', '#range-fs']) commitOn($(id), panelChanged);
  $('#cout-series').addEventListener('change', panelChanged);
  for (const id of PANEL_INPUTS) if (!['#cout-target', '#cout-series', '#rnull-min', '#rnull-max', '#range-fs'].includes(id)) $(id).addEventListener('change', writeUrl);
  commitOn($('#range-cal'), () => { if ($('#range-cal').value.trim() === '') { calName = ''; $('#range-cal-name').textContent = ''; } renderPanels(); });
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
  $('#req-load').addEventListener('click', () => {
    if (!lastDesign) return;
    if (edited && !confirm(`Discard your edits and load the designed ${lastDesign.design}?`)) return;
    load(JSON.parse(lastDesign.design_json), lastDesign.design + '.json', `designed: ${lastDesign.design}`);
    status(`Loaded the designed ${lastDesign.design} (from ${reqOrigin}) into the page: its components are in the inputs, its summary below.`);
    $('#inputs').scrollIntoView({ block: 'start' });
  });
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
  $('#export-step-csv').addEventListener('click', exportStepCsv);
  $('#copy-link').addEventListener('click', copyLink);
  G.copyLink = copyLink;
  G.spiceDeck = spiceDeck;
  let resizeFrame = 0;
  window.addEventListener('resize', () => {
    cancelAnimationFrame(resizeFrame);
    resizeFrame = requestAnimationFrame(() => { for (const k of Object.keys(plotWidths)) delete plotWidths[k]; if (lastPlots && lastPlots.bode) renderBode(lastPlots.bode); if (lastPlots && lastPlots.step) renderStepCurve(...lastPlots.step); });
  });
  let fromUrl = null;
  if (location.hash.length > 1) try { fromUrl = JSON.parse(decodeURIComponent(location.hash.slice(1))); } catch (e) { fromUrl = null; }
  if (fromUrl && fromUrl.design) {
    restorePanels(fromUrl.panels);
    const origin = typeof fromUrl.origin === 'string' ? fromUrl.origin : 'design.json';
    load(fromUrl.design, origin, typeof fromUrl.label === 'string' ? fromUrl.label : origin);
    if (fromUrl.edited) markEdited();
  } else load(JSON.parse(designs.adxrs150), 'designs/adxrs150.json');
  if (typeof startAllanView === 'function') startAllanView();  // allan_view.js
  G.load = load;
  G.state = () => state;
  G.pageUnits = pageUnits;
  G.ready = true;
  document.body.dataset.ready = '1';
}
start();
