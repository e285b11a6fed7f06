// The page's test (issue 17): headless Debian chromium driven by puppeteer-core (installed by
// scripts/bootstrap --web into build-web/node) loads build-web/index.html from file:// and checks
// it against the native CLI (build/gyrochain, or $GYROCHAIN_CLI):
//   - every shipped design: each summary data-value equals `gyrochain info --json` (strings
//     exactly, numbers exactly: both are the shortest text of the same double; the test would
//     allow 1e-12 relative and says so if it ever needs it);
//   - changing COUT moves the shown bandwidth to the CLI's value for that COUT, and the step's
//     figures, shown in the task after the plots, to step --json's;
//   - a bad field (COUT "-22n", "22x") shows the CLI's message next to it and the summary keeps
//     its last good values;
//   - the exported design JSON loads in the CLI and gives the same info --json;
//   - the URL fragment reproduces the state after a reload;
//   - the requirements -> design panel: every shown data-value equals `gyrochain design --json`,
//     its "load" button puts design --out's design in the page (the same info --json), an
//     infeasible file and a bad field show the CLI's message;
//   - the tolerance panel: every shown data-value equals `gyrochain tolerance --json` (one
//     thread), the histograms hold every trial, a bad trial count shows the CLI's message;
//   - the stage list: editing a stage's value, adding and removing a stage give the CLI's info
//     for the same stages, a bad value shows the CLI's message and marks the field;
//   - the range panel's predicted calibration from a readings CSV (fitted in the page) and from
//     a calibration JSON equals `range --calibration`'s, a bad calibration shows the CLI's message;
//   - no console error, no page error.
// Prints the timings of info(), the 500-point response(), step() and a whole recompute
// (performance.now() in the page), reports the recompute's median against the 16 ms goal, and saves a
// screenshot in build-web/test-output/.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(root, 'build-web/node/package.json'));
const puppeteer = require('puppeteer-core');
const cli = process.env.GYROCHAIN_CLI || path.join(root, 'build/gyrochain');
const outDir = path.join(root, 'build-web/test-output');
fs.mkdirSync(outDir, { recursive: true });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'gyrochain-page-'));

let failures = 0, checks = 0, inexact = 0, where = '';
const inexactWhere = {};  // where the numbers within 1e-12 (not exact) were, with their count
function check(ok, what) {
  checks++;
  if (!ok) { failures++; console.log('FAIL ' + what); }
}
function info(file, cwd = root) { return JSON.parse(execFileSync(cli, ['info', '--json', file], { cwd, encoding: 'utf8' })); }
function cliError(file, cwd) {
  const r = spawnSync(cli, ['info', file], { cwd, encoding: 'utf8' });
  return { status: r.status, message: r.stderr.trim().replace(/^gyrochain: error: /, '') };
}
function valueAt(obj, dotted) {
  let o = obj;
  for (const k of dotted.split('.')) { if (o === null || o === undefined) return undefined; o = o[k]; }
  return o;
}
// Numbers exactly, or within 1e-12 relative (counted as inexact, and printed with
// SHOW_INEXACT=1); everything else exactly.
function same(a, b) {
  if (typeof a === 'number' && typeof b === 'number') {
    if (a === b) return true;
    const ok = Math.abs(a - b) <= 1e-12 * Math.max(Math.abs(a), Math.abs(b));
    if (ok) { inexact++; inexactWhere[where] = (inexactWhere[where] || 0) + 1; if (process.env.SHOW_INEXACT) console.log("inexact", where, a, b); }
    return ok;
  }
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((x, i) => same(x, b[i]));
  if (a && b && typeof a === 'object' && typeof b === 'object') {
    const ka = Object.keys(a).sort(), kb = Object.keys(b).sort();
    return same(ka, kb) && ka.every(k => same(a[k], b[k]));
  }
  return a === b;
}
// A copy of a shipped design with one change, at TMP/designs/NAME.json (the part is found in
// the source tree's designs/parts, as the CLI does), so the CLI's messages name the same path
// as the page's ("designs/NAME.json").
function variant(name, edit) {
  const d = JSON.parse(fs.readFileSync(path.join(root, 'designs', name + '.json'), 'utf8'));
  edit(d);
  fs.mkdirSync(path.join(tmp, 'designs'), { recursive: true });
  fs.writeFileSync(path.join(tmp, 'designs', name + '.json'), JSON.stringify(d, null, 2));
  return 'designs/' + name + '.json';
}

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--allow-file-access-from-files'],
});
const consoleErrors = [];
async function openPage(url) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 900 });
  page.on('console', m => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', e => consoleErrors.push(String(e)));
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 20000 });
  return { page, readyMs: Date.now() - t0 };
}
const summary = page => page.$$eval('[data-command="info"] [data-key]', els => els.map(e => [e.dataset.key, e.dataset.value]));
const setField = (page, sel, value) => page.$eval(sel, (el, v) => { el.value = v; el.dispatchEvent(new Event('input', { bubbles: true })); }, value);
const pickDesign = (page, name) => page.select('#start', name);

