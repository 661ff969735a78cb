// Browser tests of the eyesim web UI in Debian's headless Chromium, driven by playwright-core.
// Run by ctest through tests/browser/run.sh, which passes:
//   EYESIM_EXE     the eyesim binary (the test starts `eyesim serve --port 0 --patients <tmp copy>`)
//   EYESIM_PATIENTS a directory of example patients, copied to a temporary store first
//   SHOTS_DIR      where screenshots and perf.json go (build/browser-shots)
//   CHROMIUM       the browser (default /usr/bin/chromium)
// or EYESIM_URL to test a server that is already running.
// Timings (first page load, input to repaint) are recorded in perf.json, never asserted.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

const SHOTS = process.env.SHOTS_DIR || path.resolve('browser-shots');
const PATIENT = 'r-vi-palsy';
const SEVERITY = `input[type=range][data-param="right.disorders.0.severity"]`;
const perf = { date: new Date().toISOString() };
let server = null, base = process.env.EYESIM_URL || null, browser = null, store = null;

function startServer() {
  store = fs.mkdtempSync(path.join(os.tmpdir(), 'eyesim-browser-'));
  fs.cpSync(process.env.EYESIM_PATIENTS, store, { recursive: true });
  server = spawn(process.env.EYESIM_EXE, ['serve', '--host', '127.0.0.1', '--port', '0', '--patients', store],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`eyesim serve printed no URL in 20 s:\n${log}`)), 20000);
    const onData = chunk => {
      log += chunk;
      const m = log.match(/http:\/\/127\.0\.0\.1:(\d+)/);
      if (m) { clearTimeout(timer); resolve(`http://127.0.0.1:${m[1]}`); }
    };
    server.stdout.on('data', onData);
    server.stderr.on('data', onData);
    server.on('exit', code => { clearTimeout(timer); reject(new Error(`eyesim serve exited (${code}):\n${log}`)); });
  });
}

before(async () => {
  fs.mkdirSync(SHOTS, { recursive: true });
  if (!base) base = await startServer();
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run', '--disable-background-networking'],
  });
});

after(async () => {
  await browser?.close();
  if (server) { server.removeAllListeners('exit'); server.kill('SIGTERM'); }
  if (store) fs.rmSync(store, { recursive: true, force: true });
  fs.writeFileSync(path.join(SHOTS, 'perf.json'), JSON.stringify(perf, null, 2) + '\n');
  console.log('perf', JSON.stringify(perf));
});

/** A fresh page that fails the test on any console error or uncaught exception. */
async function newPage(viewport = { width: 1400, height: 1000 }) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', e => page.errors.push(`pageerror: ${e.message}`));
  page.on('console', m => { if (m.type() === 'error') page.errors.push(`console: ${m.text()}`); });
  return page;
}

const shot = (page, name) => page.screenshot({ path: path.join(SHOTS, `${name}.png`), fullPage: true });

/** Red plotted points of a chart panel: {target: [cx, cy]}. plotted: 'left' | 'right'. */
async function redPoints(page, plotted) {
  return page.$$eval(`svg.hess g.points[data-plotted=${plotted}] g.plotted circle.pt`, els =>
    Object.fromEntries(els.map(e => [e.dataset.target, [+e.getAttribute('cx'), +e.getAttribute('cy')]])));
}

/** Wait until the chart shows a Hess answer newer than `count` and nothing is pending. */
async function chartSettled(page, count = 0) {
  await page.waitForFunction(c => {
    const el = document.querySelector('.chart-host');
    return el && el.dataset.state === 'ready' && +(el.dataset.count || 0) > c;
  }, count, { timeout: 20000 });
  return page.$eval('.chart-host', el => +el.dataset.count);
}

const median = a => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.floor((s.length - 1) / 2)] : null; };
const pct = (a, q) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.min(s.length - 1, Math.ceil(q * s.length) - 1)] : null; };

/**
 * Navigation timing of a page's first load, ms from the navigation's start (the page's time
 * origin: when the browser began to navigate, so nothing the user waits for is left out): the
 * first response byte, DOMContentLoaded, the first contentful paint, the load event, the page's mark (`eyesim-first-page`: the
 * list is in the DOM; `eyesim-first-hess`: the first chart painted), the bytes of the files it
 * loaded (as sent and decoded) and each request's [start, end] (the waterfall). Recorded in
 * perf.json, never asserted.
 */
