// End to end: a dataset of vector observations with rendered frames beside them
// (`infos/frames`): the annotator watches the render, not a line plot of the states, and
// stepping moves the rendered square. Screenshot: end2end/artifacts/96-frames-beside-states.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, uploadDataset, painted, textIs, colourStats } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let projectId;

before(async () => {
  server = await startServer();
  const admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  // A yellow square that moves one pixel right per step on a dark blue render.
  const ds = await uploadDataset(server.url, 'rendered', 'rendered.hdf5', `
import h5py, numpy as np
n = 80
frames = np.zeros((n, 24, 32, 3), dtype=np.uint8)
frames[:, :, :, 2] = 120
for t in range(n):
    x = t % 20
    frames[t, 8:16, x:x + 8] = [250, 220, 30]
with h5py.File(FILE, "w") as f:
    f["observations"] = np.random.default_rng(0).normal(size=(n, 5)).astype(np.float32)
    f["actions"] = np.zeros((n, 2), dtype=np.float32)
    f["rewards"] = np.arange(n, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = np.arange(n) % 40 == 39
    f["infos/frames"] = frames
`);
  assert.deepEqual(ds.obs_shape, [5]);
  assert.deepEqual(ds.frame_shape, [24, 32, 3]);
  const p = await admin('POST', '/api/v1/projects', {
    name: 'watch-the-render', dataset_id: ds.id, segment_length: 20, num_queries: 2,
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
});

after(() => server?.stop());

const SQUARE = [250, 220, 30];
const square = async (page, png) => (await colourStats(page, png, [SQUARE], 50))[0];

test('the player shows the rendered frames of a vector dataset', async () => {
  const context = await launchBrowser();
  try {
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await logIn(page, server.url, 'admin', ADMIN_PASSWORD);
    await page.goto(`${server.url}/projects/${projectId}/annotate`);
    for (const side of ['left', 'right']) {
      await page.waitForSelector(`.player[data-side="${side}"][data-backend]:not([data-backend="starting"])`, { timeout: 20_000 });
    }
    if ((await page.getAttribute('#play', 'aria-pressed')) === 'true') await page.click('#play');
    await page.$eval('#scrub', (el) => {
      el.value = '0';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await textIs(page, '#frame-label', '1 / 20');
    await painted(page);
    const shot = () => page.locator('.player[data-side="left"] .player-stage').screenshot();
    const first = await square(page, await shot());
    for (let i = 0; i < 5; i++) await page.click('#step-forward');
    await textIs(page, '#frame-label', '6 / 20');
    await painted(page);
    const later = await square(page, await shot());
    await page.screenshot({ path: path.join(artifacts, '96-frames-beside-states.png') });
    assert.ok(first.n > 100, `the rendered square is drawn (${first.n} px)`);
    // Five steps move it five frame pixels right (or it wrapped to the left edge).
    assert.ok(later.n > 100 && Math.abs(later.x - first.x) > 3, `it moves: ${first.x} -> ${later.x}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
