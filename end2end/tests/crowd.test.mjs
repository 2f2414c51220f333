// End to end: the crowd quality page. A project with gold queries is labelled through the API by
// two careful annotators and a careless one; the admin opens /projects/{id}/crowd in the browser
// and sees each annotator's accuracy against the threshold (the careless one flagged, in the
// table and as a red bar left of the threshold line), the gain of the filter, agreement figures
// and the label distribution. Screenshot: end2end/artifacts/70-crowd.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;
let admin;
let projectId;
let strictId;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const p = await admin('POST', '/api/v1/projects', {
    name: 'checked', dataset_id: 1, segment_length: 20, num_queries: 12, overlap: 2,
    quality: { gold_rate: 0.5, accuracy_threshold: 0.7, min_gold: 3 },
  });
  assert.equal(p.status, 201, JSON.stringify(p.body));
  projectId = p.body.id;
  const first = (await admin('GET', `/api/v1/projects/${projectId}/next`)).body.query.id;
  await admin('POST', `/api/v1/queries/${first}/skip`);
  const gold = [];
  for (let q = first; q < first + 4; q++) gold.push({ query_id: q, label: [1, 0] });
  const g = await admin('PUT', `/api/v1/projects/${projectId}/gold`, { gold });
  assert.equal(g.status, 200, JSON.stringify(g.body));
  for (const [name, answer] of [['careful-ann', [1, 0]], ['steady-ann', [1, 0]], ['careless-ann', [0, 1]]]) {
    const u = await admin('POST', '/api/v1/users', { name, password: `${name}-password`, role: 'annotator', projects: [projectId] });
    assert.equal(u.status, 201, JSON.stringify(u.body));
    const me = await apiSession(server.url, name, `${name}-password`);
    for (;;) {
      const n = await me('GET', `/api/v1/projects/${projectId}/next`);
      if (!n.body.query) break;
      const l = await me('POST', `/api/v1/queries/${n.body.query.id}/labels`, { label: answer });
      assert.equal(l.status, 201, JSON.stringify(l.body));
    }
  }
  // A second project pauses those under the threshold.
  const strict = await admin('POST', '/api/v1/projects', {
    name: 'strict', dataset_id: 1, segment_length: 20, num_queries: 6, overlap: 1,
    quality: { gold_rate: 1.0, accuracy_threshold: 0.7, min_gold: 2, pause_below: true },
  });
  assert.equal(strict.status, 201, JSON.stringify(strict.body));
  strictId = strict.body.id;
  const f = (await admin('GET', `/api/v1/projects/${strictId}/next`)).body.query.id;
  await admin('POST', `/api/v1/queries/${f}/skip`);
  const sg = await admin('PUT', `/api/v1/projects/${strictId}/gold`, {
    gold: [f, f + 1, f + 2].map((q) => ({ query_id: q, label: [1, 0] })),
  });
  assert.equal(sg.status, 200, JSON.stringify(sg.body));
  const m = await admin('POST', `/api/v1/projects/${strictId}/members`, { name: 'careless-ann' });
  assert.ok(m.status < 300, JSON.stringify(m.body));
  const careless = await apiSession(server.url, 'careless-ann', 'careless-ann-password');
  for (let i = 0; i < 2; i++) {
    const n = await careless('GET', `/api/v1/projects/${strictId}/next`);
    await careless('POST', `/api/v1/queries/${n.body.query.id}/labels`, { label: [0, 1] });
  }
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

test('an admin sees who passes the gold check and how much the crowd agrees', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'admin', ADMIN_PASSWORD);
  await page.click(`#crowd-${projectId}`);
  await page.waitForSelector('#quality-table tbody tr');
  const rows = await page.$$eval('#quality-table tbody tr', (trs) => trs.map((tr) => ({
    name: tr.dataset.annotator, flagged: tr.classList.contains('flagged'),
    cells: [...tr.querySelectorAll('td')].map((td) => td.textContent.trim()),
  })));
  assert.deepEqual(rows.map((r) => [r.name, r.flagged]), [['careful-ann', false], ['careless-ann', true], ['steady-ann', false]]);
  assert.equal(rows[0].cells[3], '100.0 %');
  assert.equal(rows[1].cells[3], '0.0 %');
  assert.match(rows[1].cells[4], /flagged/);
  // The chart: one bar per judged annotator, the careless one red, and the threshold line.
  assert.equal(await page.locator('#accuracy-chart rect.bar').count(), 3);
  assert.equal(await page.locator('#accuracy-chart rect.bar-bad').count(), 1);
  assert.equal(await page.locator('#accuracy-chart line.threshold').count(), 1);
  const summary = await page.textContent('#quality-summary');
  assert.match(summary, /4 gold queries/);
  assert.match(summary, /after the filter/);
  await page.waitForSelector('#percent-agreement');
  assert.match(await page.textContent('#percent-agreement'), /%/);
  assert.equal(await page.locator('#distribution-chart rect').count(), 3);
  assert.ok(await page.locator('#pairs-table tbody tr').count() >= 2);
  await page.screenshot({ path: path.join(artifacts, '70-crowd.png'), fullPage: true });
  assert.deepEqual(errors, []);
});

test('a paused annotator is told why instead of getting queries', async () => {
  const page = await context.newPage();
  await logIn(page, server.url, 'careless-ann', 'careless-ann-password');
  await page.goto(`${server.url}/projects/${strictId}/annotate`);
  await page.waitForSelector('text=This project is paused for you', { timeout: 20_000 });
  assert.equal(await page.locator('.player').count(), 0);
  await page.screenshot({ path: path.join(artifacts, '71-paused.png'), fullPage: true });
});
