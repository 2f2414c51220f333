// End to end: a keypoint project. An annotator pauses, steps to frames, captures key points by
// key and by button, jumps back through a thumbnail, removes one, undoes and redoes (keys and
// buttons), submits with Enter; the API
// must hold the sorted offsets. Screenshot: end2end/artifacts/30-keypoint.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, painted } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;
let admin;
let projectId;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const p = await admin('POST', '/api/v1/projects', {
    name: 'key-moments', dataset_id: 1, feedback_type: 'keypoint', segment_length: 30, num_queries: 5,
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'marker', password: 'marker-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

const frame = async (page) => Number((await page.textContent('#frame-label')).split('/')[0].trim()) - 1;

test('an annotator captures, jumps to, removes and submits key points', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'marker', 'marker-password');
  await page.goto(`${server.url}/projects/${projectId}/annotate`);
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  const q = Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
  assert.equal(await page.locator('#submit-keys').isDisabled(), true, 'nothing to submit yet');

  // Stepping pauses: back to the start, then to frame 3, and capture it with K.
  for (let i = 0; i < 40; i++) await page.keyboard.press(',');
  assert.equal(await frame(page), 0);
  for (let i = 0; i < 3; i++) await page.keyboard.press('.');
  assert.equal(await frame(page), 3);
  await page.keyboard.press('k');
  await page.keyboard.press('k'); // same frame again: still one point
  // Frame 10 by the button, frame 17 by K.
  for (let i = 0; i < 7; i++) await page.keyboard.press('.');
  await page.click('#capture');
  for (let i = 0; i < 7; i++) await page.keyboard.press('.');
  await page.keyboard.press('K');
  await page.waitForFunction(() => document.querySelectorAll('.key-chip').length === 3);
  assert.deepEqual(await page.locator('.key-marker').evaluateAll((els) => els.map((e) => Number(e.dataset.step))), [3, 10, 17]);
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '30-keypoint.png'), fullPage: true });

  // Jump back to 10 through its thumbnail, and remove it there with Delete; remove 3 with ×.
  await page.click('.key-chip[data-step="10"] .key-jump');
  assert.equal(await frame(page), 10);
  await page.keyboard.press('Delete');
  await page.click('.key-chip[data-step="3"] .key-remove');
  await page.waitForFunction(() => document.querySelectorAll('.key-chip').length === 1);
  // Undo brings 3 back, redo removes it again; the buttons do the same.
  const chips = (n) => page.waitForFunction((k) => document.querySelectorAll('.key-chip').length === k, n);
  await page.keyboard.press('Control+z');
  await chips(2);
  await page.keyboard.press('Control+Shift+z');
  await chips(1);
  await page.click('#undo');
  await chips(2);
  await page.click('#redo');
  await chips(1);
  assert.equal(await page.locator('#redo').isDisabled(), true);
  // And one more at frame 25, then submit with Enter.
  for (let i = 0; i < 15; i++) await page.keyboard.press('.');
  await page.keyboard.press('k');
  await page.keyboard.press('Enter');
  await page.waitForFunction(
    (prev) => {
      const el = document.querySelector('[data-query-id]');
      return el && el.dataset.ready === 'true' && Number(el.dataset.queryId) !== prev;
    },
    q,
    { timeout: 20_000 },
  );
  assert.equal(await page.locator('.key-chip').count(), 0, 'a new query starts with no key points');

  // The annotator's own list: it numbers queries as their page does (admins see real ids).
  const me = await apiSession(server.url, 'marker', 'marker-password');
  const r = await me('GET', `/api/v1/projects/${projectId}/labels`);
  assert.equal(r.status, 200);
  assert.equal(r.body.length, 1, JSON.stringify(r.body));
  assert.equal(r.body[0].query_id, q);
  assert.deepEqual(r.body[0].label, [17, 25]);
  assert.deepEqual(errors, []);
});