async function navigationTiming(page, mark) {
  await page.waitForFunction(m => performance.getEntriesByName(m).length > 0, mark);
  return page.evaluate(m => {
    const n = performance.getEntriesByType('navigation')[0];
    const res = performance.getEntriesByType('resource');
    const stat = res.filter(r => !r.name.includes('/api/'));
    const round = v => Math.round(v * 10) / 10;
    const fcp = performance.getEntriesByName('first-contentful-paint')[0];
    return { response_start_ms: round(n.responseStart), dom_content_loaded_ms: round(n.domContentLoadedEventEnd),
      first_contentful_paint_ms: fcp ? round(fcp.startTime) : null,
      load_event_ms: round(n.loadEventEnd), [m]: round(performance.getEntriesByName(m)[0].startTime),
      static_bytes: stat.reduce((s, r) => s + (r.decodedBodySize || 0), 0) + (n.decodedBodySize || 0),
      static_transfer_bytes: stat.reduce((s, r) => s + (r.encodedBodySize || 0), 0) + (n.encodedBodySize || 0),
      static_files: stat.length + 1,
      waterfall: res.map(r => `${r.name.replace(location.origin, '')} ${round(r.startTime)}..${round(r.responseEnd)}`) };
  }, mark);
}

/**
 * The first page load as a user meets it (docs/benchmarks.md, session 7): the browser is already
 * running (warmed on a page that is not eyesim's, so nothing of eyesim's is cached), a fresh
 * context (empty cache, no open connection, as a new private window) navigates to the patient
 * list; the time is from the navigation's start to the moment the first rows of the list were
 * painted (Element Timing: the first cell of each row carries elementtiming="patient-list", and the
 * browser reports when it presented them). n loads, each in its own context; their median and
 * maximum, the navigation timing of the median load, and the wall time seen by this test from
 * page.goto() to the paint (it adds the test's round trips to the browser). Never asserted.
 */
async function firstPageLoads(n) {
  const warm = await browser.newContext();
  await (await warm.newPage()).goto('data:text/html,<p>warm-up</p>');
  await warm.close();
  const runs = [];
  for (let i = 0; i < n; ++i) {
    const page = await newPage();
    const t0 = Date.now();
    await page.goto(`${base}/#/patients`);
    const painted = await page.evaluate(() => new Promise(resolve => {
      new PerformanceObserver((list, obs) => {
        const e = list.getEntries().filter(x => x.identifier === 'patient-list');
        if (e.length) { obs.disconnect(); resolve(Math.min(...e.map(x => x.renderTime || x.loadTime))); }
      }).observe({ type: 'element', buffered: true });
    }));
    const wall = Date.now() - t0;
    assert.ok(await page.$(`tr[data-id="${PATIENT}"]`), 'the list shows the example patient');
    runs.push({ list_painted_ms: Math.round(painted * 10) / 10, test_wall_ms: wall, ...(await navigationTiming(page, 'eyesim-first-page')) });
    assert.deepEqual(page.errors, []);
    await page.context().close();
  }
  const by = k => runs.map(r => r[k]);
  const mid = [...runs].sort((a, b) => a.list_painted_ms - b.list_painted_ms)[Math.floor((runs.length - 1) / 2)];
  return { definition: 'fresh context (empty cache) in a running browser; navigation start to the list painted (Element Timing)',
    n, list_painted_ms: { median: median(by('list_painted_ms')), max: Math.max(...by('list_painted_ms')), runs: by('list_painted_ms') },
    response_start_ms: median(by('response_start_ms')), dom_content_loaded_ms: median(by('dom_content_loaded_ms')),
    first_contentful_paint_ms: median(by('first_contentful_paint_ms')),
    test_wall_ms: median(by('test_wall_ms')), median_run: mid };
}

async function openPatient(page, query = '') {
  await page.goto(`${base}/#/patient/${PATIENT}${query}`);
  await chartSettled(page);
}

