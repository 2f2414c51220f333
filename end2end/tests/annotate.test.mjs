// End to end: an annotator logs in through the real login page and labels demo queries in
// headless Chromium by key, mouse swipe, button and touch swipe; the API must then hold exactly
// those labels with the standardized encodings. Screenshots go to end2end/artifacts/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, painted } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;
const pageErrors = [];

before(async () => {
  server = await startServer();
  const admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const r = await admin('POST', '/api/v1/users', {
    name: 'crowd-worker',
    password: 'worker-password',
    role: 'annotator',
    projects: [1],
  });
  assert.equal(r.status, 201, JSON.stringify(r.body));
  context = await launchBrowser({ hasTouch: true });
});

after(async () => {
  await context?.close();
  server?.stop();
});

async function currentQuery(page) {
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  return Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
}

async function nextQueryAfter(page, previous) {
  await page.waitForFunction(
    (prev) => {
      const el = document.querySelector('[data-query-id]');
      return el && el.dataset.ready === 'true' && el.dataset.queryId !== '' && Number(el.dataset.queryId) !== prev;
    },
    previous,
    { timeout: 20_000 },
  );
  return currentQuery(page);
}

async function mouseSwipe(page, dx, dy) {
  const box = await page.locator('#swipe-zone').boundingBox();
  const x = box.x + box.width / 2;
  const y = box.y + box.height / 2;
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx, y + dy, { steps: 12 });
  await page.mouse.up();
}

async function touchSwipe(page, dx, dy) {
  const box = await page.locator('#swipe-zone').boundingBox();
  const x = box.x + box.width / 2;
  const y = box.y + box.height / 2;
  const cdp = await context.newCDPSession(page);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
  for (let i = 1; i <= 10; i++) {
    await cdp.send('Input.dispatchTouchEvent', {
      type: 'touchMove',
      touchPoints: [{ x: x + (dx * i) / 10, y: y + (dy * i) / 10 }],
    });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

test('an annotator labels comparative queries by key, swipe, button and touch', async () => {
  const page = await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') pageErrors.push(m.text());
  });

  await page.goto(`${server.url}/projects/1/annotate`);
  // Not logged in: the app sends us to the login page, which works before the WASM loads.
  await page.waitForURL(/\/login/, { timeout: 20_000 });
  await page.screenshot({ path: path.join(artifacts, '01-login.png') });
  await page.fill('input[name="name"]', 'crowd-worker');
  await page.fill('input[name="password"]', 'worker-password');
  await Promise.all([page.waitForURL(/\/projects\/1\/annotate/), page.click('button[type="submit"]')]);
  await page.waitForSelector('[data-hydrated="true"]', { timeout: 20_000 });
  // The 401s of the visit before logging in are expected; from here on the page must be clean.
  pageErrors.length = 0;

  const expected = new Map();
  let q = await currentQuery(page);
  // The instructions arrive as HTML the server rendered from the project's Markdown.
  assert.equal((await page.textContent('.instructions h1, .instructions h2, details h1, details h2')).trim(), 'Task: reach the goal');
  assert.equal(await page.locator('details strong', { hasText: 'dot' }).count() >= 1, true);
  // Let the players run a little for the screenshot: past their first frame.
  await page.waitForFunction(() => [...document.querySelectorAll('#frame-label')].some((e) => !e.textContent.trim().startsWith('1 /')));
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '02-annotate.png'), fullPage: true });

  // 1. Keyboard: left is better.
  await page.keyboard.press('ArrowLeft');
  expected.set(q, [1, 0]);
  q = await nextQueryAfter(page, q);

  // 2. Mouse swipe to the right: the right segment is better.
  await mouseSwipe(page, 220, 10);
  expected.set(q, [0, 1]);
  q = await nextQueryAfter(page, q);

  // 3. The button: equal.
  await page.click('#choice-equal');
  expected.set(q, [0.5, 0.5]);
  q = await nextQueryAfter(page, q);

  // 4. Touch swipe to the left: the left segment is better.
  await touchSwipe(page, -220, 5);
  expected.set(q, [1, 0]);
  q = await nextQueryAfter(page, q);

  // 5. A wrong key, taken back with Ctrl+Z: the query returns and is answered again (right);
  // then the query that was on screen comes next.
  const wrong = q;
  await page.keyboard.press('ArrowLeft');
  q = await nextQueryAfter(page, q);
  const after = q;
  await page.keyboard.press('Control+z');
  q = await nextQueryAfter(page, q);
  assert.equal(q, wrong, 'the withdrawn query is back');
  assert.match(await page.textContent('#progress'), /4\s*\/\s*100/);
  assert.equal(await page.locator('#undo-answer').isDisabled(), true);
  await page.keyboard.press('ArrowRight');
  expected.set(q, [0, 1]);
  q = await nextQueryAfter(page, q);
  assert.equal(q, after, 'then the one that was on screen');

  const progress = await page.textContent('#progress');
  assert.match(progress, /5\s*\/\s*100/);
  await page.screenshot({ path: path.join(artifacts, '03-after-four-labels.png'), fullPage: true });

  // What the API stored, seen by the annotator's own session.
  const cookies = await context.cookies(server.url);
  const session = cookies.find((c) => c.name === 'unirlhf_session');
  assert.ok(session, 'session cookie set by the login form');
  const r = await fetch(`${server.url}/api/v1/projects/1/labels`, {
    headers: { cookie: `unirlhf_session=${session.value}` },
  });
  assert.equal(r.status, 200);
  const labels = await r.json();
  assert.equal(labels.length, 5, JSON.stringify(labels));
  for (const l of labels) {
    assert.equal(l.annotator, 'crowd-worker');
    assert.equal(l.feedback_type, 'comparative');
    assert.deepEqual(l.label, expected.get(l.query_id), `query ${l.query_id}`);
  }
  assert.deepEqual(pageErrors, [], 'no errors in the page');
});
