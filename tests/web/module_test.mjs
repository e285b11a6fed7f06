// The module's test in Node, no browser (issue 17, "Node runs the module on every shipped
// design"): build-web/gyrochain.js against the native CLI (build/gyrochain, or $GYROCHAIN_CLI).
// For every design in designs/*.json it compares the module's info, response, step, cout, rnull,
// range and calibrate with the CLI's --json for the same arguments: both answer with the same
// JSON, or both refuse with the same message (the module's "error" is the CLI's line after
// "gyrochain: error: ").
//
// Tolerance: numbers agree to 1e-11 relative (|a - b| <= 1e-11 max(|a|, |b|)); strings, keys,
// array lengths, nulls and booleans exactly. Why not exact: the module is built from the same
// sources with -ffp-contract=off like the CLI, but its libm is emscripten's musl, whose exp, log,
// atan2 and the complex functions round some arguments to the other neighbouring double than
// glibc's does. That last-ulp difference (1e-16) shows in most response points, and grows where
// the result cancels or comes from a search or an integral: the group delay and gain far above
// the poles (the modal sum of H and dH/df nearly cancels; the gain is allowed 1e-17 V/(deg/s)
// and the group delay 1e-15 s absolute, 1e-15 and 1e-12 of their values at DC), the
// -3 dB bisection on ln f (theory Eq. 2.7), the COUT searches (cout_restore_f, 1e-12) and the
// noise integral (Eq. 8.7). The test prints how many numbers differ and the largest difference;
// a real difference (a formula, a default, a rounding step) is far above 1e-11.
//
// Run by scripts/web --test and by CTest (web_module) when build-web/gyrochain.js exists.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const cli = process.env.GYROCHAIN_CLI || path.join(root, 'build/gyrochain');
const require = createRequire(import.meta.url);
const M = await require(path.join(root, 'build-web/gyrochain.js'))();

