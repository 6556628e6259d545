// sdlc's HTML reports in a real browser: every shipped example, one structure
// of each real format in ../shared/realdata and (with --tube-driver) the
// 2000 x 400 benchmark tube are compiled with `sdlc -o X.html`, opened in
// headless Chromium (Debian's chromium, driven by playwright-core), and must
//   - load with no console error, no page error and no request leaving the page,
//   - draw the mesh: in a screenshot, pixels differ from the background inside
//     the mesh's projected box, each object in its own colour and no other,
//   - show, when a marker is clicked, exactly the diagnostic text the command
//     line printed.
// Exit status 0 pass, 1 fail, 77 skipped (no Chromium or playwright-core, and
// not CI=true: in CI both are required).
//
//   node report_test.mjs --sdlc build/sdlc --source . --shared ../shared --out DIR
//        [--tube-driver build/bench/tube_driver] [--readme-shot docs/report.png] [--bench]
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { decodePng } from './png.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = parseArgs(process.argv.slice(2));
const inCI = process.env.CI === 'true';
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const failures = [];

function parseArgs(argv) {
  const a = { shared: null, out: path.join(os.tmpdir(), 'sdlc-browser'), bench: false };
  for (let i = 0; i < argv.length; i++) {
    const key = argv[i].replace(/^--/, '').replace(/-([a-z])/g, (_, c) => c.toUpperCase());
    if (key === 'bench') a.bench = true;
    else a[key] = argv[++i];
  }
  return a;
}

function skip(why) {
  if (inCI) {
    console.error(`FAIL: ${why} (required under CI=true; scripts/install-deps.sh --browser and npm ci in tests/browser)`);
    process.exit(1);
  }
  console.log(`SKIP: ${why}`);
  process.exit(77);
}

function check(ok, what) {
  if (!ok) failures.push(what);
  console.log(`  ${ok ? 'ok  ' : 'FAIL'} ${what}`);
  return ok;
}

// ---------------------------------------------------------------- the cases

function cases() {
  const list = [];
  const examples = path.join(args.source, 'examples');
  for (const f of fs.readdirSync(examples).filter((f) => f.endsWith('.sdl')).sort())
    list.push({ name: path.basename(f, '.sdl'), input: [path.join(examples, f)] });
  list.push({ name: 'two_objects', input: [path.join(here, 'two_objects.sdl')], objects: 2 });
  const real = args.shared && path.join(args.shared, 'realdata');
  const rt = real && path.join(real, 'RS.1.2.246.352.71.4.2088656855.2404649.20110920153449.dcm');
  if (real && fs.existsSync(rt)) {
    list.push({ name: 'rtstruct-bladder', input: [rt, '--roi', 'Bladder'] });
    list.push({ name: 'reconstruct-bezier_bunny', input: [path.join(real, 'bezier_bunny', 'bezier_bunny.ser'), '--infer=auto'] });
    list.push({ name: 'pyreconstruct-d03', input: [path.join(real, 'class_series.jser'), '--roi', 'd03', '--infer=auto'] });
  } else if (inCI) {
    failures.push('../shared/realdata is absent (required under CI=true)');
  } else {
    console.log('SKIP: realdata cases (../shared/realdata is absent)');
  }
  if (args.tubeDriver) {
    const sdl = path.join(args.out, 'tube2000.sdl');
    execFileSync(args.tubeDriver, ['--write', sdl]);
    list.push({ name: 'tube2000', input: [sdl], large: true });
  }
  return list;
}

// Compiles a case to HTML; the exit status may be 1 (an example of mistakes),
// the report must exist all the same.
function compile(c) {
  const html = path.join(args.out, c.name + '.html');
  fs.rmSync(html, { force: true });
  const r = spawnSync(args.sdlc, [...c.input, '-o', html], { encoding: 'utf8', maxBuffer: 1 << 28 });
  check(r.status === 0 || r.status === 1, `${c.name}: sdlc exits 0 or 1 (got ${r.status})`);
  check(fs.existsSync(html), `${c.name}: sdlc wrote ${path.basename(html)}`);
  return { html, stderr: r.stderr || '', status: r.status };
}

// ---------------------------------------------------------------- pixels

function hexRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

function hueSat([r, g, b]) {
  const max = Math.max(r, g, b), min = Math.min(r, g, b), d = max - min;
  if (d === 0) return [0, 0];
  let h = max === r ? ((g - b) / d) % 6 : max === g ? (b - r) / d + 2 : (r - g) / d + 4;
  h = (h * 60 + 360) % 360;
  return [h, d / max];
}

const hueDistance = (a, b) => Math.min(Math.abs(a - b), 360 - Math.abs(a - b));