const indexUrl = pathToFileURL(path.join(root, 'build-web/index.html')).href;
const { page, readyMs } = await openPage(indexUrl);
console.log(`page ready ${readyMs} ms after load from file://`);

// 1. Every shipped design: the summary equals info --json.
const designs = fs.readdirSync(path.join(root, 'designs')).filter(f => f.endsWith('.json')).map(f => f.slice(0, -5)).sort();
for (const name of designs) {
  await pickDesign(page, name);
  where = 'summary';
  const want = info('designs/' + name + '.json');
  const got = await summary(page);
  check(got.length >= 15, `${name}: the summary shows ${got.length} keys`);
  for (const [key, value] of got) {
    const w = valueAt(want, key);
    const g = typeof w === 'string' ? value : JSON.parse(value);
    check(w !== undefined && same(g, w), `${name}: ${key} page ${value}, CLI ${JSON.stringify(w)}`);
  }
  if (want.adc) check(got.some(([k]) => k === 'adc.effective_bits'), `${name}: the ADC budget is shown`);
}
console.log(`summary: ${designs.length} designs compared with info --json`);

// 2. COUT moves the bandwidth to the CLI's value for that COUT.
await pickDesign(page, 'adxrs150');
await setField(page, '#cout', '47n');
const bw47 = info(variant('adxrs150', d => { d.external.cout.value = '47n'; }), tmp).bandwidth_hz;
const shownBw = async () => JSON.parse(await page.$eval('[data-command="info"] [data-key="bandwidth_hz"]', e => e.dataset.value));
check(await shownBw() === bw47, `COUT 47n: bandwidth ${await shownBw()} Hz, CLI ${bw47} Hz`);
// The step's figures follow the plots in the next task: once shown, they are step --json's.
{
  const file47 = variant('adxrs150', d => { d.external.cout.value = '47n'; });
  const i47 = info(file47, tmp);
  const rate = Math.min(100, 0.5 * Math.min(Math.abs(i47.range_min_dps), Math.abs(i47.range_max_dps)));
  const want = JSON.parse(execFileSync(cli, ['step', '--json', file47, '--rate', String(rate)], { cwd: tmp, encoding: 'utf8' }));
  await page.waitForFunction(() => window.gyrochain.pending === false, { timeout: 5000 });
  where = 'step';
  const got = await page.$$eval('[data-command="step"] [data-key]', els => els.map(e => [e.dataset.key, e.dataset.value]));
  check(got.length === 8, `COUT 47n: the step shows ${got.length} figures`);
  for (const [key, value] of got) check(same(JSON.parse(value), valueAt(want, key)), `COUT 47n: step ${key} page ${value}, CLI ${JSON.stringify(valueAt(want, key))}`);
}

// 3. A bad field shows the CLI's message; the summary keeps its last good values.
const before = await summary(page);
for (const bad of ['-22n', '22x']) {
  await setField(page, '#cout', bad);
  const want = cliError(variant('adxrs150', d => { d.external.cout.value = bad; }), tmp);
  const shown = await page.$eval('.err[data-for="/external/cout"]', e => e.textContent);
  check(want.status === 2 && shown === want.message, `COUT "${bad}": page says "${shown}", CLI "${want.message}"`);
  check(same(await summary(page), before), `COUT "${bad}": the summary kept its last good values`);
}
await setField(page, '#cout', '47n');
check((await page.$eval('.err[data-for="/external/cout"]', e => e.textContent)) === '', 'a good COUT clears the message');

// 4. The exported design loads in the CLI with the same info --json (but its "file").
for (const name of designs) {
  await pickDesign(page, name);
  await page.click('#export-design');
  const exp = await page.evaluate(() => window.gyrochain.lastExport);
  const file = path.join(tmp, 'export_' + name + '.json');
  fs.writeFileSync(file, exp.content);
  where = 'export';
  const a = info(file), b = info('designs/' + name + '.json');
  delete a.file; delete b.file;
  check(same(a, b), `${name}: the exported design gives the same info --json`);
}