test('the patient list loads, is searchable and opens the abducens palsy patient', async () => {
  perf.first_page_load = await firstPageLoads(7);
  const page = await newPage();
  await page.goto(`${base}/`);
  await page.waitForSelector(`tr[data-id="${PATIENT}"]`);
  await shot(page, '01-patient-list');
  const all = await page.$$eval('tr[data-id]', r => r.length);
  await page.fill('#patient-search', 'abducens');
  await page.waitForFunction(n => document.querySelectorAll('tr[data-id]').length < n, all);
  const ids = await page.$$eval('tr[data-id]', rows => rows.map(r => r.dataset.id));
  assert.ok(ids.includes(PATIENT), `search "abducens" lists ${ids}`);
  assert.ok(ids.length < all, 'the search filters');
  await page.click(`tr[data-id="${PATIENT}"] a[href*="${PATIENT}"]`);
  await chartSettled(page);
  assert.equal(await page.$$eval('svg.hess g.points', g => g.length), 2, 'both charts drawn');
  assert.ok((await page.$$eval('svg.hess circle.pt', c => c.length)) >= 30, 'red points on both charts');
  assert.match(await page.textContent('table.squint caption'), /plotted/);
  await shot(page, '02-patient-vi-palsy');
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

test('moving the LR (VI palsy severity) slider moves the red points while it moves; PD; shared link', async () => {
  const page = await newPage();
  await openPatient(page);
  perf.first_patient_page_load = await navigationTiming(page, 'eyesim-first-hess');
  const before = await redPoints(page, 'right');
  const tableDeg = await page.$eval('table.squint[data-plotted=right] td[data-az="15"][data-el="0"] .hd', e => e.textContent);
  // Drag the slider from its value to the right end in small steps: many input events.
  await page.evaluate(() => window.__eyesimPerf.reset());
  // Log the slider's input events and every Hess and render request (time, body, end) in the page,
  // and count the Hess requests in flight at once during the drag.
  await page.evaluate(s => {
    const w = window;
    w.__drag = { inputs: 0, inputTimes: [], inFlight: 0, maxInFlight: 0, requests: 0, log: [] };
    document.querySelector(s).addEventListener('input', ev => { w.__drag.inputs += 1; w.__drag.inputTimes.push(ev.timeStamp); });
    const orig = w.fetch;
    w.fetch = async (url, init) => {
      const u = String(url);
      if (!u.includes('/api/hess') && !u.includes('/api/render')) return orig(url, init);
      const entry = { route: u.includes('/api/hess') ? 'hess' : 'render', t: performance.now(), body: init?.body || '', end: null, outcome: null };
      w.__drag.log.push(entry);
      const hess = entry.route === 'hess';
      if (hess) { w.__drag.requests += 1; w.__drag.inFlight += 1; w.__drag.maxInFlight = Math.max(w.__drag.maxInFlight, w.__drag.inFlight); }
      try { const r = await orig(url, init); entry.outcome = r.status; return r; }
      catch (e) { entry.outcome = e.name; throw e; }
      finally { entry.end = performance.now(); if (hess) w.__drag.inFlight -= 1; }
    };
  }, SEVERITY);
  // Drag the thumb from 0.5 down to the left end and back to the right: ~28 values of the slider
  // (step 0.05), one small mouse step per frame as a hand would; one drag is one undo step.
  const box = await page.locator(SEVERITY).boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * 0.5, y);
  await page.mouse.down();
  let seen = 0;
  const path = [...Array.from({ length: 24 }, (_, k) => 0.5 - 0.48 * (k + 1) / 24), ...Array.from({ length: 48 }, (_, k) => 0.02 + 0.93 * (k + 1) / 48)];
  for (const [k, f] of path.entries()) {
    await page.mouse.move(box.x + box.width * f, y);
    await page.waitForTimeout(16);   // one frame per step
    if (k === 48) seen = await page.$eval('.chart-host', el => +el.dataset.count);
  }
  await page.mouse.up();
  assert.ok(seen > 1, 'the chart repainted during the drag, not only at the end');
  const drag = await page.evaluate(() => window.__drag);
  const inputs = drag.inputs;
  assert.ok(drag.inputs >= 5, `the drag fired ${drag.inputs} input events`);
  assert.equal(drag.maxInFlight, 1, 'at most one Hess request in flight');
  assert.ok(drag.requests <= drag.inputs, `${drag.requests} requests for ${drag.inputs} inputs`);
  const sev = Number(await page.inputValue(SEVERITY));
  assert.ok(sev > 0.8, `severity after the drag ${sev}`);
  const sevAfterDrag = sev;
  assert.equal(Number(await page.inputValue(`input[data-param-num="right.disorders.0.severity"]`)), sev, 'number field follows');
  await page.waitForFunction(() => document.querySelector('.chart-host').dataset.state === 'ready');
  await page.waitForTimeout(300);
  await chartSettled(page, 0);
  // Requests per drag (the page's own log): no two identical Hess requests in a row (one per new
  // value at most); no image is asked for while the slider moves (each render request comes at
  // least 150 ms after the last input before it, once that input's chart is painted); once the
  // drag rests, each of the three views is asked for exactly once, for the final patient.
  await viewsSettled(page);
  const net = await page.evaluate(() => window.__drag);
  const hessLog = net.log.filter(e => e.route === 'hess'), renderLog = net.log.filter(e => e.route === 'render');
  for (let i = 1; i < hessLog.length; ++i) assert.notEqual(hessLog[i].body, hessLog[i - 1].body, `Hess request ${i} repeats the one before`);
  const lastInput = Math.max(...net.inputTimes);
  for (const r of renderLog) {
    const before = net.inputTimes.filter(t => t <= r.t);
    if (before.length) assert.ok(r.t - Math.max(...before) >= 150, `a view was asked for ${Math.round(r.t - Math.max(...before))} ms after an input`);
  }
  const settled = renderLog.filter(r => r.t > lastInput && r.outcome === 200);
  assert.equal(settled.length, 3, `views after the drag: ${settled.map(r => JSON.parse(r.body).view)}`);
  assert.deepEqual(settled.map(r => JSON.parse(r.body).view).sort(), ['anatomy', 'eyes', 'patient-sees']);
  const sevSent = JSON.parse(settled[0].body).patient.eyes.right.disorders[0].severity;
  perf.slider_drag_requests = { inputs: net.inputs, hess_requests: hessLog.length, render_requests: renderLog.length,
    render_aborted: renderLog.filter(r => r.outcome === 'AbortError').length, render_after_drag: settled.length };
  assert.equal(sevSent, sevAfterDrag, 'the views show the final severity');
  const after = await redPoints(page, 'right');
  // Right eye plotted (left eye fixing): with a weaker LR the right eye abducts less in right gaze:
  // its point for the target (15, 0) moves left (towards the centre), and by more than a marker.
  assert.ok(after['15.0,0.0'][0] < before['15.0,0.0'][0] - 3, `the red point at (15,0) moved: ${before['15.0,0.0']} → ${after['15.0,0.0']}`);
  const tableDeg2 = await page.$eval('table.squint[data-plotted=right] td[data-az="15"][data-el="0"] .hd', e => e.textContent);
  assert.notEqual(tableDeg2, tableDeg, 'the squint table follows the slider');
  const samples = await page.evaluate(() => window.__eyesimPerf.samples.hess || []);
  perf.slider_input_to_repaint_ms = { n: samples.length, median: median(samples), p95: pct(samples, 0.95), max: Math.max(...samples) };
  // Where the time goes: waiting for the request in flight, the round trip, the DOM update.
  for (const [kind, key] of [['hess-wait', 'wait_for_request_in_flight_ms'], ['hess-round-trip', 'hess_round_trip_ms'],
    ['hess-draw', 'chart_and_table_dom_update_ms']]) {
    const a = await page.evaluate(k => window.__eyesimPerf.samples[k] || [], kind);
    perf[key] = { n: a.length, median: median(a), p95: pct(a, 0.95) };
  }
  perf.slider_input_events = inputs;
  await shot(page, '03-slider-moved');

  // Undo brings the old severity back, redo the new one.
  const count = () => page.$eval('.chart-host', el => +el.dataset.count);
  let n = await count();
  await page.click('button:has-text("Undo")');
  assert.equal(Number(await page.inputValue(SEVERITY)), 0.5);
  await chartSettled(page, n);
  n = await count();
  await page.click('button:has-text("Redo")');
  assert.equal(Number(await page.inputValue(SEVERITY)), sev);
  await chartSettled(page, n);

  // Degrees → prism dioptres: the same cell reads 100·tan(deg).
  const deg = Number((await page.$eval('table.squint[data-plotted=right] td[data-az="0"][data-el="0"] .hd', e => e.textContent)).replace('HD ', ''));
  const c = await page.$eval('.chart-host', el => +el.dataset.count);
  await page.click('button[data-units=pd]');
  await chartSettled(page, c);
  await page.waitForFunction(() => /PD/.test(document.querySelector('table.squint caption').textContent));
  const pd = Number((await page.$eval('table.squint[data-plotted=right] td[data-az="0"][data-el="0"] .hd', e => e.textContent)).replace('HD ', ''));
  assert.ok(Math.abs(pd - 100 * Math.tan(deg * Math.PI / 180)) < 0.25, `PD ${pd} vs deg ${deg}`);
  assert.match(page.url(), /units=pd/);
  await shot(page, '04-pd');

  // A shared link (the URL, with the unsaved edit in it) opens the same chart in a fresh page.
  const url = page.url();
  assert.match(url, /[?&]p=/, 'the unsaved edit is in the link');
  const mine = await page.$eval('svg.hess', s => [...s.querySelectorAll('g.points circle.pt')].map(c => `${c.getAttribute('cx')},${c.getAttribute('cy')}`).join(' '));
  const other = await newPage();
  await other.goto(url);
  await chartSettled(other);
  const theirs = await other.$eval('svg.hess', s => [...s.querySelectorAll('g.points circle.pt')].map(c => `${c.getAttribute('cx')},${c.getAttribute('cy')}`).join(' '));
  assert.equal(theirs, mine, 'the shared link draws the same chart');
  assert.equal(Number(await other.inputValue(SEVERITY)), sev);
  assert.match(await other.textContent('table.squint caption'), /PD/);
  await shot(other, '05-shared-link');
  assert.deepEqual(page.errors, []);
  assert.deepEqual(other.errors, []);
  await other.context().close();
  await page.context().close();
});

test('clicking a Hess target moves the gaze; the anatomy view changes; arrow keys step 5°', async t => {
  const page = await newPage();
  await openPatient(page);
  const probe = await page.evaluate(async () => (await fetch('/api/render', { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ patient_id: 'r-vi-palsy', view: 'anatomy', gaze: { az: 0, el: 0 }, width: 64, height: 48 }) })).status);
  const anatomy = '.view[data-view=anatomy] .img';
  // The gaze follows the click whatever the server renders.
  await page.click('svg.hess g.points[data-plotted=left] g.target[data-az="15.0"][data-el="0.0"]');
  await page.waitForFunction(() => /gaze=15%2C0|gaze=15,0/.test(location.hash));
  await page.focus('svg.hess');
  await page.keyboard.press('ArrowUp');
  await page.waitForFunction(() => /gaze=15%2C5|gaze=15,5/.test(location.hash));
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction(() => /gaze=10%2C5|gaze=10,5/.test(location.hash));
  assert.equal(probe, 200, 'POST /api/render answers');
  const imageBytes = () => page.$eval(`${anatomy} img`, async img => {
    const b = new Uint8Array(await (await fetch(img.src)).arrayBuffer());
    let h = 0; for (const x of b) h = (h * 31 + x) >>> 0;
    return `${b.length}:${h}`;
  });
  await page.click('svg.hess g.points[data-plotted=left] g.target[data-az="0.0"][data-el="0.0"]');
  await page.waitForFunction(s => document.querySelector(s)?.dataset.state === 'ready', anatomy, { timeout: 30000 });
  await page.waitForTimeout(200);
  await page.waitForFunction(s => document.querySelector(s)?.dataset.state === 'ready', anatomy, { timeout: 30000 });
  const primary = await imageBytes();
  const n0 = await page.$eval(anatomy, e => +e.dataset.count);
  await page.click('svg.hess g.points[data-plotted=left] g.target[data-az="30.0"][data-el="30.0"]');
  await page.waitForFunction(([s, n]) => +document.querySelector(s).dataset.count > n &&
    document.querySelector(s).dataset.state === 'ready', [anatomy, n0], { timeout: 30000 });
  const up = await imageBytes();
  assert.notEqual(up, primary, 'the anatomy image changed with the gaze');
  for (const v of ['eyes', 'patient-sees'])
    assert.equal(await page.$eval(`.view[data-view="${v}"] .img`, e => e.dataset.state !== 'error'), true, `${v} view`);
  await shot(page, '06-views-up-right');
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

test('the report downloads as a PDF', async () => {
  const page = await newPage();
  await openPatient(page);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 30000 }), page.click('button:has-text("Report PDF")')]);
  const file = await download.path();
  const head = fs.readFileSync(file).subarray(0, 5).toString('latin1');
  assert.equal(head, '%PDF-');
  assert.match(download.suggestedFilename(), /r-vi-palsy.*\.pdf$/);
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

