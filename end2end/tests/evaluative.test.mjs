// End to end: an evaluative project (three rating levels). An annotator rates one segment per
// query by key and by clicking a level's button; the API must hold the level indices.
// Screenshot: end2end/artifacts/20-evaluative.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, painted, until } from './server.mjs';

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
    name: 'rate-gaits',
    dataset_id: 1,
    feedback_type: 'evaluative',
    segment_length: 40,
    num_queries: 10,
    instructions: 'Rate how well the point reaches the goal.',
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const u = await admin('POST', '/api/v1/users', {
    name: 'rater', password: 'rater-password', role: 'annotator', projects: [projectId],
  });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

async function readyQuery(page, previous) {
  await page.waitForFunction(
    (prev) => {
      const el = document.querySelector('[data-query-id]');
      return el && el.dataset.ready === 'true' && el.dataset.queryId !== '' && Number(el.dataset.queryId) !== prev;
    },
    previous ?? -1,
    { timeout: 20_000 },
  );
  return Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
}

test('an annotator rates single segments by key and by button', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // The API calls in order, to check that the next query is prefetched.
  const calls = [];
  page.on('request', (r) => {
    const u = new URL(r.url());
    if (u.pathname.startsWith('/api/v1/projects/') || u.pathname.startsWith('/api/v1/queries/')) {
      calls.push(`${r.method()} ${u.pathname}${u.search.replace(/&$/, '')}`);
    }
  });
  await logIn(page, server.url, 'rater', 'rater-password');
  await page.goto(`${server.url}/projects/${projectId}/annotate`);
  await page.waitForSelector('[data-hydrated="true"]', { timeout: 20_000 });

  let q = await readyQuery(page);
  // One player, three rating buttons named after the levels.
  assert.equal(await page.locator('canvas').count() >= 1, true);
  assert.equal(await page.locator('.player').count(), 1);
  const names = await page.locator('.rating .choice-text').allTextContents();
  assert.deepEqual(names, ['bad', 'average', 'good']);
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '20-evaluative.png'), fullPage: true });

  const expected = new Map();
  // While q is on screen the one after it is loaded (lease, then its segments).
  await page.waitForFunction(
    (after) => performance.getEntriesByType('resource').some((e) => e.name.includes(`/next?after=${after}`)),
    q,
  );
  // ...and its segments have arrived.
  await page.waitForFunction(
    (cur) => performance.getEntriesByType('resource').some((e) => /\/queries\/\d+\/segments/.test(e.name) && !e.name.includes(`/queries/${cur}/`)),
    q,
  );
  const before = calls.length;
  await page.keyboard.press('3'); // good
  expected.set(q, 2);
  const first = q;
  q = await readyQuery(page, q);
  // The prefetch of the query after the new one comes...
  const prefetch = `GET /api/v1/projects/${projectId}/next?after=${q}`;
  await until(() => calls.includes(prefetch), 'the prefetch after the new query');
  assert.ok(calls.includes(`GET /api/v1/queries/${q}/segments`), 'the new query\'s data came with the prefetch');
  const second = q;
  await page.click('#rating-0'); // bad
  expected.set(q, 0);
  q = await readyQuery(page, q);
  // ...and up to the next label it was the only /next: the new query was shown without asking
  // the server for it again. (The next label fences the window, no pause is guessed.)
  const fence = calls.indexOf(`POST /api/v1/queries/${second}/labels`, before);
  assert.ok(fence > before, calls.slice(before).join('\n'));
  const later = calls.slice(before, fence);
  assert.equal(later[0], `POST /api/v1/queries/${first}/labels`, later.join('\n'));
  assert.deepEqual(later.filter((c) => c.includes('/next')), [prefetch], later.join('\n'));
  // Keys the type has no use for do nothing: the label after them is the one '2' gives, and it
  // is the only one sent for this query (keys are handled in order, so a label from '4' or
  // ArrowLeft would have come first).
  const third = q;
  const sent = calls.length;
  await page.keyboard.press('4'); // no fourth level: nothing happens
  await page.keyboard.press('ArrowLeft'); // comparative keys mean nothing here
  await page.keyboard.press('2'); // average
  expected.set(q, 1);
  await readyQuery(page, q);
  assert.deepEqual(calls.slice(sent).filter((c) => c.startsWith('POST')), [`POST /api/v1/queries/${third}/labels`]);

  // The annotator's own list: it numbers queries as their page does (admins see real ids).
  const rater = await apiSession(server.url, 'rater', 'rater-password');
  const r = await rater('GET', `/api/v1/projects/${projectId}/labels`);
  assert.equal(r.status, 200);
  assert.equal(r.body.length, 3, JSON.stringify(r.body));
  for (const l of r.body) {
    assert.equal(l.feedback_type, 'evaluative');
    assert.equal(l.annotator, 'rater');
    assert.equal(l.label, expected.get(l.query_id), `query ${l.query_id}`);
  }
  assert.deepEqual(errors, []);
});