let failures = 0, checks = 0, inexact = 0, worst = { rel: 0, at: '' }, currentWhat = '';
function check(ok, what) {
  checks++;
  if (!ok) { failures++; console.log('FAIL ' + what); }
}
// The CLI's answer: its JSON, or {"error": message} for exit status 2.
function runCli(args) {
  const r = spawnSync(cli, args, { cwd: root, encoding: 'utf8' });
  if (r.status === 0) return JSON.parse(r.stdout);
  return { error: r.stderr.trim().replace(/^gyrochain: error: /, ''), status: r.status };
}
// Exact equality of two JSON values; the first difference as a path, or '' when equal.
function diff(a, b, at = '') {
  if (typeof a === 'number' && typeof b === 'number') {
    if (a === b) return '';
    const rel = Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b));
    // Far above the poles the gain and the group delay fall as 1/f^n while their rounding stays
    // that of the low-frequency values (12.5 mV/(deg/s), ms): absolute floors of about 1e-15 of
    // those (1e-14 mV/(deg/s), the old 1e-17 V/(deg/s)) and 1e-12 (delay: at -200 dB, in the ADC
    // design's 5-pole chain). (1e-8 dB and 1e-9 deg for the magnitude and phase: the gain is
    // 1e-10 at -200 dB.)
    const floor = { group_delay_s: 1e-15, gain_mv_per_dps: 1e-14, magnitude_db: 1e-8, phase_deg: 1e-9 }[at.split('/').pop()] || 0;
    if (!(rel <= 1e-11 || Math.abs(a - b) <= floor)) return `${at}: ${a} vs ${b} (${rel.toExponential(1)} relative)`;
    inexact++;
    if (rel > worst.rel) worst = { rel, at: currentWhat + ' ' + at };
    return '';
  }
  if (Array.isArray(a) && Array.isArray(b)) {
    if (a.length !== b.length) return `${at}: ${a.length} vs ${b.length} items`;
    for (let i = 0; i < a.length; i++) { const d = diff(a[i], b[i], `${at}/${i}`); if (d) return d; }
    return '';
  }
  if (a && b && typeof a === 'object' && typeof b === 'object') {
    const ka = Object.keys(a).sort(), kb = Object.keys(b).sort();
    if (ka.join() !== kb.join()) return `${at}: keys ${ka} vs ${kb}`;
    for (const k of ka) { const d = diff(a[k], b[k], `${at}/${k}`); if (d) return d; }
    return '';
  }
  return a === b ? '' : `${at}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}
// One comparison: the module's answer (JSON text) against the CLI's for `args`.
function compare(what, moduleText, args, drop = []) {
  currentWhat = what;
  const got = JSON.parse(moduleText), want = runCli(args);
  for (const k of drop) delete got[k];
  if (want.error !== undefined) {
    check(want.status === 2 && got.error === want.error,
      `${what}: CLI exit ${want.status} "${want.error}", module ${JSON.stringify(got.error ?? got).slice(0, 200)}`);
    return want;
  }
  const d = got.error !== undefined ? `module error "${got.error}"` : diff(got, want);
  check(d === '', `${what}: ${d}`);
  return want;
}

const readingsFile = 'designs/data/paper_like_readings.csv';
const readings = fs.readFileSync(path.join(root, readingsFile), 'utf8');
const designs = fs.readdirSync(path.join(root, 'designs')).filter(f => f.endsWith('.json')).sort();
for (const f of designs) {
  const file = 'designs/' + f, text = fs.readFileSync(path.join(root, file), 'utf8');
  const info = compare(`${f} info`, M.info(text, file), ['info', '--json', file]);
  compare(`${f} response`, M.response(text, file, 0.1, 1e5, 500),
    ['response', '--json', file, '--from', '0.1', '--to', '100000', '--points', '500']);
  compare(`${f} step`, M.step(text, file, 50), ['step', '--json', file, '--rate', '50'], ['time_s', 'output_v']);
  // The plots' typed-array calls: bode() is response()'s sweep and stepCurve() is step()'s curve,
  // double for double (both are the module's own numbers, so exactly).
  {
    const r = JSON.parse(M.response(text, file, 0.1, 1e5, 500)).points, b = M.bode(text, file, 0.1, 1e5, 500);
    const same = (arr, key) => arr instanceof Float64Array && arr.length === r.length && r.every((p, i) => p[key] === arr[i]);
    check(same(b.frequency_hz, 'frequency_hz') && same(b.magnitude_db, 'magnitude_db') && same(b.phase_deg, 'phase_deg'),
      `${f} bode: its Float64Arrays are response's frequency_hz, magnitude_db and phase_deg`);
    const st = JSON.parse(M.step(text, file, 50));
    if (st.error === undefined) {
      const c = M.stepCurve(text, file, 50, 5 * st.analytic.settling_time_s, 600);
      const eq = (arr, want) => arr instanceof Float64Array && arr.length === want.length && want.every((v, i) => v === arr[i]);
      check(eq(c.time_s, st.time_s) && eq(c.output_v, st.output_v), `${f} stepCurve: its Float64Arrays are step's curve`);
    }
  }
  // COUT for half and twice the design's bandwidth (the second may be past what CMID allows:
  // then both refuse with the same message).
  for (const k of [0.5, 2]) {
    const bw = String(Number((k * info.bandwidth_hz).toPrecision(3)));
    compare(`${f} cout ${bw} Hz`, M.cout(text, file, bw, 'E24'), ['cout', '--json', file, '--bandwidth', bw, '--series', 'E24']);
  }
  for (const [lo, hi] of [['-100', '200'], ['-30', '30']])
    compare(`${f} rnull ${lo}:${hi}`, M.rnull(text, file, lo, hi), ['rnull', '--json', file, `--range=${lo}:${hi}`]);
  for (const full of ['100', '400'])
    compare(`${f} range ${full}`, M.range(text, file, full), ['range', '--json', file, '--full-scale', full]);
  compare(`${f} calibrate`, M.calibrate(readings, readingsFile, text, file, ''),
    ['calibrate', '--json', readingsFile, '--design', file]);
}
// Bad arguments: the CLI's message word for word (src/present/requests.hpp checks them for both).
{
  const file = 'designs/adxrs150.json', text = fs.readFileSync(path.join(root, file), 'utf8');
  for (const bw of ['-5', '22x', '0'])
    compare(`cout --bandwidth ${bw}`, M.cout(text, file, bw, 'E12'), ['cout', '--json', file, `--bandwidth=${bw}`]);
  compare('cout --series E7', M.cout(text, file, '40', 'E7'), ['cout', '--json', file, '--bandwidth', '40', '--series', 'E7']);
  for (const [lo, hi] of [['5', '-5'], ['10', '20'], ['x', '5']])
    compare(`rnull --range ${lo}:${hi}`, M.rnull(text, file, lo, hi), ['rnull', '--json', file, `--range=${lo}:${hi}`]);
  for (const full of ['0', '-3', '1e9'])
    compare(`range --full-scale ${full}`, M.range(text, file, full), ['range', '--json', file, `--full-scale=${full}`]);
}
// The typed-array calls refuse as response and step do, with the same error object.
{
  const file = 'designs/adxrs150.json', text = fs.readFileSync(path.join(root, file), 'utf8');
  const b = M.bode(text, file, 0.1, 1e5, 0), r = JSON.parse(M.response(text, file, 0.1, 1e5, 0));
  check(r.error !== undefined && b.error === r.error && b.field === r.field, `bode --points 0: "${b.error}" vs response "${r.error}"`);
  const c = M.stepCurve(text, file, 0, 0.1, 600), s = JSON.parse(M.step(text, file, 0));
  check(s.error !== undefined && c.error === s.error && c.field === s.field, `stepCurve --rate 0: "${c.error}" vs step "${s.error}"`);
  const bad = text.replace(/"cout"\s*:\s*\{\s*"value"\s*:\s*"[^"]*"/, '"cout": {"value": "22x"');
  const bi = JSON.parse(M.info(bad, file)), bb = M.bode(bad, file, 0.1, 1e5, 500);
  check(bad !== text && bi.error !== undefined && bb.error === bi.error, `bode on a bad design: "${bb.error}" vs info "${bi.error}"`);
  // The parsed design is kept between calls: the good design again after the bad one is the good one.
  check(diff(JSON.parse(M.info(text, file)), runCli(['info', '--json', file])) === '', 'info after a bad design is the design\'s');
}
// calibrate without a design, and with --null.
compare('calibrate', M.calibrate(readings, readingsFile, '', '', ''), ['calibrate', '--json', readingsFile]);
compare('calibrate --null', M.calibrate(readings, readingsFile, '', '', '2.51'), ['calibrate', '--json', readingsFile, '--null', '2.51']);

console.log(`module_test: ${checks - failures}/${checks} comparisons with the CLI passed on ${designs.length} designs` +
  `; ${inexact} numbers differ within 1e-11 relative` + (inexact ? `, the largest ${worst.rel.toExponential(2)} at ${worst.at}` : ''));
process.exit(failures ? 1 : 0);