// 5. The URL fragment reproduces the state after a reload.
await pickDesign(page, 'adxrs150_asymmetric');
await setField(page, '#cout', '33n');
const state = await summary(page);
await page.waitForFunction(() => window.gyrochain.pending === false, { timeout: 5000 });  // the fragment is written in the task after the plots
const url = page.url();
const again = await openPage(url);
check(same(await summary(again.page), state), 'the URL fragment reproduces the summary after a reload');
check((await again.page.$eval('#cout', e => e.value)) === '33n', 'the URL fragment reproduces the COUT field');
await again.page.close();

// The data-key/data-value pairs of one command's containers, against that command's CLI JSON.
async function compareKeys(what, command, want, skip = () => false) {
  where = what;
  const got = await page.$$eval(`[data-command="${command}"] [data-key]`, els => els.map(e => [e.dataset.key, e.dataset.value]));
  let n = 0;
  for (const [key, value] of got) {
    if (skip(key)) continue;
    const w = valueAt(want, key);
    const g = typeof w === 'string' ? value : JSON.parse(value);
    check(w !== undefined && same(g, w), `${what}: ${key} page ${value}, CLI ${JSON.stringify(w)}`);
    n++;
  }
  return n;
}
const runCliIn = (args, cwd = root) => {
  const r = spawnSync(cli, args, { cwd, encoding: 'utf8' });
  return r.status === 0 ? JSON.parse(r.stdout) : { status: r.status, error: r.stderr.trim().replace(/^gyrochain: error: /, '') };
};
const settled = (sel) => page.waitForFunction(s => document.querySelector(s).textContent !== 'running…', { timeout: 120000 }, sel);

// 6. Requirements -> design: the shipped example, then its design loaded into the page.
{
  await page.select('#req-start', 'adxrs150_300dps_12bit');
  await pickDesign(page, 'adxrs150');
  await page.click('#req-run');
  // The design runs in a worker: a COUT typed meanwhile is recomputed at once.
  const t0 = Date.now();
  await setField(page, '#cout', '47n');
  const typedMs = Date.now() - t0;
  const whileRunning = (await page.$eval('#req-status', e => e.textContent)) === 'running…';
  check(await shownBw() === bw47, `COUT 47n typed while the design runs: bandwidth ${await shownBw()} Hz, CLI ${bw47} Hz`);
  check(await page.evaluate(() => window.gyrochain.worker === true), 'design runs in a worker');
  await settled('#req-status');
  console.log(`design in a worker: a keystroke during it recomputed in ${typedMs} ms (round trip)` +
    (whileRunning ? ', the design still running' : ', the design had already finished'));
  const file = 'designs/requirements/adxrs150_300dps_12bit.json';
  const want = runCliIn(['design', '--json', file]);
  const n = await compareKeys('design', 'design', want);
  check(n >= 4 * want.requirements.length + 3 * want.bill_of_materials.length, `design: ${n} values shown`);
  const out = path.join(tmp, 'designed.json');
  execFileSync(cli, ['design', file, '--out', out], { cwd: root });
  await page.click('#req-load');
  where = 'the loaded design\'s summary';
  const a = info(out), got = await summary(page);
  for (const [key, value] of got) {
    const w = valueAt(a, key), g = typeof w === 'string' ? value : JSON.parse(value);
    check(w !== undefined && same(g, w), `design loaded: ${key} page ${value}, CLI info of design --out ${JSON.stringify(w)}`);
  }
  // An infeasible requirements file: the CLI's message, under the field it names.
  await page.select('#req-start', 'adxrs150_infeasible');
  await page.click('#req-run');
  await settled('#req-status');
  const inf = runCliIn(['design', '--json', 'designs/requirements/adxrs150_infeasible.json']);
  const shown = await page.$eval('.err[data-rfor="/range_dps"]', e => e.textContent);
  check(inf.status === 2 && shown === inf.error, `infeasible requirements: page says "${shown}", CLI "${inf.error}"`);
  check(await page.$eval('#req-load', e => e.disabled), 'infeasible requirements: nothing to load');
  // A bad field: the CLI's message for the same file at the same path.
  await page.select('#req-start', 'adxrs150_300dps_12bit');
  await setField(page, '[data-req="/range_dps/min"]', '300');
  await page.click('#req-run');
  await settled('#req-status');
  const req = JSON.parse(await page.$eval('#req-json', e => e.value));
  fs.mkdirSync(path.join(tmp, 'designs/requirements'), { recursive: true });
  fs.writeFileSync(path.join(tmp, file), JSON.stringify(req));
  const bad = runCliIn(['design', '--json', file], tmp);
  const shownBad = await page.$eval('.err[data-rfor="/range_dps"]', e => e.textContent);
  check(bad.status === 2 && shownBad === bad.error, `requirements range min 300: page says "${shownBad}", CLI "${bad.error}"`);
  const t = await page.evaluate(() => window.gyrochain.timings.design_ms);
  console.log(`design: ${n} values equal design --json; design() in the page ${t.map(x => (x / 1e3).toFixed(2)).join(', ')} s ` +
    `(the 10^4-trial yield, in a worker; the first includes starting it)`);
}

