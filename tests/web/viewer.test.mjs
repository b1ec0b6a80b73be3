// Browser tests of the web viewer against a real uavrecon-server: Debian's chromium driven
// by playwright-core. Needs UAVRECON_SERVER (the server binary); CTest sets it, and also
// UAVRECON_WEB_DIR and UAVRECON_WEB_ARTIFACTS (screenshots and the server log go there).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';
import { startServer, api, waitForState } from './server_process.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, '..', '..');
const webDir = process.env.UAVRECON_WEB_DIR || join(root, 'web');
const artifacts = process.env.UAVRECON_WEB_ARTIFACTS || join(root, 'build', 'web-test-artifacts');
const binary = process.env.UAVRECON_SERVER || join(root, 'build', 'server', 'uavrecon-server');
const { chromium } = createRequire(join(webDir, 'package.json'))('playwright-core');

const SHORT = { camera: { width_px: 320, height_px: 240 }, planner: { strategy: 'HELIX' }, limits: { max_sim_time_s: 6 } };
const LONGER = { ...SHORT, limits: { max_sim_time_s: 20 } };
// Long enough that it cannot end while a loaded CI machine is still loading the page (three.js
// on swiftshader can take tens of seconds): the test cancels it once it has seen the count rise.
const UNENDING = { ...SHORT, limits: { max_sim_time_s: 900 } };
const BACKGROUND = [0x11, 0x15, 0x1c]; // recon_view.js COLOURS.background

let server;
let browser;
const pageErrors = [];

async function newPage() {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  // CI runs this beside mission tests on two cores, and swiftshader renders WebGL on the CPU:
  // loading three.js can take tens of seconds there. Generous limits, never a speed check.
  page.setDefaultNavigationTimeout(180000);
  page.setDefaultTimeout(60000);
  page.on('pageerror', (error) => pageErrors.push(`${page.url()}: ${error.message}`));
  return page;
}

const shot = (page, name) => page.screenshot({ path: join(artifacts, `${name}.png`), fullPage: true });