test('save and reload keeps the edit; a stale save gets a clear 409 and loses nothing', async () => {
  const a = await newPage(), b = await newPage();
  await openPatient(a);
  await openPatient(b);            // b opens the same version before a saves
  await a.fill(`input[data-param-num="right.disorders.0.severity"]`, '0.7');
  await a.locator(`input[data-param-num="right.disorders.0.severity"]`).press('Tab');
  await chartSettled(a, 1);
  await a.click('button:has-text("Save")');
  await a.waitForFunction(() => /Saved/.test(document.getElementById('status').textContent));
  await a.goto(`${base}/#/patient/${PATIENT}`);
  await a.reload();
  await chartSettled(a);
  assert.equal(Number(await a.inputValue(SEVERITY)), 0.7, 'the saved severity after a reload');
  assert.doesNotMatch(await a.textContent('h1'), /•/, 'not dirty after the reload');
  await shot(a, '07-saved-reloaded');

  await b.fill(`input[data-param-num="right.disorders.0.severity"]`, '0.2');
  await b.locator(`input[data-param-num="right.disorders.0.severity"]`).press('Tab');
  await b.click('button:has-text("Save")');
  await b.waitForSelector('.banner.conflict');
  assert.match(await b.textContent('.banner.conflict'), /changed elsewhere/);
  assert.equal(Number(await b.inputValue(SEVERITY)), 0.2, 'the stale page keeps its edit');
  await shot(b, '08-conflict');
  const stored = await b.evaluate(async id => (await (await fetch(`/api/patients/${id}`)).json()), PATIENT);
  assert.equal(stored.eyes.right.disorders[0].severity, 0.7, 'the stale save wrote nothing');
  assert.deepEqual(a.errors, []);
  // The 409 itself is logged by Chromium as a failed resource load; nothing else may be.
  assert.deepEqual(b.errors.filter(e => !/409/.test(e)), []);
  await a.context().close();
  await b.context().close();
});