// 7. Tolerance Monte Carlo of the page's design, with limits on the bandwidth and the null.
{
  await pickDesign(page, 'adxrs150_adc');
  await page.$eval('#tol-trials', e => { e.value = '4000'; });
  await page.$eval('#tol-seed', e => { e.value = '3'; });
  await page.$eval('#tol-bw-lo', e => { e.value = '50'; });
  await page.$eval('#tol-n-lo', e => { e.value = '2.2'; });
  await page.$eval('#tol-n-hi', e => { e.value = '2.8'; });
  await page.click('#tol-run');
  await settled('#tol-status');
  const want = runCliIn(['tolerance', '--json', 'designs/adxrs150_adc.json', '--threads', '1', '--trials', '4000', '--seed', '3',
    '--spec', 'bandwidth_hz=50:', '--spec', 'null_v=2.2:2.8']);
  const n = await compareKeys('tolerance', 'tolerance', want, k => k.startsWith('histograms.'));
  check(n === 3 * 10 + 3, `tolerance: ${n} values shown (3 figures x 10 statistics, 2 limits, the yield)`);
  const hist = await page.$$eval('[data-command="tolerance"] [data-key^="histograms."]', els => els.map(e => JSON.parse(e.dataset.value)));
  check(hist.length === 3 && hist.every(h => h.length === 40 && h.reduce((a, b) => a + b, 0) === 4000), 'tolerance: three 40-bin histograms of 4000 trials');
  check(await page.$eval('#tol-result svg', e => e.querySelectorAll('rect.bar').length > 10), 'tolerance: the histograms are drawn');
  const ms = await page.evaluate(() => window.gyrochain.timings.tolerance_ms.slice(-1)[0]);
  console.log(`tolerance: ${n} values equal tolerance --json; 4000 trials of adxrs150_adc (netlist path) ${(ms / 1e3).toFixed(2)} s in the page`);
  await page.$eval('#tol-trials', e => { e.value = '0'; });
  await page.click('#tol-run');
  await settled('#tol-status');
  const badT = runCliIn(['tolerance', '--json', 'designs/adxrs150_adc.json', '--trials', '0']);
  const shown = await page.$eval('.err[data-for="--trials"]', e => e.textContent);
  check(badT.status === 2 && shown === badT.error, `tolerance --trials 0: page says "${shown}", CLI "${badT.error}"`);
  await page.$eval('#tol-trials', e => { e.value = '10000'; });
}

