// End to end: proposal boxes supplied with a visual dataset (as a detector would) are shown
// pre-selected on their frames; the annotator deselects the irrelevant one on every frame by
// click and by key (X), undoes and redoes a deselection, moves a kept proposal, and submits.
// The API must hold exactly the kept proposals, in frame pixels, with their classes.
// Screenshot: end2end/artifacts/55-proposals.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, uploadDataset } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;
let admin;
let projectId;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const ds = await uploadDataset(server.url, 'frames', 'frames.hdf5', `
import h5py, numpy as np
n = 30
obs = np.zeros((n, 12, 16, 3), dtype=np.uint8)
obs[:, :, :, 2] = 90
obs[:, 4:8, 4:8, 0] = 250
tmo = np.zeros(n, dtype=bool); tmo[[14, 29]] = True
with h5py.File(FILE, "w") as f:
    f["observations"] = obs
    f["actions"] = np.zeros((n, 2), dtype=np.float32)
    f["rewards"] = np.zeros(n, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = tmo
`);
  // Every frame: the red square (relevant, class goal) and a corner box (irrelevant, no class).
  const proposals = [];
  for (let step = 0; step < 30; step++) {
    proposals.push({ step, boxes: [{ box: [4, 4, 8, 8], class: 'goal', score: 0.9 }, { box: [12, 0, 16, 3], score: 0.4 }] });
  }
  const put = await admin('PUT', `/api/v1/datasets/${ds.id}/proposals`, { proposals });
  assert.equal(put.status, 200, JSON.stringify(put.body));
  const p = await admin('POST', '/api/v1/projects', {
    name: 'proposed', dataset_id: ds.id, feedback_type: 'visual', segment_length: 3, num_queries: 3,
    feedback_config: { box_classes: ['agent', 'goal'] },
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'reviewer', password: 'reviewer-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

async function screen(page, x, y) {
  const c = await page.locator('#canvas-single').boundingBox();
  const scale = Math.min(c.width / 16, c.height / 12);
  return [c.x + (c.width - 16 * scale) / 2 + x * scale, c.y + (c.height - 12 * scale) / 2 + y * scale];
}

async function click(page, x, y) {
  const [sx, sy] = await screen(page, x, y);
  await page.mouse.click(sx, sy);
}

const shown = (page) => page.$$eval('.vbox', (els) => els.map((e) => ({
  proposal: e.classList.contains('proposal'), off: e.classList.contains('off'), text: e.textContent.trim(),
})));

test('an annotator keeps the relevant proposals and deselects the rest', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'reviewer', 'reviewer-password');
  await page.goto(`${server.url}/projects/${projectId}/annotate`);
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  const q = Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
  for (let i = 0; i < 4; i++) await page.keyboard.press(',');
  await page.waitForSelector('#proposal-help');
  assert.equal((await page.textContent('#submit-boxes')).trim().startsWith('Submit 6 boxes'), true);

  // Frame 0: both proposals shown, pre-selected; a click deselects the corner one.
  assert.deepEqual(await shown(page), [
    { proposal: true, off: false, text: 'goal' },
    { proposal: true, off: false, text: 'agent' },
  ]);
  await click(page, 14, 1.5);
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, true]);

  // Frame 1: deselect, undo (kept again), redo (deselected).
  await page.keyboard.press('.');
  await click(page, 14, 1.5);
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, true]);
  await page.keyboard.press('Control+z');
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, false]);
  await page.keyboard.press('Control+Shift+z');
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, true]);

  // Frame 2: the click deselects; X keeps it again and X deselects it; the goal box is moved
  // one pixel right and down by a drag (a drag keeps a proposal, it does not toggle it).
  await page.keyboard.press('.');
  await click(page, 14, 1.5);
  await page.keyboard.press('x');
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, false]);
  await page.keyboard.press('x');
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, true]);
  const [ax, ay] = await screen(page, 6, 6);
  const [bx, by] = await screen(page, 7, 7);
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  await page.mouse.move(bx, by, { steps: 6 });
  await page.mouse.up();
  assert.deepEqual((await shown(page)).map((b) => b.off), [false, true]);
  assert.equal((await page.textContent('#submit-boxes')).trim().startsWith('Submit 3 boxes'), true);
  await page.screenshot({ path: path.join(artifacts, '55-proposals.png'), fullPage: true });

  await page.keyboard.press('Enter');
  await page.waitForFunction(
    (prev) => {
      const el = document.querySelector('[data-query-id]');
      return el && el.dataset.ready === 'true' && Number(el.dataset.queryId) !== prev;
    },
    q,
    { timeout: 20_000 },
  );
  const r = await admin('GET', `/api/v1/projects/${projectId}/labels`);
  assert.equal(r.status, 200);
  assert.equal(r.body.length, 1, JSON.stringify(r.body));
  const boxes = r.body[0].label.slice().sort((a, b) => a.t - b.t);
  assert.deepEqual(boxes.map((b) => [b.t, b.class]), [[0, 'goal'], [1, 'goal'], [2, 'goal']]);
  assert.deepEqual(boxes[0].box, [4, 4, 8, 8]);
  const moved = boxes[2].box;
  for (const [got, want] of moved.map((v, i) => [v, [5, 5, 9, 9][i]])) {
    assert.ok(Math.abs(got - want) <= 0.35, `moved box ${JSON.stringify(moved)}`);
  }
  assert.deepEqual(errors, []);
});