test('simulation tab plots a saccade; teaching mode is readable at 1280×800 and 1920×1080', async () => {
  const page = await newPage();
  await openPatient(page);
  await page.click('#tab-simulation');
  await page.click('form.sim-form button[type=submit]');
  await page.waitForSelector('svg.plot path[data-series="R h"]', { timeout: 60000 });
  const d = await page.$eval('svg.plot path[data-series="R h"]', p => p.getAttribute('d'));
  assert.ok(d.split('L').length > 20, 'a trace with many samples');
  await shot(page, '09-simulation');
  assert.deepEqual(page.errors, []);
  await page.context().close();
  for (const [w, h] of [[1280, 800], [1920, 1080]]) {
    const p = await newPage({ width: w, height: h });
    await p.goto(`${base}/#/teach`);
    await p.waitForFunction(() => document.querySelector('.chart-host')?.dataset.state === 'ready', null, { timeout: 20000 });
    const n = await p.$$eval('.gallery button', b => b.length);
    assert.ok(n >= 5, `gallery has ${n} items`);
    const size = await p.$eval('.teach-main .explain', e => parseFloat(getComputedStyle(e).fontSize));
    assert.ok(size >= 16, `explanation font ${size}px`);
    const c0 = await p.$eval('.chart-host', e => +e.dataset.count);
    const pick = `.gallery button[data-key="example:${PATIENT}"]`;
    await p.click(pick);
    await p.waitForFunction(c => { const e = document.querySelector('.chart-host'); return e.dataset.state === 'ready' && +e.dataset.count > c; }, c0);
    // The VI palsy's chart, not the normal one: the right eye's field is smaller (eso in right gaze).
    const pts = await redPoints(p, 'right');
    assert.ok(pts['15.0,0.0'] && Math.abs(pts['15.0,0.0'][0] - pts['0.0,0.0'][0]) > 0, 'chart drawn');
    await p.waitForFunction(() => [...document.querySelectorAll('.view .img')].every(e => e.dataset.state !== 'loading'), null, { timeout: 30000 });
    await shot(p, `10-teach-${w}x${h}`);
    assert.deepEqual(p.errors, []);
    await p.context().close();
  }
});

