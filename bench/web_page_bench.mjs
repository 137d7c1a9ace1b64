// How long `precon web`'s page takes to open on a large model: from the
// navigation to the first complete render (task, task graph, first page of
// variants, the session's view), in headless Chromium. Not a test: a figure
// for docs/performance.md.
//
//   node bench/web_page_bench.mjs --precon build/precon [--demonstrations 100000]
//        [--behaviors 20] [--runs 7] [--model FILE]
//
// Makes the model with `precon generate -a A -n N --seed 1` and `precon learn`
// (in a temporary folder) unless --model is given, starts `precon web MODEL
// --port 0`, then loads the page --runs times in a fresh tab each and prints
// the first open (which starts a session) and the median and range of the
// reopenings of that session. Uses playwright-core from tests/web/node_modules
// (`npm ci --prefix tests/web`) and the system Chromium.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const opt = { precon: '', demonstrations: '100000', behaviors: '20', runs: '7', model: '', chromium: '/usr/bin/chromium' };
for (let i = 2; i < process.argv.length; i += 2) {
  const k = process.argv[i].replace(/^--/, '');
  if (!(k in opt) || i + 1 >= process.argv.length) {
    console.error('usage: node bench/web_page_bench.mjs --precon PATH [--demonstrations N] [--behaviors A] [--runs R] [--model FILE]');
    process.exit(2);
  }
  opt[k] = process.argv[i + 1];
}
if (!opt.precon) { console.error('web_page_bench: --precon PATH is required'); process.exit(2); }
const { chromium } = await import(path.join(here, '..', 'tests', 'web', 'node_modules', 'playwright-core', 'index.mjs'));

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'precon-web-bench-'));
let model = opt.model;
if (!model) {
  const log = path.join(tmp, 'log.txt');
  model = path.join(tmp, 'model.json');
  execFileSync(opt.precon, ['generate', '-a', opt.behaviors, '-n', opt.demonstrations, '--seed', '1', '-q', '-o', log]);
  execFileSync(opt.precon, ['learn', log, '-o', model], { stdio: ['ignore', 'ignore', 'inherit'] });
}

const started = process.hrtime.bigint();
const server = spawn(opt.precon, ['web', model, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  readline.createInterface({ input: server.stdout }).once('line', (l) => resolve(l.replace(/^precon web: /, '')));
  server.once('exit', (c) => reject(new Error('precon web exited ' + c)));
});
const startup = Number(process.hrtime.bigint() - started) / 1e6;

const userData = fs.mkdtempSync(path.join(tmp, 'chromium-'));
const context = await chromium.launchPersistentContext(userData, {
  executablePath: opt.chromium, headless: true, viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const times = [];
let first = null;
let facts = null;
try {
  // Run 0 opens the page on a server with no session: the page makes s1 (its
  // first view builds the session's checker). The others reopen s1.
  for (let r = 0; r <= Number(opt.runs); r++) {
    const page = await context.newPage();
    // From the navigation's start to the page's own mark after its first
    // complete render (performance.mark('precon-first-render')).
    await page.goto(url + '#s1');
    await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 60000 });
    const ms = await page.evaluate(() => performance.getEntriesByName('precon-first-render')[0].startTime);
    if (r === 0) first = ms; else times.push(ms);
    if (!facts) {
      facts = await page.evaluate(() => ({
        variants: document.querySelectorAll('#variants .variant-btn').length,
        summary: document.getElementById('variants-summary').textContent,
        nodes: document.querySelectorAll('#tg-box .g-node').length,
        bytes: performance.getEntriesByType('resource').reduce((t, e) => t + (e.transferSize || 0), 0) +
          performance.getEntriesByType('navigation')[0].transferSize,
      }));
    }
    await page.close();
  }
} finally {
  await context.close();
  server.kill('SIGTERM');
  await new Promise((r) => server.once('exit', r));
  fs.rmSync(tmp, { recursive: true, force: true });
}
times.sort((a, b) => a - b);
const median = times[Math.floor(times.length / 2)];
console.log(`model: ${opt.model || `precon generate -a ${opt.behaviors} -n ${opt.demonstrations} --seed 1, learned`}`);
console.log(`precon web start-up (learning the views, until the URL line): ${startup.toFixed(0)} ms`);
console.log(`page: ${facts.summary.replace(/^— /, '')}; ${facts.variants} variant rows and ${facts.nodes} task-graph nodes drawn; ${(facts.bytes / 1024).toFixed(0)} KiB fetched besides the event stream`);
console.log(`first open (no session yet: the page starts one): ${first.toFixed(0)} ms`);
console.log(`load to first render of that session, ${times.length} runs: median ${median.toFixed(0)} ms (${times[0].toFixed(0)}-${times[times.length - 1].toFixed(0)} ms)`);
console.log(median < 2000 ? 'under 2 s: yes' : 'under 2 s: NO');
