// End to end: the segment player's drawing paths on a hopper dataset (planar skeleton from
// infos/qpos). Headless Chromium gives WebGL2 by default and neither WebGPU nor WebGL with
// --disable-3d-apis, where the 2D canvas must take over. With --enable-unsafe-webgpu it offers a
// software WebGPU adapter that cannot present here (its instance is lost after the first frame):
// the player must notice, fall back to WebGL2 on a fresh canvas (or to 2D when the lost GPU
// process took WebGL2 with it) and say why — or, on a Chromium whose adapter works, use WebGPU. Each path must name itself on the player, draw the skeleton
// (its limb colour on screen), move when stepped, and keep both players on the same step.
// Screenshots: end2end/artifacts/60-player-{webgl2,webgpu-flag,canvas2d}.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, uploadDataset, painted, textIs, countColours } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let admin;
let projectId;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const ds = await uploadDataset(server.url, 'hopper', 'hopper-synthetic-v2.hdf5', `
import h5py, numpy as np
n = 400
t = np.arange(n, dtype=np.float32)
qpos = np.zeros((n, 6), dtype=np.float32)
qpos[:, 0] = 0.02 * t
qpos[:, 1] = 1.25 + 0.05 * np.sin(t / 5)
qpos[:, 3] = 0.6 * np.sin(t / 7)
qpos[:, 4] = -0.5 * np.abs(np.sin(t / 7))
qpos[:, 5] = 0.3 * np.cos(t / 7)
tmo = np.zeros(n, dtype=bool); tmo[[99, 199, 299, 399]] = True
with h5py.File(FILE, "w") as f:
    f["observations"] = np.concatenate([qpos[:, 1:], np.zeros((n, 6), np.float32)], axis=1)
    f["actions"] = np.zeros((n, 3), dtype=np.float32)
    f["rewards"] = np.full(n, 1.0, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = tmo
    f["infos/qpos"] = qpos
`);
  // The env is guessed from the file name and has a built-in body, so the skeleton is the default.
  assert.deepEqual(ds.render, { kind: 'skeleton', body: 'hopper' });
  const p = await admin('POST', '/api/v1/projects', {
    name: 'hopping', dataset_id: ds.id, feedback_type: 'comparative', segment_length: 40, num_queries: 4,
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'watcher', password: 'watcher-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
});

after(() => server?.stop());

const LIMB_BLUE = [0x00, 0x72, 0xb2];
const TRUNK = [0x1e, 0x29, 0x3b];

for (const [name, extraArgs, allowed] of [
  ['webgl2', [], ['webgl2']],
  // Losing the GPU process can take WebGL2 down with it: then the 2D canvas must take over.
  ['webgpu-flag', ['--enable-unsafe-webgpu'], ['webgpu', 'webgl2', 'canvas2d']],
  ['canvas2d', ['--disable-3d-apis', '--disable-webgl'], ['canvas2d']],
]) {
  test(`the player draws the hopper (${name})`, async () => {
    const context = await launchBrowser({}, extraArgs);
    try {
      const page = await context.newPage();
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') console.log(`[${name}] ${m.text()}`); });
      await logIn(page, server.url, 'watcher', 'watcher-password');
      await page.goto(`${server.url}/projects/${projectId}/annotate`);
      for (const side of ['left', 'right']) {
        await page.waitForSelector(`.player[data-side="${side}"][data-backend]:not([data-backend="starting"])`, { timeout: 20_000 });
      }
      const backend = await page.getAttribute('.player[data-side="left"]', 'data-backend');
      assert.ok(allowed.includes(backend), `${name}: got ${backend}`);
      const right = await page.getAttribute('.player[data-side="right"]', 'data-backend');
      if (name === 'webgpu-flag') assert.ok(allowed.includes(right), `right: ${right}`);
      else assert.equal(right, backend);
      const why = await page.getAttribute('#backend-left', 'title');
      if (name === 'webgpu-flag' && backend !== 'webgpu') assert.match(why, /WebGPU: /);
      if (name === 'canvas2d') assert.match(why, /WebGL2: /);
      console.log(`${name}: ${backend} — ${why}`);
      const label = { webgl2: 'WebGL2', webgpu: 'WebGPU', canvas2d: '2D canvas' }[backend];
      assert.equal((await page.textContent('#backend-left')).trim(), label);
      assert.equal(await page.locator('#gpu-left').isVisible(), backend !== 'canvas2d');

      // Pause, go to the start, then step: both players follow the one playback.
      if ((await page.getAttribute('#play', 'aria-pressed')) === 'true') await page.click('#play');
      assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'false');
      await page.$eval('#scrub', (el) => {
        el.value = '0';
        el.dispatchEvent(new Event('input', { bubbles: true }));
      });
      await textIs(page, '#frame-label', '1 / 40');
      await painted(page);
      const shot = () => page.locator('.player[data-side="left"] .player-stage').screenshot();
      const before = await shot();
      for (let i = 0; i < 10; i++) await page.click('#step-forward');
      await textIs(page, '#frame-label', '11 / 40');
      await painted(page);
      const after = await shot();
      assert.notDeepEqual(before, after, 'stepping must change the picture');

      await page.screenshot({ path: path.join(artifacts, `60-player-${name}.png`) });
      const [blue, trunk] = await countColours(page, after, [LIMB_BLUE, TRUNK]);
      assert.ok(blue > 150, `the leg is drawn in its colour (${blue} px)`);
      assert.ok(trunk > 100, `the torso is drawn (${trunk} px)`);
      assert.match(await page.textContent('.player[data-side="left"] .player-meta'), /steps \d+–\d+/);
      assert.deepEqual(errors, []);
    } finally {
      await context.close();
    }
  });
}