// 8. Range change -> predicted calibration, from a readings CSV (the page fits it) and from a
// calibration JSON, against range --calibration.
{
  await pickDesign(page, 'adxrs150');
  await setField(page, '#range-fs', '300');
  const readingsName = 'paper_like_readings.csv';
  const csv = fs.readFileSync(path.join(root, 'designs/data', readingsName), 'utf8');
  fs.writeFileSync(path.join(tmp, readingsName), csv);
  fs.mkdirSync(path.join(tmp, 'designs/parts'), { recursive: true });
  fs.copyFileSync(path.join(root, 'designs/adxrs150.json'), path.join(tmp, 'designs/adxrs150.json'));
  const calFile = 'paper_like_readings_calibration.json';
  execFileSync(cli, ['calibrate', readingsName, '--design', 'designs/adxrs150.json', '--out', calFile], { cwd: tmp });
  const want = runCliIn(['range', '--json', 'designs/adxrs150.json', '--full-scale', '300', '--calibration', calFile], tmp);
  await page.evaluate((t, n) => window.gyrochain.setCalibration(t, n), csv, readingsName);
  const n = await compareKeys('range --calibration (readings CSV)', 'range', want);
  check(n >= 17, `range --calibration: ${n} values shown`);
  check((await page.$eval('[data-key="predicted_calibration.source"]', e => e.dataset.value)) === 'calibration',
    'range: the predicted calibration is scaled from the measured one');
  // The calibration file itself, pasted as JSON under its name.
  await page.evaluate((t, n) => window.gyrochain.setCalibration(t, n), fs.readFileSync(path.join(tmp, calFile), 'utf8'), calFile);
  await compareKeys('range --calibration (calibration JSON)', 'range', want);
  // A bad calibration file: the CLI's message under the calibration field.
  fs.writeFileSync(path.join(tmp, 'bad_cal.json'), '{"null_v": 2.5}');
  const bad = runCliIn(['range', '--json', 'designs/adxrs150.json', '--full-scale', '300', '--calibration', 'bad_cal.json'], tmp);
  await page.evaluate(() => window.gyrochain.setCalibration('{"null_v": 2.5}', 'bad_cal.json'));
  const shown = await page.$eval('.err[data-for="--calibration"]', e => e.textContent);
  check(bad.status === 2 && shown === bad.error, `range --calibration bad_cal.json: page says "${shown}", CLI "${bad.error}"`);
  // A readings CSV that does not parse: calibrate's message.
  await page.evaluate(() => window.gyrochain.setCalibration('rate_dps,voltage_v\n0,x\n', 'bad.csv'));
  fs.writeFileSync(path.join(tmp, 'bad.csv'), 'rate_dps,voltage_v\n0,x\n');
  const badCsv = runCliIn(['calibrate', '--json', 'bad.csv', '--design', 'designs/adxrs150.json'], tmp);
  const shownCsv = await page.$eval('.err[data-for="--calibration"]', e => e.textContent);
  check(badCsv.status === 2 && shownCsv === badCsv.error, `readings bad.csv: page says "${shownCsv}", CLI "${badCsv.error}"`);
  await page.evaluate(() => window.gyrochain.setCalibration('', ''));
  check((await page.$eval('[data-key="predicted_calibration.source"]', e => e.dataset.value)) === 'design' &&
        (await page.$eval('.err[data-for="--calibration"]', e => e.textContent)) === '', 'range: no calibration, predicted from the design');
  console.log(`range --calibration: ${n} values equal the CLI's, from the readings CSV fitted in the page and from the calibration JSON`);
}

// 9. The stage list: edit, add, remove, and a bad value, against info --json of the same design.
{
  const summaryIs = async (what, want) => {
    where = what;
    const got = await summary(page);
    check(got.length >= 15, `${what}: the summary shows ${got.length} keys`);
    for (const [key, value] of got) {
      const w = valueAt(want, key), g = typeof w === 'string' ? value : JSON.parse(value);
      check(w !== undefined && same(g, w), `${what}: ${key} page ${value}, CLI ${JSON.stringify(w)}`);
    }
  };
  await pickDesign(page, 'adxrs150_adc');
  const rows = () => page.$$eval('#stage-list tbody tr', trs => trs.length);
  const n0 = await rows();
  check(n0 === JSON.parse(fs.readFileSync(path.join(root, 'designs/adxrs150_adc.json'), 'utf8')).stages.length, `stage list: ${n0} rows`);
  await setField(page, '[data-stage-ptr="/stages/0/value"]', '12k');
  await summaryIs('stage RAA 12k', info(variant('adxrs150_adc', d => { d.stages[0].value = '12k'; }), tmp));
  await page.select('#stage-type', 'capacitor');
  await page.click('#stage-add');
  const added = JSON.parse(await page.$eval('#stages', e => e.value)).slice(-1)[0];
  check(added.type === 'capacitor' && (await rows()) === n0 + 1, `stage list: a capacitor added (${JSON.stringify(added)})`);
  await summaryIs('stage added', info(variant('adxrs150_adc', d => { d.stages[0].value = '12k'; d.stages.push(added); }), tmp));
  await page.click('#stage-list tbody tr:last-child button');
  check((await rows()) === n0, 'stage list: the added stage removed');
  await summaryIs('stage removed', info(variant('adxrs150_adc', d => { d.stages[0].value = '12k'; }), tmp));
  const before = await summary(page);
  await setField(page, '[data-stage-ptr="/stages/1/value"]', '47x');
  const want = cliError(variant('adxrs150_adc', d => { d.stages[0].value = '12k'; d.stages[1].value = '47x'; }), tmp);
  const shown = await page.$eval('.err[data-for="/stages"]', e => e.textContent);
  check(want.status === 2 && shown === want.message, `stage CAA "47x": page says "${shown}", CLI "${want.message}"`);
  check(await page.$eval('[data-stage-ptr="/stages/1/value"]', e => e.classList.contains('bad')), 'stage CAA "47x": the field is marked');
  check(same(await summary(page), before), 'stage CAA "47x": the summary kept its last good values');
  await setField(page, '[data-stage-ptr="/stages/1/value"]', '47n');
  check((await page.$eval('.err[data-for="/stages"]', e => e.textContent)) === '', 'a good stage value clears the message');
  console.log('stage list: edit, add and remove equal info --json of the same stages; a bad value shows the CLI\'s message');
}

