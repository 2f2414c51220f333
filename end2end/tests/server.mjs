// Starts the real unirlhf server on a random port with a fresh SQLite store, and small helpers
// for talking to its API from the test.
import { spawn } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repo = path.resolve(here, '..', '..');
export const ADMIN_PASSWORD = 'e2e-admin-password';

export async function startServer() {
  const dir = mkdtempSync(path.join(tmpdir(), 'unirlhf-e2e-'));
  const bin = process.env.UNIRLHF_BIN || path.join(repo, 'target', 'debug', 'unirlhf');
  const child = spawn(bin, ['serve', '--addr', '127.0.0.1:0'], {
    env: {
      ...process.env,
      DATABASE_URL: `sqlite://${path.join(dir, 'e2e.db')}?mode=rwc`,
      UNIRLHF_ADMIN_PASSWORD: ADMIN_PASSWORD,
      UNIRLHF_SITE_ROOT: path.join(repo, 'target', 'site'),
      // Gold positions repeat from run to run (they are keyed draws).
      UNIRLHF_GOLD_KEY: 'unirlhf-e2e',
      RUST_LOG: 'warn',
    },
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('server did not start in 60 s')), 60_000);
    let out = '';
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/listening on (http:\/\/[0-9.:]+)/);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    child.on('exit', (code) => reject(new Error(`server exited with ${code}`)));
  });
  return { url, dir, stop: () => child.kill('SIGTERM') };
}

/// Logs in through the JSON API and returns a function that calls the API with that session.
export async function apiSession(url, name, password) {
  const r = await fetch(`${url}/api/v1/auth/login`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ name, password }),
  });
  if (r.status !== 200) throw new Error(`login as ${name}: ${r.status}`);
  const cookie = r.headers.get('set-cookie').split(';')[0];
  return async (method, route, body) => {
    const res = await fetch(`${url}${route}`, {
      method,
      headers: { cookie, 'content-type': 'application/json' },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const text = await res.text();
    return { status: res.status, body: text ? JSON.parse(text) : null };
  };
}

/// Headless Debian Chromium with a fresh profile, with the flags this network needs.
/// `extraArgs` are appended to the flags (e.g. `--enable-unsafe-webgpu`).
export async function launchBrowser(options = {}, extraArgs = []) {
  const { chromium } = await import('playwright-core');
  const { mkdtempSync: mkdtemp } = await import('node:fs');
  return chromium.launchPersistentContext(mkdtemp(path.join(tmpdir(), 'unirlhf-chromium-')), {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      ...extraArgs,
    ],
    ...options,
  });
}

/// Logs in through the real login form and waits to leave it.
export async function logIn(page, url, name, password) {
  await page.goto(`${url}/login`);
  await page.fill('input[name="name"]', name);
  await page.fill('input[name="password"]', password);
  await Promise.all([page.waitForURL((u) => !u.pathname.startsWith('/login')), page.click('button[type="submit"]')]);
}

/// Writes an HDF5 file with `python` (which writes to the path in `FILE`), uploads it as dataset
/// `name` under `fileName` and returns the dataset's JSON.
export async function uploadDataset(url, name, fileName, python) {
  const { execFileSync } = await import('node:child_process');
  const { mkdtempSync, readFileSync } = await import('node:fs');
  const file = path.join(mkdtempSync(path.join(tmpdir(), 'unirlhf-data-')), fileName);
  execFileSync('python3', ['-c', `FILE = r"${file}"\n${python}`]);
  const login = await fetch(`${url}/api/v1/auth/login`, {
    method: 'POST', headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ name: 'admin', password: ADMIN_PASSWORD }),
  });
  const cookie = login.headers.get('set-cookie').split(';')[0];
  const form = new FormData();
  form.append('name', name);
  form.append('file', new Blob([readFileSync(file)]), fileName);
  const up = await fetch(`${url}/api/v1/datasets`, { method: 'POST', headers: { cookie }, body: form });
  const ds = await up.json();
  if (up.status !== 201) throw new Error(`upload ${fileName}: ${up.status} ${JSON.stringify(ds)}`);
  return ds;
}

/// Waits until the annotation page shows a query ready for input, other than `previous` when
/// given, and returns its id.
export async function waitForQuery(page, previous) {
  await page.waitForFunction((prev) => {
    const el = document.querySelector('[data-ready="true"][data-query-id]');
    const id = el ? Number(el.dataset.queryId) : 0;
    return id > 0 && id !== prev;
  }, previous ?? null, { timeout: 20_000 });
  return Number(await page.getAttribute('[data-query-id]', 'data-query-id'));
}

/// Waits until the page has painted `frames` more animation frames (players draw on those):
/// what a screenshot needs, instead of a guessed pause.
export async function painted(page, frames = 3) {
  await page.evaluate((n) => new Promise((resolve) => {
    const step = (left) => (left === 0 ? resolve() : requestAnimationFrame(() => step(left - 1)));
    step(n);
  }), frames);
}

/// Waits until the text of `selector` is `text`.
export async function textIs(page, selector, text) {
  await page.waitForFunction(([sel, t]) => document.querySelector(sel)?.textContent.trim() === t, [selector, text]);
}

/// Waits until `condition()` (a test-side check, e.g. on recorded requests) holds, checking every
/// 20 ms; fails after `timeout` ms naming `what`.
export async function until(condition, what, timeout = 20_000) {
  const deadline = Date.now() + timeout;
  while (!condition()) {
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}`);
    await new Promise((resolve) => setTimeout(resolve, 20));
  }
}

/// For each RGB colour, the pixels of a PNG (decoded by the page itself) within `tol` of it:
/// their count `n` and mean column `x` (-1 when none).
export async function colourStats(page, png, colours, tol = 40) {
  return page.evaluate(async ({ b64, colours, tol }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    return colours.map(([r, g, b]) => {
      let n = 0;
      let sumX = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - r) < tol && Math.abs(d[i + 1] - g) < tol && Math.abs(d[i + 2] - b) < tol) {
          n++;
          sumX += (i / 4) % c.width;
        }
      }
      return { n, x: n ? sumX / n : -1 };
    });
  }, { b64: png.toString('base64'), colours, tol });
}

/// Pixels of a PNG within `tol` of each RGB colour.
export async function countColours(page, png, colours, tol = 40) {
  return (await colourStats(page, png, colours, tol)).map((s) => s.n);
}
