// End to end: expert examples. The admin answers and explains two demo queries; the annotator
// sees them beside the instructions, replays one (its own players and play button), reads the
// expert's answer and analysis, and labels a query of the queue, which is never an example.
// Screenshot: end2end/artifacts/80-examples.png.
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
// The examples as the annotator numbers them (admins see real ids).
const exampleIds = [];
let learner;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const n = await admin('GET', '/api/v1/projects/1/next');
  const first = n.body.query.id;
  const put = await admin('PUT', '/api/v1/projects/1/examples', {
    examples: [
      { query_id: first, label: [1, 0], analysis: 'The **left** dot reaches its ring and stays there.' },
      { query_id: first + 1, label: [0.5, 0.5], analysis: 'Neither gets closer: *equal*.' },
    ],
  });
  assert.equal(put.status, 200, JSON.stringify(put.body));
  const u = await admin('POST', '/api/v1/users', { name: 'learner', password: 'learner-password', role: 'annotator', projects: [1] });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  learner = await apiSession(server.url, 'learner', 'learner-password');
  const listed = await learner('GET', '/api/v1/projects/1/examples');
  assert.equal(listed.status, 200);
  exampleIds.push(...listed.body.map((e) => e.query.id));
  assert.equal(exampleIds.length, 2);
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

test('an annotator replays expert examples, then labels', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'learner', 'learner-password');
  await page.goto(`${server.url}/projects/1/annotate`);
  await page.waitForSelector('[data-ready="true"][data-query-id]:not([data-query-id=""])', { timeout: 20_000 });
  const q = Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
  assert.ok(!exampleIds.includes(q), 'examples never come up to label');

  await page.waitForSelector('#expert-examples');
  assert.equal(await page.locator('.example-tabs button').count(), 2);
  await page.click('#example-0');
  await page.waitForSelector('#example-view .player[data-side="example-left"][data-backend]:not([data-backend="starting"])');
  assert.equal(await page.locator('#example-view .player').count(), 2);
  assert.equal(Number(await page.getAttribute('#example-view', 'data-example-query')), exampleIds[0]);
  assert.equal((await page.textContent('#example-answer')).trim(), 'Left is better');
  assert.equal((await page.textContent('#example-view .example-analysis strong')).trim(), 'left');
  // Its own playback: play, then pause.
  const playing = (await page.textContent('#example-play')).trim();
  await page.click('#example-play');
  assert.notEqual((await page.textContent('#example-play')).trim(), playing);
  await page.click('#example-1');
  await page.waitForFunction((id) => Number(document.querySelector('#example-view')?.dataset.exampleQuery) === id, exampleIds[1]);
  assert.equal((await page.textContent('#example-answer')).trim(), 'Equal');
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '80-examples.png'), fullPage: true });

  // The task's keys still act on the task: a label for the queue's query.
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((prev) => Number(document.querySelector('[data-query-id]')?.dataset.queryId) !== prev, q);
  const labels = await learner('GET', '/api/v1/projects/1/labels');
  assert.deepEqual(labels.body.map((l) => [l.query_id, l.label]), [[q, [1, 0]]]);
  assert.deepEqual(errors, []);
});
