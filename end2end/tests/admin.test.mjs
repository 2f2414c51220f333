// End to end: an admin runs a crowd task from the browser. They create an evaluative project
// (own rating levels, Markdown instructions previewed, a due date in their time zone, quality
// settings), edit it, add an expert example with its analysis and answer gold queries in
// expert mode, create an annotator on the people page; the annotator sees the instructions and
// the example and labels; the admin archives the project and it is gone for the annotator.
// Screenshots: end2end/artifacts/90-new-project.png, 91-expert.png, 92-people.png, 93-crowd.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, apiSession, launchBrowser, repo, ADMIN_PASSWORD, logIn, waitForQuery } from './server.mjs';

const artifacts = path.join(repo, 'end2end', 'artifacts');
mkdirSync(artifacts, { recursive: true });

let server;
let adminBrowser;
let annotatorBrowser;
let admin;

before(async () => {
  server = await startServer();
  admin = await apiSession(server.url, 'admin', ADMIN_PASSWORD);
  // Berlin: the due date typed in local time must reach the server as the same instant.
  adminBrowser = await launchBrowser({ timezoneId: 'Europe/Berlin' });
  annotatorBrowser = await launchBrowser();
});

after(async () => {
  await adminBrowser?.close();
  await annotatorBrowser?.close();
  server?.stop();
});