// Timings: 40 keystrokes on COUT, and 500-point response() calls, measured in the page.
await pickDesign(page, 'adxrs150');
await page.evaluate(() => { const t = window.gyrochain.timings; t.info_ms = []; t.response_ms = []; t.step_ms = []; t.recompute_ms = []; t.step_metrics_ms = []; t.deferred_ms = []; t.summary_draw_ms = []; t.bode_draw_ms = []; t.step_draw_ms = []; t.url_ms = []; });
for (let i = 0; i < 40; i++) await setField(page, '#cout', ['22n', '27n', '33n', '39n'][i % 4]);
const t = await page.evaluate(() => {
  const M = window.gyrochain.module, s = window.gyrochain.state(), d = JSON.stringify(s.design), r500 = [];
  const b500 = [];
  for (let i = 0; i < 20; i++) { const t0 = performance.now(); JSON.parse(M.response(d, s.origin, 0.1, 100000, 500)); r500.push(performance.now() - t0); }
  for (let i = 0; i < 20; i++) { const t0 = performance.now(); M.bode(d, s.origin, 0.1, 100000, 500); b500.push(performance.now() - t0); }
  return { ...window.gyrochain.timings, response500_ms: r500, bode500_ms: b500 };
});
const median = a => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
console.log(`timings (median of ${t.info_ms.length} keystrokes): info() ${median(t.info_ms).toFixed(2)} ms, ` +
  `bode() 500 points (the Bode's) ${median(t.response_ms).toFixed(2)} ms, stepCurve() ${median(t.step_ms).toFixed(2)} ms, ` +
  `recompute (info, summary, 500-point Bode, step curve, redraw) ${median(t.recompute_ms).toFixed(2)} ms; ` +
  `then in the next task step() ${median(t.step_metrics_ms).toFixed(2)} ms and with the three panels ${median(t.deferred_ms).toFixed(2)} ms (${t.deferred_ms.length} run)`);
console.log(`drawing (median): summary ${median(t.summary_draw_ms).toFixed(2)} ms, Bode ${median(t.bode_draw_ms).toFixed(2)} ms, ` +
  `step curve ${median(t.step_draw_ms).toFixed(2)} ms; the URL fragment (next task) ${median(t.url_ms).toFixed(2)} ms`);
console.log(`0.1 Hz-100 kHz at 500 points (median of 20): response() + JSON.parse ${median(t.response500_ms).toFixed(2)} ms, bode() ${median(t.bode500_ms).toFixed(2)} ms`);
// Issue 17: a recompute after an input change takes <= 16 ms median (docs/performance.md).
// A measurement, not a check: a timing depends on the machine's load, and speed goals are judged
// in benchmarks (the brief), so this line reports against the goal and never fails the run.
console.log(`recompute goal (<= 16 ms median): ${median(t.recompute_ms) <= 16 ? 'met' : 'NOT met'}, ` +
  `${median(t.recompute_ms).toFixed(2)} ms`);
const size = ['index.html', 'page.js', 'page.css', 'gyrochain.js'].reduce((s, f) => s + fs.statSync(path.join(root, 'build-web', f)).size, 0);
console.log(`page size (index.html, page.js, page.css, gyrochain.js): ${(size / 1e6).toFixed(2)} MB`);

await page.screenshot({ path: path.join(outDir, 'page.png'), fullPage: true });
check(consoleErrors.length === 0, 'no console errors: ' + JSON.stringify(consoleErrors));
await browser.close();
fs.rmSync(tmp, { recursive: true, force: true });
console.log(`page_test: ${checks - failures}/${checks} checks passed` +
  (inexact ? ` (${inexact} numbers within 1e-12, not exact: ${Object.entries(inexactWhere).map(([w, n]) => `${n} in ${w}`).join(', ')})` : ', every number exact') +
  `; screenshot ${path.relative(root, path.join(outDir, 'page.png'))}`);
process.exit(failures ? 1 : 0);