/** Wait until every image pane of the page has an answer (none loading or empty). */
const viewsSettled = page => page.waitForFunction(() => {
  const panes = [...document.querySelectorAll('.view .img')];
  return panes.length > 0 && panes.every(e => e.dataset.state === 'ready' || e.dataset.state === 'unavailable');
}, null, { timeout: 30000 });

test('the patient page at 1280×800 and 1920×1080: what the patient sees spans the charts\' width', async () => {
  for (const [w, hgt] of [[1280, 800], [1920, 1080]]) {
    const page = await newPage({ width: w, height: hgt });
    await openPatient(page, '?gaze=15,0');
    await viewsSettled(page);
    const [chart, sees, img] = await page.evaluate(() => ['.chart-host svg.hess', '.view[data-view="patient-sees"]',
      '.view[data-view="patient-sees"] img'].map(q => { const r = document.querySelector(q).getBoundingClientRect(); return { w: r.width, h: r.height, top: r.top }; }));
    assert.ok(sees.w >= 0.95 * chart.w, `patient-sees ${sees.w}px wide under a ${chart.w}px chart`);
    assert.ok(sees.top > chart.top, 'under the charts');
    // The PNG is three 4:3 images side by side: the box has their aspect, nothing letterboxed.
    const natural = await page.$eval('.view[data-view="patient-sees"] img', i => i.naturalWidth / i.naturalHeight);
    assert.ok(Math.abs(img.w / img.h - natural) < 0.05, `box ${img.w}×${img.h} for an image of aspect ${natural}`);
    assert.equal(await page.$$eval('.view[data-view="patient-sees"] .parts span', s => s.length), 3);
    await shot(page, `11-patient-${w}x${hgt}`);
    assert.deepEqual(page.errors, []);
    await page.context().close();
  }
});

