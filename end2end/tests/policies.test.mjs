// End to end: an admin trains an offline RL policy from the browser. On /policies they pick the
// demo dataset with its own rewards, TD3+BC and the demo environment, see a bad step count
// refused, queue the run, follow it on its page until it succeeds, and the score, loss and Q
// curves are drawn from what the server stored. Screenshots go to end2end/artifacts/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;

before(async () => {
  server = await startServer();
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

test('an admin trains a policy in the browser and watches it learn', async () => {
  const api = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const datasets = await api('GET', '/api/v1/datasets');
  const demo = datasets.body.find((d) => d.domain === 'demo');
  assert.ok(demo, 'the demo dataset exists');

  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`${server.url}/login?next=/policies`);
  await page.fill('input[name="name"]', 'admin');
  await page.fill('input[name="password"]', ADMIN_PASSWORD);
  await Promise.all([page.waitForURL(/\/policies$/), page.click('button[type="submit"]')]);
  await page.waitForSelector('[data-hydrated="true"]');
  await page.waitForSelector(`#policy-dataset option[value="${demo.id}"]`, { state: 'attached' });
  await page.selectOption('#policy-dataset', String(demo.id));
  // The demo dataset is scored in the demo environment unless the admin says otherwise.
  assert.equal(await page.inputValue('#policy-env'), 'demo');
  assert.match(await page.textContent('#policy-reward-hint'), /No trained reward model/);
  await page.selectOption('#policy-algo', 'td3bc');
  assert.match(await page.textContent('#policy-algo-hint'), /behaviour-cloning term/);

  // A step count of 0 is refused before anything is sent.
  await page.fill('#policy-steps', '0');
  await page.click('#policy-submit');
  await page.waitForSelector('#policy-form-error');
  assert.match(await page.textContent('#policy-form-error'), /Steps must be a whole number/);
  assert.equal((await api('GET', '/api/v1/policies')).body.length, 0);

  await page.fill('#policy-steps', '400');
  await page.fill('#policy-episodes', '2');
  await page.fill('#policy-seed', '3');
  await page.click('#policy-submit');
  await page.waitForSelector('#policy-created a');
  const href = await page.getAttribute('#policy-created a', 'href');
  const id = Number(href.split('/').pop());
  await page.waitForSelector(`#policy-row-${id}`);
  await page.screenshot({ path: path.join(artifacts, '40-policies-queued.png'), fullPage: true });

  await page.click('#policy-created a');
  await page.waitForURL(new RegExp(`/policies/${id}$`));
  await page.waitForFunction(() => document.querySelector('#policy-status')?.textContent.trim() === 'succeeded', null, {
    timeout: 240_000,
  });
  assert.equal((await page.textContent('#policy-steps-done')).trim(), '400 of 400 steps');
  await page.waitForFunction(() => document.querySelector('#policy-subtitle')?.textContent.includes('`demo-pointmass`'));
  assert.equal(await page.textContent('#policy-subtitle'),
    "TD3+BC on `demo-pointmass`, the dataset's own rewards (oracle), scored in demo");
  // What the server stored is what the charts draw: one score line, actor and critic losses, Q.
  const run = (await api('GET', `/api/v1/policies/${id}`)).body;
  assert.equal(run.status, 'succeeded');
  assert.equal(run.algo, 'td3bc');
  assert.equal(run.steps, 400);
  assert.equal(run.settings.seed, 3);
  assert.equal(run.settings.eval_episodes, 2);
  const evals = run.curves.filter((p) => p.kind === 'eval');
  assert.ok(evals.length >= 2 && evals.every((p) => typeof p.normalized === 'number'), JSON.stringify(evals));
  await page.waitForSelector('svg#policy-score-chart path.chart-line');
  assert.equal(await page.locator('svg#policy-score-chart path.chart-line').count(), 1);
  assert.equal(await page.locator('svg#policy-score-chart circle.chart-marker').count(), evals.length);
  assert.equal(await page.locator('svg#policy-loss-chart path.chart-line').count(), 2);
  assert.equal(await page.locator('svg#policy-q-chart path.chart-line').count(), 1);
  assert.match(await page.textContent('svg#policy-score-chart'), /Normalized score/);
  assert.ok(await page.locator('#policy-download').isVisible());
  assert.equal(await page.locator('#policy-cancel').count(), 0);
  await page.screenshot({ path: path.join(artifacts, '41-policy-succeeded.png'), fullPage: true });

  // The download is the policy's zip.
  const zip = await page.evaluate(async (u) => {
    const r = await fetch(u);
    const b = new Uint8Array(await r.arrayBuffer());
    return { status: r.status, magic: String.fromCharCode(b[0], b[1]) };
  }, `${server.url}/api/v1/policies/${id}/artifact`);
  assert.deepEqual(zip, { status: 200, magic: 'PK' });

  // The list shows the latest score.
  await page.goto(`${server.url}/policies`);
  await page.waitForSelector(`#policy-row-${id} .policy-score`);
  const last = evals[evals.length - 1].normalized;
  await page.waitForFunction(([sel, t]) => document.querySelector(sel)?.textContent.trim() === t,
    [`#policy-row-${id} .policy-score`, last.toFixed(1)]);
  assert.deepEqual(errors, []);
});