test('an admin creates and runs a project in the browser; an annotator follows it', async () => {
  const errors = [];
  const page = await adminBrowser.newPage();
  page.on('pageerror', (e) => errors.push(String(e)));
  await logIn(page, server.url, 'admin', ADMIN_PASSWORD);
  await page.waitForSelector('body[data-hydrated="true"]');
  await page.click('#new-project-link');
  await page.waitForSelector('#project-form');

  await page.fill('#project-name', 'Reach ratings');
  await page.selectOption('#project-type', 'evaluative');
  // The default levels are bad / average / good: rename, add one, remove one.
  await page.waitForSelector('#config-editor .list-row');
  assert.equal(await page.locator('#config-editor .list-row').count(), 3);
  await page.click('#add-row');
  const names = page.locator('#config-editor .row-name');
  await names.nth(0).fill('awful');
  await names.nth(1).fill('poor');
  await names.nth(2).fill('fine');
  await names.nth(3).fill('great');
  await page.click('#add-row');
  await names.nth(4).fill('spare');
  await page.locator('#config-editor .row-remove').nth(4).click();
  assert.equal(await page.locator('#config-editor .list-row').count(), 4);
  await page.fill('#project-queries', '12');
  await page.fill('#project-length', '30');
  await page.fill('#project-overlap', '2');
  await page.fill('#project-due', '2027-03-01T12:00');
  await page.fill('#project-instructions', '# Rate the reach\n\nA **great** segment ends on the ring.\n\n<script>window.bad = 1</script>');
  await page.click('#preview-instructions');
  await page.waitForSelector('#instructions-preview strong');
  assert.equal(await page.textContent('#instructions-preview strong'), 'great');
  assert.equal(await page.locator('#instructions-preview script').count(), 0, 'the preview is sanitized');
  await page.fill('#project-gold-rate', '20');
  await page.fill('#project-threshold', '75');
  await page.check('#project-pause');
  await page.screenshot({ path: path.join(artifacts, '90-new-project.png'), fullPage: true });
  await page.click('#save-project');
  await page.waitForURL(/\/projects\/\d+\/settings\?created=1$/).catch(async (e) => {
    await page.screenshot({ path: path.join(artifacts, '90-failed.png'), fullPage: true });
    throw new Error(`${e}: ${await page.textContent('#project-error').catch(() => '')}`);
  });
  await page.waitForSelector('#project-created');
  const pid = Number(new URL(page.url()).pathname.split('/')[2]);

  let p = (await admin('GET', `/api/v1/projects/${pid}`)).body;
  assert.equal(p.name, 'Reach ratings');
  assert.equal(p.feedback_type, 'evaluative');
  assert.deepEqual(p.feedback_config.rating_levels, ['awful', 'poor', 'fine', 'great']);
  assert.equal(p.num_queries, 12);
  assert.equal(p.progress.total_queries, 12);
  assert.equal(p.segment_length, 30);
  assert.equal(p.overlap, 2);
  assert.equal(p.due, '2027-03-01T11:00:00Z', '12:00 in Berlin (CET) is 11:00 UTC');
  assert.deepEqual(p.quality, { gold_rate: 0.2, accuracy_threshold: 0.75, min_gold: 3, pause_below: true });
  assert.match(p.instructions, /^# Rate the reach/);

  // Edit: the form shows what is stored; the fixed settings cannot be changed.
  await page.waitForSelector('#project-form');
  assert.equal(await page.inputValue('#project-due'), '2027-03-01T12:00');
  assert.ok(await page.isDisabled('#project-queries'));
  assert.ok(await page.isDisabled('#project-type'));
  await page.fill('#project-fps', '25');
  await page.click('#save-project');
  await page.waitForSelector('#project-saved');
  p = (await admin('GET', `/api/v1/projects/${pid}`)).body;
  assert.equal(p.fps, 25);
  await page.fill('#project-fps', '0');
  await page.click('#save-project');
  await page.waitForSelector('#project-error');
  assert.match(await page.textContent('#project-error'), /fps/);
  assert.equal((await admin('GET', `/api/v1/projects/${pid}`)).body.fps, 25, 'a refused edit changes nothing');

  // An expert example: analysis first, then the rating (key 4 = great).
  await page.click(`#expert-${pid}`);
  await page.waitForSelector('#add-examples');
  await page.click('#add-examples');
  await page.waitForSelector('#expert-banner[data-expert="example"]');
  const exampleQuery = await waitForQuery(page);
  await page.fill('#example-analysis', 'The dot ends **on** the ring and stays.');
  await page.click('#annotate h1'); // leave the text area: keys act on the task again
  await page.keyboard.press('4');
  const afterExample = await waitForQuery(page, exampleQuery);
  assert.equal(afterExample, exampleQuery + 1, 'the expert queue walks the project in order');
  let examples = (await admin('GET', `/api/v1/projects/${pid}/examples`)).body;
  assert.deepEqual(examples.map((e) => [e.query.id, e.label, e.analysis]),
    [[exampleQuery, 3, 'The dot ends **on** the ring and stays.']]);

  // Gold: two answers and one skip; none of it is a label.
  await page.goto(`${server.url}/projects/${pid}/annotate?expert=gold`);
  await page.waitForSelector('#expert-banner[data-expert="gold"]');
  const g1 = await waitForQuery(page);
  assert.equal(g1, exampleQuery + 1, 'examples are not offered again');
  await page.keyboard.press('1');
  const g2 = await waitForQuery(page, g1);
  await page.keyboard.press('s');
  const g3 = await waitForQuery(page, g2);
  await page.keyboard.press('3');
  await waitForQuery(page, g3);
  const gold = (await admin('GET', `/api/v1/projects/${pid}/gold`)).body;
  assert.deepEqual(gold.map((g) => [g.query_id, g.label]), [[g1, 0], [g3, 2]]);
  assert.equal((await admin('GET', `/api/v1/projects/${pid}/labels`)).body.length, 0);

  await page.goto(`${server.url}/projects/${pid}/expert`);
  await page.waitForSelector('#example-list .example-item');
  assert.equal(await page.locator('#gold-list li').count(), 2);
  assert.match(await page.textContent('#example-list'), /great/);
  await page.screenshot({ path: path.join(artifacts, '91-expert.png'), fullPage: true });

  // People: a new annotator account for this project.
  await page.click(`#people-${pid}`);
  await page.waitForSelector('#add-person');
  await page.fill('#person-name', 'rater');
  await page.fill('#person-password', 'rater-password-1');
  await page.click('#add-person-submit');
  await page.waitForSelector('#person-added');
  await page.waitForSelector('#people-table tr[data-person="rater"]');

  // The annotator: instructions, the example, then a label.
  const ann = await annotatorBrowser.newPage();
  ann.on('pageerror', (e) => errors.push(String(e)));
  await logIn(ann, server.url, 'rater', 'rater-password-1');
  await ann.waitForSelector(`#annotate-${pid}`);
  await ann.click(`#annotate-${pid}`);
  await ann.waitForSelector('#instructions h1');
  assert.equal(await ann.textContent('#instructions h1'), 'Rate the reach');
  assert.equal(await ann.locator('#instructions script').count(), 0);
  const q = await waitForQuery(ann);
  // The annotator's numbers for queries are their own (admins see real ids).
  const rater = await apiSession(server.url, 'rater', 'rater-password-1');
  const shown = (await rater('GET', `/api/v1/projects/${pid}/examples`)).body;
  assert.equal(shown.length, 1);
  // Ordinary or gold (a new annotator meets gold early, at keyed positions), never the example.
  assert.notEqual(q, shown[0].query.id, 'an example is never a query to label');
  await ann.click('#example-0');
  await ann.waitForSelector('#example-answer');
  assert.equal((await ann.textContent('#example-answer')).trim(), 'great');
  assert.equal(await ann.textContent('#example-view .example-analysis strong'), 'on');
  await ann.keyboard.press('3');
  await waitForQuery(ann, q);
  const labels = (await rater('GET', `/api/v1/projects/${pid}/labels`)).body;
  assert.deepEqual(labels.map((l) => [l.query_id, l.label, l.annotator]), [[q, 2, 'rater']]);
  assert.equal((await admin('GET', `/api/v1/projects/${pid}/labels`)).body.length, 1);

  // The dashboard and the people page show the label.
  await page.goto(`${server.url}/projects/${pid}/people`);
  await page.waitForSelector('#people-table tr[data-person="rater"]');
  assert.equal(await page.textContent('#people-table tr[data-person="rater"] td:nth-child(2)'), '1');
  await page.waitForSelector('#people-labels-chart');
  await page.screenshot({ path: path.join(artifacts, '92-people.png'), fullPage: true });
  await page.click(`#crowd-${pid}`);
  // One label: the labels line is flat from then to now (attached, though zero pixels high).
  await page.waitForSelector('#timeline-chart path.chart-line', { state: 'attached' });
  assert.equal(await page.locator('#timeline-chart path.chart-line').count(), 2);
  await page.waitForSelector('#labels-chart');
  await page.screenshot({ path: path.join(artifacts, '93-crowd.png'), fullPage: true });

  // Archive: the project leaves the annotator's list.
  await page.click(`#settings-${pid}`);
  await page.waitForSelector('#archive-project');
  await page.click('#archive-project');
  await page.waitForFunction(() => document.querySelector('#archive-project')?.textContent.trim() === 'Reopen');
  assert.equal((await rater('GET', `/api/v1/projects/${pid}`)).status, 403);
  assert.deepEqual(errors, []);
});
