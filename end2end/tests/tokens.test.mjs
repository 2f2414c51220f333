// End to end: an annotator makes an API token on the home page, sees its secret once, uses it,
// and revokes it with its button; the server then refuses it.
// Screenshot: end2end/artifacts/90-tokens.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, painted } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;

before(async () => {
  server = await startServer();
  const admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  const u = await admin('POST', '/api/v1/users', { name: 'scripter', password: 'scripter-password', role: 'annotator', projects: [1] });
  assert.equal(u.status, 201, JSON.stringify(u.body));
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

const me = (token) => fetch(`${server.url}/api/v1/me`, { headers: { authorization: `Bearer ${token}` } });

test('an annotator creates, uses and revokes an API token in the browser', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'scripter', 'scripter-password');
  await page.goto(`${server.url}/`);
  await page.waitForSelector('[data-hydrated="true"]', { timeout: 20_000 });
  await page.waitForSelector('#no-tokens');

  await page.fill('#token-name', 'training-script');
  await page.fill('#token-days', '30');
  await page.click('#token-create');
  await page.waitForSelector('#token-secret');
  const secret = (await page.textContent('#token-secret')).trim();
  assert.match(secret, /^urlhf_/);
  const row = page.locator('#token-table tr', { hasText: 'training-script' });
  await row.waitFor();
  assert.notEqual((await row.textContent()).indexOf('never'), -1, 'never used yet');
  const ok = await me(secret);
  assert.equal(ok.status, 200);
  assert.equal((await ok.json()).name, 'scripter');
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '90-tokens.png'), fullPage: true });

  await row.locator('.revoke-token').click();
  await page.waitForSelector('#no-tokens');
  assert.equal((await me(secret)).status, 401, 'a revoked token is refused');
  const session = await apiSession(server.url, 'scripter', 'scripter-password');
  assert.deepEqual((await session('GET', '/api/v1/tokens')).body, []);
  assert.deepEqual(errors, []);
});