// Counts, inside box (device pixels), the pixels unlike the background and
// how many of the coloured ones match each object's hue.
function analyse(png, box, background, objects) {
  const bg = hexRgb(background);
  const hues = objects.map((o) => hueSat(hexRgb(o.color))[0]);
  const perObject = objects.map(() => 0);
  let drawn = 0, coloured = 0, stray = 0;
  const x0 = Math.max(0, Math.floor(box.x0)), x1 = Math.min(png.width, Math.ceil(box.x1));
  const y0 = Math.max(0, Math.floor(box.y0)), y1 = Math.min(png.height, Math.ceil(box.y1));
  for (let y = y0; y < y1; y++)
    for (let x = x0; x < x1; x++) {
      const i = (y * png.width + x) * 4;
      const px = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (Math.abs(px[0] - bg[0]) + Math.abs(px[1] - bg[1]) + Math.abs(px[2] - bg[2]) <= 12) continue;
      drawn++;
      const [h, s] = hueSat(px);
      if (s < 0.25 || Math.max(...px) < 40) continue;  // edges, grey objects, near-black
      coloured++;
      let best = -1;
      hues.forEach((oh, k) => { if (hueDistance(h, oh) <= 12 && (best < 0 || hueDistance(h, oh) < hueDistance(h, hues[best]))) best = k; });
      if (best >= 0) perObject[best]++;
      else stray++;
    }
  return { area: Math.max(0, x1 - x0) * Math.max(0, y1 - y0), drawn, coloured, stray, perObject };
}

// ---------------------------------------------------------------- the browser

async function openReport(browser, html, viewport) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  // Self-contained: nothing but the file itself may be fetched.
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url === pathToFileURL(html).href) return route.continue();
    problems.push('request leaving the page: ' + url.slice(0, 120));
    return route.abort();
  });
  const t = Date.now();
  await page.goto(pathToFileURL(html).href, { waitUntil: 'commit' });
  await page.waitForFunction(() => window.sdlcReport && (window.sdlcReport.ready || window.sdlcReport.errors.length),
                             null, { timeout: 120000, polling: 50 });
  const readyMs = Date.now() - t;
  return { context, page, problems, readyMs };
}

async function setLayers(page, wanted) {
  for (const [name, on] of Object.entries(wanted)) {
    const box = page.locator('#show-' + name);
    if ((await box.isChecked()) !== on) await box.click();
  }
}

async function screenshot(page, file) {
  const buf = await page.screenshot({ path: file });
  return decodePng(buf);
}

async function checkDrawn(c, page, dir) {
  const api = await page.evaluate(() => ({ objects: window.sdlcReport.objects, background: window.sdlcReport.background,
                                           box: window.sdlcReport.meshScreenBox() }));
  if (!api.box) {
    check(api.objects.length === 0, `${c.name}: no mesh, and no object in the table`);
    return;
  }
  if (c.objects) check(api.objects.length === c.objects, `${c.name}: ${c.objects} objects in the table`);
  await setLayers(page, { mesh: true, contours: false, markers: false, choices: false, links: false });
  const png = await screenshot(page, path.join(dir, c.name + '.mesh.png'));
  const a = analyse(png, api.box, api.background, api.objects);
  check(a.drawn >= Math.max(200, 0.05 * a.area),
        `${c.name}: mesh drawn (${a.drawn} of ${a.area} pixels in its box differ from the background)`);
  check(a.stray <= 0.02 * a.coloured, `${c.name}: no colour but the objects' (${a.stray} of ${a.coloured} stray)`);
  api.objects.forEach((o, k) =>
    check(a.perObject[k] >= 20, `${c.name}: object ${o.name} drawn in its colour ${o.color} (${a.perObject[k]} pixels)`));
}

// Clicks the located diagnostic markers (up to three) at their screen
// positions; the panel must show what sdlc printed for the one picked.
async function checkMarkers(c, page, stderr) {
  await setLayers(page, { markers: true, choices: true });
  const markers = await page.evaluate(() => window.sdlcReport.markers);
  const located = markers.map((m, i) => ({ ...m, i })).filter((m) => m.located);
  if (c.wantMarkers) check(located.length > 0, `${c.name}: has located diagnostic markers`);
  const diagnostics = located.filter((m) => m.severity !== 'choice').slice(0, 3);
  const choices = located.filter((m) => m.severity === 'choice').slice(0, 1);
  for (const m of [...diagnostics, ...choices]) {
    const at = await page.evaluate((i) => window.sdlcReport.markerScreen(i), m.i);
    await page.mouse.click(at.x, at.y);
    const shown = await page.evaluate(() => ({ selected: window.sdlcReport.selected,
                                               text: document.getElementById('message').textContent }));
    const picked = markers[shown.selected];
    check(shown.selected >= 0 && shown.text === picked.text,
          `${c.name}: clicking marker ${m.i} (${m.severity}) shows its text`);
    const pickedAt = await page.evaluate((i) => window.sdlcReport.markerScreen(i), shown.selected);
    check(Math.hypot(pickedAt.x - at.x, pickedAt.y - at.y) < 25, `${c.name}: the one shown is the marker under the click`);
    if (picked && picked.severity !== 'choice')
      check(stderr.includes(shown.text), `${c.name}: its text is what the command line printed: ${shown.text.split('\n')[0]}`);
  }
}