before(async () => {
  assert.ok(existsSync(binary), `no server binary at ${binary} (build it, or set UAVRECON_SERVER)`);
  assert.ok(existsSync(join(webDir, 'vendor', 'three', 'three.module.js')),
    `three.js is not vendored into ${webDir}/vendor: run \`make web\``);
  mkdirSync(artifacts, { recursive: true });
  server = await startServer({ binary, webDir, logPath: join(artifacts, 'server.log') });
  // Both missions start at once on the two workers: "live" is watched while it runs; "longer"
  // waits for a free worker and is compared with "short".
  await api(server.base, 'POST', '/api/v1/missions?mission_id=live', UNENDING);
  await api(server.base, 'POST', '/api/v1/missions?mission_id=short', SHORT);
  await api(server.base, 'POST', '/api/v1/missions?mission_id=longer', LONGER);
  browser = await chromium.launch({
    executablePath: process.env.UAVRECON_CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test('a running mission\'s point count rises on its page', async () => {
  await waitForState(server.base, 'live', ['RUNNING'], 120000);
  const page = await newPage();
  await page.goto(`${server.base}/mission.html?id=live`);
  const seen = [];
  const deadline = Date.now() + 180000;
  while (Date.now() < deadline) {
    const { mode, points } = await page.evaluate(() => ({
      mode: document.body.dataset.loaded || '',
      points: Number(document.getElementById('stat-points').dataset.value || NaN),
    }));
    if (mode === 'live' && Number.isFinite(points) && points !== seen[seen.length - 1]) seen.push(points);
    if (seen.length >= 3 || mode === 'final') break;
    await page.waitForTimeout(200);
  }
  await shot(page, 'mission-running');
  const { state } = await api(server.base, 'GET', '/api/v1/missions/live');
  await api(server.base, 'POST', '/api/v1/missions/live:cancel', {});
  assert.ok(seen.length >= 2, `the live point count never changed while running (saw ${JSON.stringify(seen)}; state ${state})`);
  for (let i = 1; i < seen.length; i++) assert.ok(seen[i] > seen[i - 1], `point count fell: ${JSON.stringify(seen)}`);
  // The page follows the mission to its end (here: cancelled) and then shows the stored results.
  await page.waitForFunction(() => document.body.dataset.loaded === 'final', null, { timeout: 180000 });
  await page.close();
});

test('the list shows the submitted missions with their state', async () => {
  await waitForState(server.base, 'short', ['SUCCEEDED'], 180000);
  const page = await newPage();
  await page.goto(`${server.base}/`);
  const row = page.locator('#missions tr[data-id="short"]');
  await row.waitFor({ timeout: 15000 });
  await page.waitForFunction(() => document.querySelector('#missions tr[data-id="short"] .state')?.textContent === 'SUCCEEDED',
    null, { timeout: 15000 });
  assert.match(await row.innerText(), /HELIX/);
  assert.equal(await page.locator('#missions tr[data-id="live"]').count(), 1);
  await page.selectOption('#state-filter', 'RUNNING');
  await page.waitForFunction(() => !document.querySelector('#missions tr[data-id="short"]'), null, { timeout: 10000 });
  await shot(page, 'list');
  await page.close();
});

test('a finished mission\'s page draws its points on the canvas', async () => {
  const page = await newPage();
  await page.goto(`${server.base}/mission.html?id=short`);
  await page.waitForFunction(() => document.body.dataset.loaded === 'final', null, { timeout: 30000 });
  const cloudPoints = Number(await page.locator('#cloud-points').getAttribute('data-value'));
  assert.ok(cloudPoints > 0, 'the page loaded no cloud points');
  // Draw the cloud alone and read the pixels back: the points must be on the canvas.
  const lit = await page.evaluate(async (background) => {
    const view = window.reconView;
    const shown = view.scene.children.map((c) => c.visible);
    view.scene.children.forEach((c) => { c.visible = c === view.cloud; });
    view.renderer.render(view.scene, view.camera);
    const image = new Image();
    image.src = view.renderer.domElement.toDataURL('image/png');
    await image.decode();
    view.scene.children.forEach((c, i) => { c.visible = shown[i]; });
    view.renderer.render(view.scene, view.camera);
    const canvas = document.createElement('canvas');
    canvas.width = image.width;
    canvas.height = image.height;
    const ctx = canvas.getContext('2d');
    ctx.drawImage(image, 0, 0);
    const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
    let count = 0;
    for (let i = 0; i < data.length; i += 4) {
      const d = Math.abs(data[i] - background[0]) + Math.abs(data[i + 1] - background[1]) + Math.abs(data[i + 2] - background[2]);
      if (d > 40) count++;
    }
    return { count, total: data.length / 4 };
  }, BACKGROUND);
  await shot(page, 'mission-finished');
  assert.ok(lit.count > 50, `only ${lit.count} of ${lit.total} pixels differ from the background with the cloud alone`);
  // The plots are drawn too (the map-points plot is not blank).
  const plotInk = await page.evaluate(() => {
    const c = document.getElementById('plot-points');
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 3; i < data.length; i += 4) if (data[i] > 0) n++;
    return n;
  });
  assert.ok(plotInk > 100, 'the map-points plot is blank');
  await page.close();
});

test('a finished mission\'s page switches between the sparse map, the dense points and the mesh', async () => {
  const page = await newPage();
  await page.goto(`${server.base}/mission.html?id=short`);
  await page.waitForFunction(() => document.body.dataset.loaded === 'final', null, { timeout: 30000 });
  const densePoints = Number(await page.locator('#dense-size').getAttribute('data-points'));
  const triangles = Number(await page.locator('#dense-size').getAttribute('data-triangles'));
  assert.ok(densePoints > 0 && triangles > 0, `dense model not loaded: ${densePoints} points, ${triangles} triangles`);
  assert.match(await page.locator('#stat-dense-recall').textContent(), /%$/);
  // Each model drawn through the page's own switch, alone, is on the canvas; the others are hidden.
  const litPixels = async (model) => {
    await page.selectOption('#model', model);
    return page.evaluate(async (background) => {
      const view = window.reconView;
      const models = [view.cloud, view.denseCloud, view.mesh];
      const shown = view.scene.children.map((c) => c.visible);
      const visibleModels = models.filter((m) => m.visible).length;
      view.scene.children.forEach((c) => { if (!models.includes(c) && !c.isLight) c.visible = false; });
      view.renderer.render(view.scene, view.camera);
      const image = new Image();
      image.src = view.renderer.domElement.toDataURL('image/png');
      await image.decode();
      view.scene.children.forEach((c, i) => { c.visible = shown[i]; });
      view.renderer.render(view.scene, view.camera);
      const canvas = document.createElement('canvas');
      canvas.width = image.width;
      canvas.height = image.height;
      const ctx = canvas.getContext('2d');
      ctx.drawImage(image, 0, 0);
      const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
      let count = 0;
      for (let i = 0; i < data.length; i += 4) {
        const d = Math.abs(data[i] - background[0]) + Math.abs(data[i + 1] - background[1]) + Math.abs(data[i + 2] - background[2]);
        if (d > 40) count++;
      }
      return { count, visibleModels };
    }, BACKGROUND);
  };
  for (const model of ['dense', 'mesh', 'sparse']) {
    const { count, visibleModels } = await litPixels(model);
    assert.equal(visibleModels, 1, `${model}: ${visibleModels} models shown at once`);
    assert.ok(count > 50, `${model}: only ${count} pixels differ from the background`);
    if (model === 'mesh') await shot(page, 'mission-mesh');
  }
  const links = await page.locator('#downloads a').allTextContents();
  assert.ok(links.includes('dense_cloud.ply') && links.includes('mesh.ply'), `downloads: ${links.join(', ')}`);
  // An address with &model=mesh opens on the mesh.
  await page.goto(`${server.base}/mission.html?id=short&model=mesh`);
  await page.waitForFunction(() => document.body.dataset.loaded === 'final', null, { timeout: 30000 });
  assert.equal(await page.locator('#model').inputValue(), 'mesh');
  assert.ok(await page.evaluate(() => window.reconView.mesh.visible && !window.reconView.cloud.visible));
  await page.close();
});

test('three.js\'s own PLYLoader reads the dense files the server serves, unchanged', async () => {
  const { pathToFileURL } = await import('node:url');
  const loaderPath = join(webDir, 'node_modules', 'three', 'examples', 'jsm', 'loaders', 'PLYLoader.js');
  const { PLYLoader } = await import(pathToFileURL(loaderPath).href);
  await waitForState(server.base, 'short', ['SUCCEEDED'], 180000);
  const mission = await api(server.base, 'GET', '/api/v1/missions/short');
  const read = async (name) => {
    const r = await fetch(`${server.base}/api/v1/missions/short/artifacts/${name}`);
    assert.equal(r.status, 200, name);
    return new PLYLoader().parse(await r.arrayBuffer());
  };
  const cloud = await read('dense_cloud.ply');
  assert.equal(cloud.attributes.position.count, Number(mission.summary.dense_points));
  assert.equal(cloud.attributes.normal.count, cloud.attributes.position.count);
  const mesh = await read('mesh.ply');
  assert.equal(mesh.index.count / 3, Number(mission.summary.mesh_triangles));
  assert.ok(mesh.attributes.normal.count > 0);
});

test('the compare page shows the server\'s ICP fitness and both missions\' curves', async () => {
  await waitForState(server.base, 'short', ['SUCCEEDED'], 180000);
  await waitForState(server.base, 'longer', ['SUCCEEDED'], 240000);
  const expected = await api(server.base, 'POST',
    '/api/v1/compare?name=missions%2Flonger&reference_name=missions%2Fshort');
  const page = await newPage();
  await page.goto(`${server.base}/compare.html?a=longer&b=short`);
  await page.waitForFunction(() => /^\d\.\d{4}$/.test(document.getElementById('icp-fitness').textContent),
    null, { timeout: 60000 });
  assert.equal(await page.locator('#icp-fitness').innerText(), expected.icp_fitness.toFixed(4));
  assert.match(await page.locator('#title-a').innerText(), /^longer/);
  assert.match(await page.locator('#title-b').innerText(), /^short/);
  // Both plots carry ink: the two missions' map points and recall against sim time.
  for (const id of ['plot-points', 'plot-recall']) {
    const ink = await page.evaluate((plotId) => {
      const c = document.getElementById(plotId);
      const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
      let n = 0;
      for (let i = 3; i < data.length; i += 4) if (data[i] > 0) n++;
      return n;
    }, id);
    assert.ok(ink > 100, `${id} is blank`);
  }
  assert.equal(await page.locator('#error').isVisible(), false);
  await shot(page, 'compare');
  await page.close();
});

test('submitting the form creates a mission', async () => {
  const page = await newPage();
  await page.goto(`${server.base}/`);
  await page.fill('input[name=mission_id]', 'from-form');
  await page.selectOption('select[name=shape]', 'CUBOID');
  await page.selectOption('select[name=texture]', 'BARK');
  await page.selectOption('select[name=strategy]', 'HELIX');
  await page.fill('input[name=max_sim_time_s]', '2');
  await page.click('#submit-form button[type=submit]');
  await page.waitForFunction(() => document.getElementById('submit-result').dataset.created === 'from-form',
    null, { timeout: 15000 });
  const mission = await api(server.base, 'GET', '/api/v1/missions/from-form');
  assert.equal(mission.spec.scene.object.shape, 'CUBOID');
  assert.equal(mission.spec.scene.texture.kind, 'BARK');
  assert.equal(mission.spec.planner.strategy, 'HELIX');
  await page.locator('#missions tr[data-id="from-form"]').waitFor({ timeout: 10000 });
  // A bad spec shows the server's error message on the page.
  await page.fill('input[name=mission_id]', '');
  await page.locator('details summary').click();
  await page.fill('textarea[name=spec_json]', '{"planner": {"voxel_resolution_m": -0.4}}');
  await page.click('#submit-form button[type=submit]');
  await page.locator('#error').waitFor({ state: 'visible', timeout: 10000 });
  assert.match(await page.locator('#error').innerText(), /voxel_resolution_m/);
  await shot(page, 'form');
  await page.close();
  try { await api(server.base, 'POST', '/api/v1/missions/from-form:cancel'); } catch (_) { /* already ended */ }
});

test('with --auth-tokens the viewer asks for a token, then lists, follows and downloads', async () => {
  const tokens = join(artifacts, 'tokens.txt');
  writeFileSync(tokens, 'viewer-read-token-0123 read\nviewer-full-token-0123 full\n');
  const guarded = await startServer({
    binary, webDir, logPath: join(artifacts, 'server-auth.log'), extraArgs: ['--auth-tokens', tokens],
  });
  try {
    await api(guarded.base, 'POST', '/api/v1/missions?mission_id=guarded', SHORT, 'viewer-full-token-0123');
    await waitForState(guarded.base, 'guarded', ['SUCCEEDED'], 300000, 'viewer-read-token-0123');
    const page = await newPage();
    await page.goto(`${guarded.base}/index.html`);
    await page.locator('#sign-in #token').waitFor({ state: 'visible' });
    await page.locator('#token').fill('viewer-read-token-0123');
    await page.locator('#sign-in button[type=submit]').click();
    await page.locator('#missions tbody tr', { hasText: 'guarded' }).waitFor();
    await page.goto(`${guarded.base}/mission.html?id=guarded`);
    await page.waitForFunction(() => document.body.dataset.loaded === 'final', null, { timeout: 60000 });
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.locator('#downloads a', { hasText: 'summary.json' }).click(),
    ]);
    assert.equal(download.suggestedFilename(), 'guarded-summary.json');
    await shot(page, 'mission-with-token');
    await page.locator('#sign-out').click();
    await page.locator('#sign-in #token').waitFor({ state: 'visible' });
    await page.close();
  } finally {
    await guarded.stop();
  }
});

test('no script errors on any page', () => {
  assert.deepEqual(pageErrors, []);
});
