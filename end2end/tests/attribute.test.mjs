// End to end: an attribute project with three attributes. An annotator sets one by dragging the
// track's marker with the mouse, one by a touch drag, one by keys (undone and redone), changes
// one with a button,
// and submits with Enter; the API must hold one comparative pair per attribute.
// Screenshot: end2end/artifacts/40-attribute.png.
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
    name: 'gait-attributes', dataset_id: 1, feedback_type: 'attribute', segment_length: 30, num_queries: 5,
    feedback_config: { attributes: [
      { name: 'speed', description: 'How fast the point moves' },
      { name: 'directness', description: 'How straight it heads to the goal' },
      { name: 'smoothness' },
    ] },
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'judge', password: 'judge-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser({ hasTouch: true });
});

after(async () => {
  await context?.close();
  server?.stop();
});

async function drag(page, selector, fromFrac, toFrac) {
  const box = await page.locator(selector).boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * fromFrac, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * toFrac, y, { steps: 10 });
  await page.mouse.up();
}

async function touchDrag(page, selector, fromFrac, toFrac) {
  const box = await page.locator(selector).boundingBox();
  const y = box.y + box.height / 2;
  const cdp = await context.newCDPSession(page);
  const at = (f) => [{ x: box.x + box.width * f, y }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(fromFrac) });
  for (let i = 1; i <= 8; i++) {
    await cdp.send('Input.dispatchTouchEvent', {
      type: 'touchMove', touchPoints: at(fromFrac + ((toFrac - fromFrac) * i) / 8),
    });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

const marker = (page, i) => page.getAttribute(`#attr-${i}-track`, 'aria-valuenow');

test('an annotator sets attributes by drag, touch, keys and button', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'judge', 'judge-password');
  await page.goto(`${server.url}/projects/${projectId}/annotate`);
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  const q = Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
  assert.equal(await page.locator('.player').count(), 2);
  assert.equal(await page.locator('.attr-row').count(), 3);
  assert.equal(await page.locator('#submit-attrs').isDisabled(), true);

  // speed: drag the marker from the middle to the right end.
  await drag(page, '#attr-0-track', 0.5, 0.98);
  assert.equal(await marker(page, 0), '2');
  // directness: a touch drag to the left end.
  await touchDrag(page, '#attr-1-track', 0.6, 0.02);
  assert.equal(await marker(page, 1), '0');
  // The drag passed the middle stop on its way, yet it is one undo step.
  await page.keyboard.press('Control+z');
  assert.equal(await page.locator('#attr-1-left.chosen, #attr-1-equal.chosen').count(), 0);
  assert.equal(await marker(page, 0), '2', 'the earlier drag stays');
  await page.keyboard.press('Control+Shift+z');
  assert.equal(await marker(page, 1), '0');
  // smoothness: keys (the current row follows the last one touched: move down, then "2").
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('2');
  assert.equal(await marker(page, 2), '1');
  // Undo the last setting and redo it.
  await page.keyboard.press('Control+z');
  assert.equal(await page.locator('#attr-2-equal.chosen').count(), 0);
  assert.equal(await page.locator('#submit-attrs').isDisabled(), true);
  await page.keyboard.press('Control+Shift+z');
  assert.equal(await page.locator('#attr-2-equal.chosen').count(), 1);
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '40-attribute.png'), fullPage: true });
  // Change directness with its button: right.
  await page.click('#attr-1-right');
  assert.equal(await marker(page, 1), '2');
  assert.equal(await page.locator('#submit-attrs').isDisabled(), false);
  await page.keyboard.press('Enter');
  await page.waitForFunction(
    (prev) => {
      const el = document.querySelector('[data-query-id]');
      return el && el.dataset.ready === 'true' && Number(el.dataset.queryId) !== prev;
    },
    q,
    { timeout: 20_000 },
  );
  assert.equal(await marker(page, 0), '1', 'a new query starts unset (marker in the middle)');
  assert.equal(await page.locator('#submit-attrs').isDisabled(), true);

  // The annotator's own list: it numbers queries as their page does (admins see real ids).
  const judge = await apiSession(server.url, 'judge', 'judge-password');
  const r = await judge('GET', `/api/v1/projects/${projectId}/labels`);
  assert.equal(r.status, 200);
  assert.equal(r.body.length, 1, JSON.stringify(r.body));
  assert.equal(r.body[0].query_id, q);
  assert.deepEqual(r.body[0].label, [[0, 1], [0, 1], [0.5, 0.5]]);
  assert.deepEqual(errors, []);
});
