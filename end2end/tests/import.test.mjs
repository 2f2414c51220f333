// End to end: an admin imports labels on the project's import page: the JSONL export of one
// project and its Clean-Offline-RLHF zip, each into a fresh project on the same dataset, where
// they land on the same segments with the same answers; a broken file is refused with the line
// named, and nothing of it is stored.
// Screenshot: end2end/artifacts/95-import.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, painted } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let context;
let admin;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  context = await launchBrowser();
});

after(async () => {
  await context?.close();
  server?.stop();
});

/// A project's labels as sorted `start_0 start_1 label` strings, from its JSONL export.
async function stored(pid) {
  const r = await fetch(`${server.url}/api/v1/projects/${pid}/export?format=jsonl`, {
    headers: { cookie: await cookie() },
  });
  assert.equal(r.status, 200);
  const text = await r.text();
  return text.split('\n').filter(Boolean).map((l) => {
    const v = JSON.parse(l);
    return `${v.start_0} ${v.start_1} ${JSON.stringify(v.label.map(Number))}`;
  }).sort();
}

async function cookie() {
  const r = await fetch(`${server.url}/api/v1/auth/login`, {
    method: 'POST', headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ name: 'admin', password: ADMIN_PASSWORD }),
  });
  return r.headers.get('set-cookie').split(';')[0];
}

async function download(pid, format) {
  const r = await fetch(`${server.url}/api/v1/projects/${pid}/export?format=${format}`, {
    headers: { cookie: await cookie() },
  });
  assert.equal(r.status, 200);
  return Buffer.from(await r.arrayBuffer());
}

async function importOnPage(page, pid, file) {
  await page.goto(`${server.url}/projects/${pid}/import`);
  await page.waitForSelector('[data-hydrated="true"]', { timeout: 20_000 });
  await page.setInputFiles('#import-file', file);
  await page.click('#import-submit');
  await page.waitForSelector('#import-result, #import-error');
}

test('an admin imports a JSONL file and a Clean-Offline-RLHF zip in the browser', async () => {
  const demo = (await admin('GET', '/api/v1/projects/1')).body;
  const fresh = async (name) => {
    const r = await admin('POST', '/api/v1/projects', {
      name, dataset_id: demo.dataset_id, segment_length: demo.segment_length, num_queries: 1,
    });
    assert.equal(r.status, 201, JSON.stringify(r.body));
    return r.body.id;
  };
  // Labels made on the demo project: left, equal, right.
  for (const label of [[1, 0], [0.5, 0.5], [0, 1]]) {
    const next = await admin('GET', '/api/v1/projects/1/next');
    const q = next.body.query.id;
    const l = await admin('POST', `/api/v1/queries/${q}/labels`, { label });
    assert.equal(l.status, 201, JSON.stringify(l.body));
  }
  const want = await stored(1);
  assert.equal(want.length, 3);
  const dir = mkdtempSync(path.join(tmpdir(), 'unirlhf-import-'));
  const jsonl = path.join(dir, 'labels.jsonl');
  writeFileSync(jsonl, await download(1, 'jsonl'));
  const zip = path.join(dir, 'labels.zip');
  writeFileSync(zip, await download(1, 'clean-offline-rlhf'));

  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'admin', ADMIN_PASSWORD);

  const fromJsonl = await fresh('from-jsonl');
  await importOnPage(page, fromJsonl, jsonl);
  assert.match(await page.textContent('#import-result'), /Imported 3 labels from labels\.jsonl/);
  assert.deepEqual(await stored(fromJsonl), want);

  // The zip goes in by its name's format, through the qlearning positions and back.
  const fromZip = await fresh('from-zip');
  await importOnPage(page, fromZip, zip);
  assert.match(await page.textContent('#import-result'), /Imported 3 labels from labels\.zip/);
  assert.deepEqual(await stored(fromZip), want);

  // A file with a broken second line: the message names it and nothing is stored.
  const broken = path.join(dir, 'broken.jsonl');
  const first = (await download(1, 'jsonl')).toString().split('\n')[0];
  writeFileSync(broken, `${first}\n{"feedback": "comparative", "start_0": 0\n`);
  const empty = await fresh('stays-empty');
  await importOnPage(page, empty, broken);
  const msg = await page.textContent('#import-error');
  assert.match(msg, /Nothing was imported/);
  assert.match(msg, /line 2/);
  assert.deepEqual(await stored(empty), []);
  // The same file chosen as a label-set zip: not a zip, said so.
  await page.selectOption('#import-format', 'clean-offline-rlhf');
  await page.click('#import-submit');
  await page.waitForFunction(() => document.querySelector('#import-error')?.textContent.includes('zip'));
  await painted(page);
  await page.screenshot({ path: path.join(artifacts, '95-import.png'), fullPage: true });
  assert.deepEqual(await stored(empty), []);
  assert.deepEqual(errors, []);
});
