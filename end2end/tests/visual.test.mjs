// End to end: a visual project on a dataset with 16×12 image frames. An annotator picks a frame,
// draws a box by mouse drag, moves it, resizes it by a corner, draws a second box with a touch
// drag and deletes it, changes the class, undoes and redoes, and submits; the API must hold
// the boxes in pixels of the original frame. Screenshot: end2end/artifacts/50-visual.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, uploadDataset, painted } from './server.mjs';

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
n = 60
obs = np.zeros((n, 12, 16, 3), dtype=np.uint8)
obs[:, :, :, 2] = 90
for t in range(n):
    obs[t, 4:8, (t % 12):(t % 12) + 4, 0] = 250
tmo = np.zeros(n, dtype=bool); tmo[[19, 39, 59]] = True
with h5py.File(FILE, "w") as f:
    f["observations"] = obs
    f["actions"] = np.zeros((n, 2), dtype=np.float32)
    f["rewards"] = np.arange(n, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = tmo
`);
  const p = await admin('POST', '/api/v1/projects', {
    name: 'boxes', dataset_id: ds.id, feedback_type: 'visual', segment_length: 10, num_queries: 3,
    feedback_config: { box_classes: ['agent', 'goal'] },
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'boxer', password: 'boxer-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser({ hasTouch: true });
});

after(async () => {
  await context?.close();
  server?.stop();
});

/// Screen point of image pixel (x, y) of the 16×12 frame as the canvas draws it.
async function screen(page, x, y) {
  const c = await page.locator('#canvas-single').boundingBox();
  const scale = Math.min(c.width / 16, c.height / 12);
  const ox = c.x + (c.width - 16 * scale) / 2;
  const oy = c.y + (c.height - 12 * scale) / 2;
  return [ox + x * scale, oy + y * scale];
}

async function mouseDrag(page, from, to) {
  const [x0, y0] = await screen(page, ...from);
  const [x1, y1] = await screen(page, ...to);
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move(x1, y1, { steps: 8 });
  await page.mouse.up();
}

async function touchDrag(page, from, to) {
  const [x0, y0] = await screen(page, ...from);
  const [x1, y1] = await screen(page, ...to);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: x0, y: y0 }] });
  for (let i = 1; i <= 8; i++) {
    await cdp.send('Input.dispatchTouchEvent', {
      type: 'touchMove', touchPoints: [{ x: x0 + ((x1 - x0) * i) / 8, y: y0 + ((y1 - y0) * i) / 8 }],
    });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

const near = (a, b, what) => assert.ok(Math.abs(a - b) <= 0.35, `${what}: ${a} vs ${b}`);

test('an annotator draws, moves, resizes, deletes and submits boxes', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'boxer', 'boxer-password');
  await page.goto(`${server.url}/projects/${projectId}/annotate`);
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  const q = Number(await page.getAttribute('[data-query-id]', 'data-query-id'));

  // Frame 2 (stepping pauses).
  for (let i = 0; i < 12; i++) await page.keyboard.press(',');
  await page.keyboard.press('.');
  await page.keyboard.press('.');
  // Draw (2,3)-(6,7), move it by (+1,+1), grow its bottom-right corner by (+3,+2).
  await mouseDrag(page, [2, 3], [6, 7]);
  await page.waitForSelector('.vbox.selected');
  await mouseDrag(page, [4, 5], [5, 6]);
  await mouseDrag(page, [7, 8], [10, 10]);
  // A second box by touch, then deleted with the Delete key.
  await touchDrag(page, [12, 1], [15, 4]);
  await page.waitForFunction(() => document.querySelectorAll('.vbox').length === 2);
  await page.keyboard.press('Delete');
  await page.waitForFunction(() => document.querySelectorAll('.vbox').length === 1);
  // Undo brings it back, redo deletes it again.
  await page.keyboard.press('Control+z');
  await page.waitForFunction(() => document.querySelectorAll('.vbox').length === 2);
  await page.keyboard.press('Control+Shift+z');
  await page.waitForFunction(() => document.querySelectorAll('.vbox').length === 1);
  // Select the remaining box and make it a goal.
  await mouseDrag(page, [5, 6], [5, 6]);
  await page.selectOption('#box-class', 'goal');
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '50-visual.png'), fullPage: true });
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
  const boxes = r.body[0].label;
  assert.equal(boxes.length, 1, JSON.stringify(boxes));
  assert.equal(boxes[0].t, 2);
  assert.equal(boxes[0].class, 'goal');
  const [x0, y0, x1, y1] = boxes[0].box;
  near(x0, 3, 'xmin'); near(y0, 4, 'ymin'); near(x1, 10, 'xmax'); near(y1, 10, 'ymax');
  assert.deepEqual(errors, []);
});