async function runCase(browser, c) {
  console.log(`== ${c.name}: sdlc ${c.input.map((s) => path.relative(process.cwd(), s) || s).join(' ')} -o ${c.name}.html`);
  const { html, stderr, status } = compile(c);
  if (!fs.existsSync(html)) return;
  c.wantMarkers = status === 1;
  if (c.large) {
    const ply = html.replace(/\.html$/, '.ply');
    execFileSync(args.sdlc, [...c.input, '-o', ply]);
    const ratio = fs.statSync(html).size / fs.statSync(ply).size;
    check(ratio <= 1.5, `${c.name}: report is ${ratio.toFixed(2)} x the binary PLY (at most 1.5)`);
    fs.rmSync(ply);
  }
  const { context, page, problems, readyMs } = await openReport(browser, html, { width: 1280, height: 800 });
  try {
    const errors = await page.evaluate(() => window.sdlcReport.errors);
    check(errors.length === 0 && problems.length === 0, `${c.name}: no errors or requests (${[...errors, ...problems].join('; ') || 'none'})`);
    console.log(`  opened and drawn in ${readyMs} ms`);
    await checkDrawn(c, page, args.out);
    await checkMarkers(c, page, stderr);
    check(problems.length === 0, `${c.name}: still no errors after interacting (${problems.join('; ') || 'none'})`);
    if (args.readmeShot && c.name === 'figure1') await readmeShot(browser, html);
  } finally {
    await context.close();
  }
}

// The README's picture: the report at a small size, its first marker clicked.
async function readmeShot(browser, html) {
  const { context, page } = await openReport(browser, html, { width: 1000, height: 520 });
  const first = await page.evaluate(() => window.sdlcReport.markers.findIndex((m) => m.located));
  if (first >= 0) {
    const at = await page.evaluate((i) => window.sdlcReport.markerScreen(i), first);
    await page.mouse.click(at.x, at.y);
  }
  await page.screenshot({ path: args.readmeShot });
  await context.close();
  console.log(`  wrote ${args.readmeShot}`);
}

// CPU seconds (user + system) used so far by the browser and every process
// under it (renderer, GPU process with SwiftShader): on a shared machine
// this says more than the wall clock.
function browserCpu(rootPid) {
  const tick = 100;  // USER_HZ on Linux
  const procs = new Map();
  for (const d of fs.readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const stat = fs.readFileSync(`/proc/${d}/stat`, 'utf8');
      const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      procs.set(+d, { ppid: +f[1], cpu: (+f[11] + +f[12]) / tick });
    } catch { /* gone */ }
  }
  let sum = 0;
  for (const [pid, p] of procs) {
    for (let q = p.ppid, hops = 0; q > 1 && hops < 10; q = procs.get(q)?.ppid ?? 0, hops++)
      if (q === rootPid) { sum += p.cpu; break; }
  }
  return sum;
}

// --bench: five cold opens of the tube's report (each in a fresh context,
// the page's file read from disk), for the README: wall ms to the first
// frame drawn and the browser's CPU seconds for it.
async function bench(browser, rootPid) {
  const html = path.join(args.out, 'tube2000.html');
  const runs = [];
  for (let k = 0; k < 5; k++) {
    const cpu0 = browserCpu(rootPid);
    const { context, readyMs } = await openReport(browser, html, { width: 1280, height: 800 });
    runs.push(`${readyMs} ms (${(browserCpu(rootPid) - cpu0).toFixed(2)} s CPU)`);
    await context.close();
  }
  console.log(`tube2000.html (${(fs.statSync(html).size / 1e6).toFixed(1)} MB), open to first frame drawn: ${runs.join(', ')}`);
  console.log(`load average: ${os.loadavg().map((x) => x.toFixed(1)).join(' ')}`);
}

// ---------------------------------------------------------------- main

let chromium;
try {
  ({ chromium } = await import(path.join(here, 'node_modules', 'playwright-core', 'index.mjs')));
} catch {
  skip('playwright-core is not installed (run: npm ci --prefix tests/browser)');
}
if (!fs.existsSync(CHROMIUM)) skip(`no Chromium at ${CHROMIUM} (apt-get install chromium, or scripts/install-deps.sh --browser)`);
fs.mkdirSync(args.out, { recursive: true });
// Headless, software WebGL (SwiftShader), nothing that talks to the network;
// playwright gives the browser a fresh profile of its own.
const browser = await chromium.launch({
  executablePath: CHROMIUM,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic',
         '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  for (const c of cases()) {
    try {
      await runCase(browser, c);
    } catch (e) {
      check(false, `${c.name}: ${String(e.message || e).split('\n')[0]}`);
    }
  }
  if (args.bench) await bench(browser, process.pid);  // the browser is a child of this process
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed:\n  ` + failures.join('\n  '));
  process.exit(1);
}
console.log('all browser checks passed');