test('keyboard: Tab reaches the tools, the chart and the editors in that order; arrow keys on the chart', async () => {
  const page = await newPage({ width: 1280, height: 800 });
  await openPatient(page, '?gaze=0,0');
  const order = [];
  for (let k = 0; k < 60; ++k) {
    await page.keyboard.press('Tab');
    const f = await page.evaluate(() => {
      const e = document.activeElement, r = e.getBoundingClientRect();
      return { tag: e.tagName.toLowerCase(), text: (e.textContent || '').trim().slice(0, 20), param: e.dataset?.param || '',
        hess: e.matches('svg.hess'), visible: r.width > 0 && r.height > 0 };
    });
    assert.ok(f.visible, `focus on an invisible ${f.tag} "${f.text}"`);
    order.push(f.hess ? 'chart' : f.param ? `slider ${f.param}` : `${f.tag} ${f.text}`);
    if (f.param === 'right.disorders.0.severity') break;
  }
  const at = label => order.findIndex(o => o.startsWith(label));
  assert.ok(at('button Report PDF') >= 0 && at('chart') > at('button Report PDF') && at('slider right.disorders.0.severity') > at('chart'),
    `tab order: ${order.join(' | ')}`);
  // Back to the chart (Shift+Tab), then the arrow keys step the gaze.
  await page.focus('svg.hess');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction(() => /gaze=10%2C-5|gaze=10,-5/.test(location.hash));

  // Teaching: ↓ in the gallery switches the item; arrow keys on its chart move the gaze marker.
  await page.goto(`${base}/#/teach?item=example:${PATIENT}`);
  await page.waitForFunction(() => document.querySelector('.chart-host')?.dataset.state === 'ready', null, { timeout: 20000 });
  await page.focus(`.gallery button[data-key="example:${PATIENT}"]`);
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction(p => !location.hash.includes(p), PATIENT);
  const marker = () => page.$eval('svg.hess circle.gaze', c => +c.getAttribute('cx'));
  const x0 = await marker();
  await page.focus('svg.hess');
  await page.keyboard.press('ArrowLeft');
  assert.ok(await marker() < x0, 'ArrowLeft moved the gaze marker left');
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

/**
 * In a fresh page, records for every element of class first-view (the list the server rendered into
 * index.html) its computed display when the parser inserted it, i.e. before the first paint
 * (window.__firstView), and the Element Timing entries of the list's cells (window.__listPaints,
 * with whether the painted cell is still in the document).
 */
async function watchFirstView(page) {
  await page.addInitScript(() => {
    window.__firstView = [];
    window.__listPaints = [];
    new MutationObserver(records => {
      for (const r of records) for (const n of r.addedNodes)
        if (n.nodeType === 1 && n.classList.contains('first-view'))
          window.__firstView.push({ display: getComputedStyle(n).display });   // its rows may still be parsing
    }).observe(document, { childList: true, subtree: true });
    new PerformanceObserver(list => {
      for (const e of list.getEntries()) if (e.identifier === 'patient-list')
        window.__listPaints.push({ connected: !!(e.element && e.element.isConnected), id: e.element?.closest('tr')?.dataset.id || null });
    }).observe({ type: 'element', buffered: true });
  });
}

test('the list comes with the page (server-rendered, escaped), the app adopts it; any other first page never shows it', async () => {
  // A patient whose name is markup: it must show as text and run nothing.
  const evilName = '<script>window.__pwned = 1</script><img src=x onerror="window.__pwned = 2"> & co';
  const setup = await newPage();
  await setup.goto(`${base}/#/teach`);
  const created = await setup.evaluate(async name => {
    const p = await (await fetch('/api/patients/normal')).json();
    return (await fetch('/api/patients', { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ id: 'zz-markup-name', patient: { ...p, name } }) })).status;
  }, evilName);
  assert.equal(created, 201);
  await setup.context().close();

  // Without JavaScript: the list is in the document as the server sent it.
  const noJs = await browser.newContext({ viewport: { width: 1400, height: 1000 }, javaScriptEnabled: false });
  const raw = await noJs.newPage();
  await raw.goto(`${base}/`);
  const served = await raw.$eval('.patients-page', e => e.innerHTML);
  const servedRows = await raw.$$eval('tr[data-id]', rows => rows.map(r => r.dataset.id));
  assert.ok(servedRows.includes(PATIENT) && servedRows.includes('zz-markup-name'), `served rows ${servedRows}`);
  assert.equal(await raw.$eval('tr[data-id="zz-markup-name"] td a', a => a.textContent), evilName, 'the name is text');
  assert.equal(await raw.$$eval('main script, main img', e => e.length), 0, 'no element from the name');
  assert.equal(await raw.$eval('tr[data-id] td', td => td.getAttribute('elementtiming')), 'patient-list');
  await shot(raw, '12-first-view-without-js');
  await noJs.close();

  // With it: the rows were painted from the page itself (no list request), visible at once, and the
  // app took them over (search, duplicate work); the name ran nothing.
  const page = await newPage();
  await watchFirstView(page);
  await page.goto(`${base}/#/patients`);
  await page.waitForFunction(() => performance.getEntriesByName('eyesim-first-page').length > 0);
  const seen = await page.evaluate(() => window.__firstView);
  assert.equal(seen.length, 1);
  assert.notEqual(seen[0].display, 'none', 'the first view is shown on the list');
  assert.equal(await page.$$eval('tr[data-id]', r => r.length), servedRows.length);
  assert.equal(await page.$$eval('main > *', e => e.map(x => x.className).join(' | ')), 'patients-page', 'one list, adopted');
  assert.deepEqual(await page.evaluate(() => performance.getEntriesByType('resource').filter(r => r.name.includes('/api/patients')).map(r => r.name)),
    [], 'the list needed no request');
  await page.waitForFunction(() => window.__listPaints.length > 0);
  assert.ok(await page.evaluate(() => window.__listPaints.every(p => p.connected)), 'the painted rows are the ones on the page');
  assert.equal(await page.evaluate(() => window.__pwned), undefined, 'the name ran nothing');
  await page.click('tr[data-id="zz-markup-name"] button[data-action=duplicate]');
  await page.waitForSelector('dialog[open]');
  assert.equal(await page.inputValue('dialog input[name=id]'), 'zz-markup-name-copy');
  await page.click('dialog button:has-text("Cancel")');
  await page.fill('#patient-search', 'abducens');
  await page.waitForFunction(n => document.querySelectorAll('tr[data-id]').length < n, servedRows.length);
  assert.ok((await page.$$eval('tr[data-id]', r => r.map(x => x.dataset.id))).includes(PATIENT), 'search works on the adopted list');
  // The list the app builds itself (after another page) is the same markup as the server's.
  await page.goto(`${base}/#/teach`);
  await page.waitForSelector('.gallery button');
  await page.goto(`${base}/#/patients`);
  await page.waitForFunction(n => document.querySelectorAll('tr[data-id]').length === n, servedRows.length);
  assert.equal(await page.$eval('.patients-page', e => e.innerHTML), served, 'the server renders what the app renders');
  assert.deepEqual(page.errors, []);
  await page.context().close();

  // A shared link, a search and teaching: the server's list is hidden before the first paint and
  // never painted; the page asked for is shown.
  for (const [hash, ready] of [[`#/patient/${PATIENT}?units=pd`, '.chart-host[data-state=ready]'], ['#/teach', '.gallery button'],
    ['#/patients?q=abducens', `tr[data-id="${PATIENT}"]`]]) {
    const p = await newPage();
    await watchFirstView(p);
    await p.goto(`${base}/${hash}`);
    await p.waitForSelector(ready, { timeout: 20000 });
    const fv = await p.evaluate(() => window.__firstView);
    assert.deepEqual(fv.map(x => x.display), ['none'], `${hash}: the first view hidden at once`);
    assert.equal(await p.$$eval('.first-view', e => e.length), 0, `${hash}: and removed`);
    await p.waitForTimeout(100);
    assert.ok(await p.evaluate(() => window.__listPaints.every(x => x.connected)), `${hash}: no row of the server's list painted`);
    if (hash.includes('q=')) assert.ok((await p.$$eval('tr[data-id]', r => r.length)) < servedRows.length, 'the search applies');
    if (hash.includes('patient/')) await shot(p, '13-shared-link-without-the-list');
    assert.deepEqual(p.errors, [], hash);
    await p.context().close();
  }

  const cleanup = await newPage();
  await cleanup.goto(`${base}/#/teach`);
  assert.equal(await cleanup.evaluate(async () => (await fetch('/api/patients/zz-markup-name', { method: 'DELETE' })).status), 200);
  await cleanup.context().close();
});
