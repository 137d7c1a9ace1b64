// Browser tests of `precon web`'s page (issue 19), in headless Chromium (the
// system's /usr/bin/chromium, driven by playwright-core from
// tests/web/package-lock.json; Node 18 or later, so Debian 12's nodejs):
//
//   node tests/web/browser_test.mjs --precon build/precon [--root .] [--artifacts build/web-artifacts]
//
// Starts `precon web` on a free port of 127.0.0.1 for a thesis scenario with
// helper steps, clicks (and types) through it as the helper beside the robot
// would, and checks what the page shows against the API and against
// tests/data/thesis_expected.yaml: the next step in words, the timeline, the
// highlighted branch of the precondition graph, the task graph's states, the
// outcome; a second page follows live; a reload keeps the session; variants
// filter and highlight a path; a mistake is reported and undone (imitate), a
// broken learned order is reported with its warning (generalize); the
// teacher's questions (preconditions, alternatives, a parameter's category)
// are answered through the panel. Screenshots
// at phone and desktop sizes go into the artifact folder. Any request that
// leaves 127.0.0.1 fails the test. Prints "N passed, M failed".
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import readline from 'node:readline';

const here = path.dirname(fileURLToPath(import.meta.url));

function parseArgs(argv) {
  const out = { precon: process.env.PRECON_BINARY || '', root: path.resolve(here, '..', '..'), artifacts: '',
    chromium: process.env.PRECON_CHROMIUM || '/usr/bin/chromium', only: '' };
  for (let i = 2; i < argv.length; i++) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in out) || i + 1 >= argv.length) { console.error(`usage: node browser_test.mjs --precon PATH [--root DIR] [--artifacts DIR] [--chromium PATH]`); process.exit(2); }
    out[key] = argv[++i];
  }
  if (!out.precon) { console.error('browser_test: --precon PATH (the precon program) is required'); process.exit(2); }
  if (!out.artifacts) out.artifacts = path.join(path.dirname(path.resolve(out.precon)), 'web-artifacts');
  return out;
}
const args = parseArgs(process.argv);

async function loadPlaywright() {
  try {
    return await import(path.join(here, 'node_modules', 'playwright-core', 'index.mjs'));
  } catch (e) {
    console.error('browser_test: playwright-core is not installed in tests/web/node_modules: run ' +
      '`npm ci --prefix tests/web` (scripts/setup.sh test does it)\n  ' + e.message);
    process.exit(1);
  }
}

// ---- tests/data/thesis_expected.yaml: the subset of YAML it is written in ----
// (maps by indentation, "- item" lists, flow lists of quoted strings, scalars).
function parseExpected(text) {
  const lines = text.split('\n').filter((l) => l.trim() && !l.trim().startsWith('#'));
  const scalar = (v) => {
    v = v.trim();
    if (v.startsWith('[') || v.startsWith('"')) return JSON.parse(v);
    return v;
  };
  let i = 0;
  function block(indent) {
    const first = lines[i];
    const isList = first.trimStart().startsWith('- ');
    const result = isList ? [] : {};
    while (i < lines.length) {
      const line = lines[i];
      const ind = line.length - line.trimStart().length;
      if (ind < indent) break;
      const body = line.trim();
      i++;
      if (isList) { result.push(scalar(body.slice(2))); continue; }
      const m = /^([^:]+):\s*(.*)$/.exec(body);
      if (!m) throw new Error('thesis_expected.yaml: cannot read ' + JSON.stringify(line));
      if (m[2] === '') result[m[1]] = i < lines.length ? block(lines[i].length - lines[i].trimStart().length) : null;
      else result[m[1]] = scalar(m[2]);
    }
    return result;
  }
  return block(0);
}
const stepsOf = (text) => text.trim().split(/\s+/);

// ---- the little test harness ------------------------------------------------------
let passed = 0, failed = 0;
const failures = [];
function check(cond, what) {
  if (cond) { passed++; return; }
  failed++; failures.push(what);
  console.log('  FAIL ' + what);
}
function eq(actual, expected, what) {
  const ok = JSON.stringify(actual) === JSON.stringify(expected);
  check(ok, what + (ok ? '' : `\n       expected ${JSON.stringify(expected)}\n       actual   ${JSON.stringify(actual)}`));
}

// Opens `url` in `page` and waits until the page says it is ready.
async function loadPage(page, url) {
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 15000 });
}

// ---- precon web, started and stopped by the test ---------------------------------------
async function startServer(task, extra = []) {
  const child = spawn(args.precon, ['web', task, '--port', '0', ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('precon web printed no URL in 20 s; stderr: ' + stderr)), 20000);
    const rl = readline.createInterface({ input: child.stdout });
    rl.once('line', (line) => {
      clearTimeout(timer);
      const m = /^precon web: (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32})$/.exec(line);
      m ? resolve(m[1]) : reject(new Error('unexpected first line: ' + line));
    });
    child.once('exit', (code) => { clearTimeout(timer); reject(new Error('precon web exited ' + code + ': ' + stderr)); });
    child.once('error', (e) => { clearTimeout(timer); reject(new Error('cannot start ' + args.precon + ': ' + e.message)); });
  });
  const u = new URL(url);
  const token = u.searchParams.get('token');
  const apiCall = async (method, p, body) => {
    const r = await fetch(u.origin + p, { method, headers: { 'X-Precon-Token': token, 'Content-Type': 'application/json' },
      body: body === undefined ? undefined : JSON.stringify(body) });
    return r.json();
  };
  const stop = () => new Promise((resolve) => {
    if (child.exitCode !== null) return resolve(child.exitCode);
    child.once('exit', (code, signal) => resolve(code ?? signal));
    child.kill('SIGTERM');
    setTimeout(() => child.kill('SIGKILL'), 5000).unref();
  });
  return { url, origin: u.origin, token, api: apiCall, stop, child };
}

// ---- what the page must say, derived from the catalogue (not from the page) --------------
const INVARIANT = new Set(['tsp', 'tbsp', 'g', 'kg', 'ml', 'l', 'oz', 'lb']);
function expectedWords(behaviors, stepText) {
  const m = /^([^()]+)\(([^)]+)\)$/.exec(stepText);
  const b = behaviors.find((x) => x.id === m[1]);
  const amount = m[2];
  const [num, den] = amount.split('/');
  const value = Number(num) / (den === undefined ? 1 : Number(den));
  let unit = b.unit || '';
  if (unit && value > 1 && !INVARIANT.has(unit) && !unit.endsWith('s')) unit += 's';
  return (b.name || b.id) + ' — ' + amount + (unit ? ' ' + unit : '');
}

async function viewOf(server, sid) { return server.api('GET', `/api/sessions/${sid}/view`); }
const stepTextOf = (s) => `${s.behavior}(${s.amount})`;

// Waits until the page shows `n` recorded steps (the body's data-steps) and
// has no request on its way (its buttons ignore presses until then).
async function waitSteps(page, n, what) {
  try {
    await page.waitForFunction((k) => document.body.dataset.steps === String(k) && document.body.dataset.busy !== 'true', n,
      { timeout: 10000 });
    return true;
  } catch (e) {
    check(false, `${what}: the page shows ${n} steps (it shows ${await page.evaluate(() => document.body.dataset.steps)})`);
    return false;
  }
}
async function timeline(page) {
  return page.$$eval('#timeline li[data-step]', (items) => items.map((li) => ({ step: li.dataset.step, actor: li.dataset.actor })));
}

// The page agrees with the API about this session: next step, timeline,
// outcome, highlighted branch and the task graph's states.
async function checkPageAgrees(page, server, sid, behaviors, what) {
  const view = await viewOf(server, sid);
  const shown = (await page.textContent('#next-step')).trim();
  if (view.next.step) eq(shown, expectedWords(behaviors, stepTextOf(view.next.step)), `${what}: next step in words`);
  else check(/^(Done|Stopped|Stuck)/.test(shown), `${what}: no next step shown as the outcome (${shown})`);
  eq(await timeline(page), view.state.steps.map((s) => ({ step: stepTextOf(s), actor: s.actor })), `${what}: timeline`);
  eq((await page.textContent('#outcome')).trim(), view.state.outcome.replace('_', ' '), `${what}: outcome badge`);
  if (view.graph) {
    // The highlighted path of the precondition graph is what was done so far.
    const hi = await page.$$eval('#pg-box .g-node.hi', (n) => n.map((x) => ({ unit: x.dataset.unit, level: Number(x.dataset.level) })));
    hi.sort((a, b) => a.level - b.level);
    const history = view.state.history;
    const exactBranch = view.graph.branches.findIndex((b, i) => view.matched.includes(i) && b.history.length === history.length);
    const expectedPath = history.length ? history : exactBranch >= 0 ? ['NULL'] : [];
    eq(hi.map((x) => x.unit), expectedPath, `${what}: highlighted branch of ${view.graph.id}`);
    const exact = await page.$$eval('#pg-box .g-node.exact', (n) => n.map((x) => x.dataset.unit));
    eq(exact.length, exactBranch >= 0 ? 1 : 0, `${what}: the matching branch's final state is marked`);
  }
  const states = await page.$$eval('#tg-box .g-node', (n) => Object.fromEntries(n.map((x) => [x.dataset.node, x.dataset.state])));
  for (const [node, state] of Object.entries(view.precedence_states)) {
    if (node === 'START' || node === 'END') continue;
    if (states[node] !== state) { eq(states[node], state, `${what}: task graph state of ${node}`); return view; }
  }
  passed++;
  return view;
}

// Records one step through the page, as the person would.
async function recordThroughPage(page, kind, stepText, useKeys) {
  if (kind === 'robot') return useKeys ? page.keyboard.press('r') : page.click('#btn-robot');
  if (kind === 'helper-same') return useKeys ? page.keyboard.press('h') : page.click('#btn-helper');
  const [, behavior, amount] = /^([^()]+)\(([^)]+)\)$/.exec(stepText);
  if (useKeys) await page.keyboard.press('o'); else await page.click('#btn-other');
  await page.waitForSelector('#other-dialog[open]');
  await page.selectOption('#other-behavior', behavior);
  await page.fill('#other-amount', amount);
  await page.click('#other-submit');
}

async function scenarioRun(context, expected, name) {
  console.log(`scenario ${name}`);
  const spec = expected.scenarios[name];
  const helperEvents = new Map(spec.helper.map((e) => { const [k, step] = e.split(':').map((x) => x.trim()); return [Number(k), step]; }));
  const outputs = spec.helper_outputs.map(stepsOf);
  const robotSteps = spec.helper_robot_steps.map(stepsOf);
  const server = await startServer(path.join(args.root, 'examples', 'thesis', name + '.yaml'));
  try {
    const task = await server.api('GET', '/api/task');
    const behaviors = task.behaviors;
    const page = await context.newPage();
    await page.setViewportSize({ width: 1280, height: 800 });
    const consoleErrors = [];
    page.on('pageerror', (e) => consoleErrors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
    await loadPage(page, server.url);
    const sid = new URL(page.url()).hash.slice(1);
    check(/^s\d+$/.test(sid), `the session id is kept in the URL fragment (${page.url()})`);
    eq((await page.textContent('#task-name')).trim(), task.task, 'the task name is shown');
    check(await page.getAttribute('#next-live', 'aria-live') === 'polite', 'the next step is an ARIA live region');
    let second = null;
    let candidates = outputs.map((_, i) => i);
    for (let count = 0; count < 40; count++) {
      let view = await checkPageAgrees(page, server, sid, behaviors, `${name} after ${count} steps`);
      if (!view.next.step) break;
      const nextText = stepTextOf(view.next.step);
      let kind = 'robot', stepText = nextText;
      if (helperEvents.has(count)) {
        stepText = helperEvents.get(count);
        kind = stepText === nextText ? 'helper-same' : 'helper-other';
      } else {
        // The robot's step shown must be the next step of a thesis sequence.
        candidates = candidates.filter((i) => outputs[i][count] === nextText);
        check(candidates.length > 0, `${name}: robot step ${count + 1} ${nextText} is the thesis's next step (${outputs.map((o) => o[count]).join(' or ')})`);
      }
      if (count === 2) {
        // Undo: a step recorded by mistake ("I did it") goes away again.
        await page.keyboard.press('h');
        await waitSteps(page, count + 1, 'after h');
        const tl = await timeline(page);
        eq(tl[tl.length - 1], { step: nextText, actor: 'helper' }, `${name}: "I did it" (key h) records the shown step as the helper's`);
        await page.keyboard.press('u');
        await waitSteps(page, count, 'after u');
        view = await checkPageAgrees(page, server, sid, behaviors, `${name}: undo restores`);
        eq(stepTextOf(view.next.step), nextText, `${name}: after undo the same next step`);
      }
      if (count === 3) {
        // A second page on the same session sees what the first records, live.
        second = await context.newPage();
        await loadPage(second, server.url.replace(/#.*$/, '') + '#' + sid);
        eq(await timeline(second), await timeline(page), 'a second page shows the same timeline');
        await second.waitForFunction(() => document.getElementById('live').textContent === 'live', null, { timeout: 10000 }).catch(() => {});
      }
      if (helperEvents.has(count)) candidates = candidates.filter((i) => outputs[i][count] === stepText);
      await recordThroughPage(page, kind, stepText, count % 2 === 1);
      await waitSteps(page, count + 1, `${name} step ${count + 1}`);
      const tl = await timeline(page);
      eq(tl[tl.length - 1], { step: stepText, actor: kind === 'robot' ? 'robot' : 'helper' }, `${name}: step ${count + 1} in the timeline`);
      if (second) {
        const live = await waitSteps(second, count + 1, 'the second page (live)');
        if (live) eq(await timeline(second), tl, `the second page shows step ${count + 1} live`);
      }
      if (count === 5) {
        // A reload keeps the session.
        await page.reload();
        await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 15000 });
        eq(new URL(page.url()).hash, '#' + sid, 'the reload keeps the session in the URL');
        eq((await timeline(page)).length, count + 1, 'the reload keeps the recorded steps');
      }
      if (count === 1) {
        await page.screenshot({ path: path.join(args.artifacts, `${name}-desktop-in-progress.png`), fullPage: true });
        await page.screenshot({ path: path.join(args.artifacts, `${name}-desktop-in-progress-top.png`) });
      }
      if (count === 4) {
        await page.setViewportSize({ width: 390, height: 844 });
        await page.screenshot({ path: path.join(args.artifacts, `${name}-phone-in-progress.png`) });
        await page.setViewportSize({ width: 1280, height: 800 });
      }
    }
    const final = await checkPageAgrees(page, server, sid, behaviors, `${name} at the end`);
    eq(final.state.outcome, spec.helper_outcome, `${name}: outcome`);
    const steps = final.state.steps.map(stepTextOf);
    check(outputs.some((o) => JSON.stringify(o) === JSON.stringify(steps)), `${name}: the whole run ${steps.join(' ')} is the thesis's helper run`);
    const robot = final.state.steps.filter((s) => s.actor === 'robot').map(stepTextOf);
    check(robotSteps.some((o) => JSON.stringify(o) === JSON.stringify(robot)), `${name}: the robot's steps are the thesis's`);
    eq((await page.textContent('#next-step')).trim(), 'Done — the task is complete', `${name}: the page says it is done`);
    check(await page.isDisabled('#btn-robot'), 'nothing to record once done');
    await page.screenshot({ path: path.join(args.artifacts, `${name}-desktop-done.png`), fullPage: true });

    // Variants: filtered through the API's filter, and a click shows the path.
    await page.fill('#variant-filter', 'CC(2) F(2)');
    const api = await server.api('GET', '/api/variants?offset=0&limit=20&filter=' + encodeURIComponent('CC(2) F(2)'));
    await page.waitForFunction((n) => document.querySelectorAll('#variants .variant-btn').length === n, api.items.length, { timeout: 5000 }).catch(() => {});
    const rows = await page.$$eval('#variants .variant-btn', (b) => b.map((x) => x.textContent));
    eq(rows.length, api.items.length, 'the filter shows the matching variants');
    check(rows.every((r) => r.includes('CC(2) F(2)')), 'every variant shown matches the filter');
    if (rows.length) {
      await page.click('#variants .variant-btn');
      const onPath = await page.$$eval('#tg-box .g-node.on-path', (n) => n.map((x) => x.dataset.node));
      const units = api.items[0].units;
      check(onPath.length >= units.length, `a click on a variant marks its path in the task graph (${onPath.join(' ')})`);
      check(await page.getAttribute('#variants .variant-btn', 'aria-pressed') === 'true', 'the selected variant is marked pressed');
      await page.click('#path-note button');
      eq(await page.$$eval('#tg-box .g-node.on-path', (n) => n.length), 0, '"Clear" removes the path');
    }
    await page.fill('#variant-filter', '');
    await page.waitForFunction((n) => document.querySelectorAll('#variants .variant-btn').length === n,
      Math.min(20, (await server.api('GET', '/api/variants?limit=20')).items.length), { timeout: 5000 }).catch(() => {});

    // A mistake: a new session, a step no demonstration begins with.
    await page.click('#new-session');
    await page.waitForFunction((old) => location.hash !== '#' + old && document.body.dataset.steps === '0', sid, { timeout: 10000 });
    const sid2 = new URL(page.url()).hash.slice(1);
    check(sid2 !== sid, `"New session" opens another session (${sid2})`);
    // (imitate: a behavior no demonstration begins with leaves them all).
    const firsts = new Set(outputs.map((o) => o[0].replace(/\(.*$/, '')));
    const oddBehavior = behaviors.find((b) => !firsts.has(b.id));
    const odd = `${oddBehavior.id}(${oddBehavior.amounts && oddBehavior.amounts.length ? oddBehavior.amounts[0] : 1})`;
    await recordThroughPage(page, 'helper-other', odd, true);
    await waitSteps(page, 1, 'after the odd step');
    const v2 = await viewOf(server, sid2);
    const mistakes = await page.$$eval('#check li.mistake', (l) => l.map((x) => x.textContent));
    eq(v2.check && v2.check.first_error, 1, `the API's check flags ${odd} at step 1`);
    check(mistakes.length > 0 && /^First mistake — Step 1: /.test(mistakes[0]) && mistakes[0].includes(oddBehavior.id),
      `a step that leaves the demonstrations is reported in words: ${mistakes[0]}`);
    check(await page.$eval('#timeline li[data-step]', (li) => li.classList.contains('flagged')), 'the step that broke it is marked in the timeline');
    await page.screenshot({ path: path.join(args.artifacts, `${name}-desktop-mistake.png`), fullPage: true });
    await page.screenshot({ path: path.join(args.artifacts, `${name}-desktop-mistake-top.png`), fullPage: true,
      clip: { x: 0, y: 0, width: 1280, height: 1000 } });
    await page.click('#btn-undo');
    await waitSteps(page, 0, 'after undoing the odd step');
    eq((await page.$$eval('#check li.mistake', (l) => l.length)), 0, 'undo clears the mistake');
    // The first session is still as it was.
    const back = await viewOf(server, sid);
    eq(back.state.steps.map(stepTextOf), steps, 'the other session is unchanged');

    // Phone size: the page fits its width.
    await loadPage(page, server.url.replace(/#.*$/, '') + '#' + sid);
    await page.setViewportSize({ width: 390, height: 844 });
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(overflow <= 1, `the page fits a phone's width (overflow ${overflow} px)`);
    await page.screenshot({ path: path.join(args.artifacts, `${name}-phone-done.png`), fullPage: true });
    await page.screenshot({ path: path.join(args.artifacts, `${name}-phone-top.png`) });
    eq(consoleErrors, [], 'no script error on the page');
    if (second) await second.close();
    await page.close();
  } finally {
    await server.stop();
  }
}

// The controls are real buttons in a sensible tab order, with a visible focus.
async function keyboardAndLayout(context) {
  console.log('keyboard and layout');
  const name = 'sim-1';
  const server = await startServer(path.join(args.root, 'examples', 'thesis', name + '.yaml'));
  try {
    const page = await context.newPage();
    await page.setViewportSize({ width: 390, height: 844 });
    await loadPage(page, server.url);
    const tags = await page.$$eval('#btn-robot, #btn-helper, #btn-other, #btn-undo', (b) => b.map((x) => x.tagName));
    eq(tags, ['BUTTON', 'BUTTON', 'BUTTON', 'BUTTON'], 'the four controls are buttons');
    const order = [];
    await page.focus('#new-mode');
    for (let i = 0; i < 4; i++) { await page.keyboard.press('Tab'); order.push(await page.evaluate(() => document.activeElement.id)); }
    // (undo is disabled before the first step, so it is skipped.)
    eq(order.slice(0, 3), ['btn-robot', 'btn-helper', 'btn-other'], 'Tab goes from the session controls to the buttons, in order');
    const outline = await page.evaluate(() => getComputedStyle(document.activeElement).outlineStyle);
    check(outline !== 'none', 'the focused button has a visible outline');
    const help = await page.textContent('#keys-help');
    check(['R', 'H', 'O', 'U'].every((k) => help.includes(k)), 'the shortcuts are written on the page');
    // The picker offers the catalogue only; Escape closes it. (Keys go to
    // the page when no text field has the focus.)
    await page.focus('#btn-robot');
    await page.keyboard.press('o');
    await page.waitForSelector('#other-dialog[open]');
    await page.selectOption('#other-behavior', 'E');
    await page.screenshot({ path: path.join(args.artifacts, `${name}-phone-picker.png`) });
    const options = await page.$$eval('#other-behavior option', (o) => o.map((x) => x.value));
    const task = await server.api('GET', '/api/task');
    eq(options, task.behaviors.map((b) => b.id), 'the picker lists the catalogue behaviors');
    await page.fill('#other-amount', 'two');
    await page.click('#other-submit');
    check(/amount/i.test(await page.textContent('#other-error')), 'a malformed amount is refused in the picker');
    eq((await viewOf(server, new URL(page.url()).hash.slice(1))).state.steps.length, 0, 'and nothing is recorded');
    await page.keyboard.press('Escape');
    check(!(await page.$('#other-dialog[open]')), 'Escape closes the picker');
    await page.screenshot({ path: path.join(args.artifacts, `${name}-phone-start.png`), fullPage: false });
    await page.close();
  } finally {
    await server.stop();
  }
}

// Generalize mode: a helper step out of order is a warning of the session and
// a broken constraint of the online check, both shown in words as it happens.
async function generalizeMistake(context) {
  console.log('generalize: a broken constraint');
  const server = await startServer(path.join(args.root, 'examples', 'thesis', 'sim-6.yaml'), ['--mode', 'generalize']);
  try {
    const page = await context.newPage();
    await page.setViewportSize({ width: 1280, height: 800 });
    await loadPage(page, server.url);
    const sid = new URL(page.url()).hash.slice(1);
    // sim-6 requires Sa before E (explain: "Sa always before E (3 of 3)").
    const task = await server.api('GET', '/api/task');
    const order = task.explain.precedence.find(([a, b]) => a === 'Sa' && b === 'E');
    check(!!order, 'sim-6 learns Sa before E');
    await recordThroughPage(page, 'helper-other', 'E(2)', false);
    await waitSteps(page, 1, 'after E(2)');
    const view = await viewOf(server, sid);
    const mistakes = await page.$$eval('#check li.mistake', (l) => l.map((x) => x.textContent));
    const warnings = await page.$$eval('#check li.warning', (l) => l.map((x) => x.textContent));
    check(view.check.broken.length > 0, 'the API reports a broken constraint');
    for (const b of view.check.broken) {
      check(mistakes.some((m) => m.includes(`Step ${b.step}: breaks ${b.constraint}`)), `the page names "${b.constraint}" broken at step ${b.step}`);
    }
    for (const w of view.state.warnings) check(warnings.some((x) => x.includes(w)), `the page shows the warning "${w}"`);
    eq((await timeline(page)).map((x) => x.actor), ['helper'], 'the helper step is in the timeline');
    await page.screenshot({ path: path.join(args.artifacts, 'sim-6-generalize-mistake.png'), fullPage: true });
    // The robot finishes; a helper's step after the end is still taken, with
    // its warning (generalize carries on), and the task stays done.
    let done = 1;
    while ((await viewOf(server, sid)).state.outcome === 'in_progress' && done < 40) {
      await recordThroughPage(page, 'robot', '', false);
      await waitSteps(page, ++done, `robot step ${done}`);
    }
    eq(await page.evaluate(() => document.body.dataset.outcome), 'done', 'the robot finishes after the helper');
    check(!(await page.isDisabled('#btn-other')), 'a helper step can be recorded after the end in generalize mode');
    await recordThroughPage(page, 'helper-other', 'V(1)', false);
    await waitSteps(page, done + 1, 'after V(1) at the end');
    const after = await viewOf(server, sid);
    eq(after.state.outcome, 'done', 'V(1) after the end leaves the task done');
    const last = after.state.warnings[after.state.warnings.length - 1] || '';
    check(/^helper step V\(1\) breaks /.test(last), `the API warns about V(1) after the end (${last})`);
    const shown = await page.$$eval('#check li.warning', (l) => l.map((x) => x.textContent));
    check(shown.some((x) => x.includes(last)), `the page shows the warning "${last}"`);
    await page.close();
  } finally {
    await server.stop();
  }
}

// Issue 34, item 6: tea in generalize mode, the helper removes the tea bag
// before the water is poured, the robot finishes. Done with mistakes is not
// the green "complete", and once done nothing of the task graph is allowed.
async function doneWithMistakes(context) {
  console.log('generalize: done with mistakes');
  const task = path.join(args.root, 'tests', 'data', 'tea.yaml');
  const server = await startServer(task, ['--mode', 'generalize']);
  try {
    const page = await context.newPage();
    await page.setViewportSize({ width: 1280, height: 800 });
    await loadPage(page, server.url);
    const sid = new URL(page.url()).hash.slice(1);
    let count = 0;
    for (const step of ['Bo(1)', 'T(1)', 'R(1)']) {
      await recordThroughPage(page, 'helper-other', step, false);
      await waitSteps(page, ++count, `after ${step}`);
    }
    while ((await viewOf(server, sid)).state.outcome === 'in_progress' && count < 40) {
      await recordThroughPage(page, 'robot', '', false);
      await waitSteps(page, ++count, `robot step ${count}`);
    }
    const view = await viewOf(server, sid);
    eq([view.state.outcome, view.status], ['done', 'done_with_mistakes'], 'the API: done, with mistakes');
    eq(await page.evaluate(() => document.body.dataset.status), 'done_with_mistakes', 'the page knows it is done with mistakes');
    const shown = (await page.textContent('#next-step')).trim();
    eq(shown, 'Done, with mistakes', 'the page does not say the task is complete');
    check(!(await page.$eval('#next-box', (b) => b.classList.contains('finished'))), 'the next box is not the green "finished" one');
    eq((await page.textContent('#outcome')).trim(), 'done, with mistakes', 'the outcome badge says done, with mistakes');
    check(await page.$eval('#outcome', (b) => getComputedStyle(b).backgroundColor) !==
      await page.evaluate(() => { const x = document.createElement('span'); x.className = 'badge done'; document.body.append(x);
        const c = getComputedStyle(x).backgroundColor; x.remove(); return c; }), 'the badge is not coloured as done');
    check((await page.textContent('#next-detail')).includes('step ' + view.check.first_error), 'the first mistake is named');
    const states = await page.$$eval('#tg-box .g-node', (n) => n.map((x) => x.dataset.state));
    check(states.length > 0 && !states.includes('allowed'), `after the end nothing is allowed now (${states.join(' ')})`);
    await page.screenshot({ path: path.join(args.artifacts, 'tea-done-with-mistakes.png'), fullPage: true });
    await page.close();
  } finally {
    await server.stop();
  }
}

// Ending a session (issue 35): the button asks first, the session leaves the
// server's list, and this page and a second one following it go on with
// another session.
async function endASession(context) {
  console.log('ending a session');
  const server = await startServer(path.join(args.root, 'examples', 'thesis', 'sim-1.yaml'));
  try {
    eq((await server.api('POST', '/api/sessions', {})).id, 's1', 'the session to end is s1');
    const other = await server.api('POST', '/api/sessions', {});
    const page = await context.newPage();
    await page.goto(server.url + '#s1');
    await page.waitForFunction(() => document.body.dataset.ready === 'true' && location.hash === '#s1', null, { timeout: 15000 });
    const second = await context.newPage();
    await loadPage(second, server.url + '#s1');
    let asked = '';
    page.once('dialog', (d) => { asked = d.message(); d.accept(); });
    await page.click('#end-session');
    await page.waitForFunction(() => location.hash !== '#s1', null, { timeout: 10000 });
    check(asked.includes('End session s1'), `the button asks first ("${asked}")`);
    const list = (await server.api('GET', '/api/sessions')).sessions.map((x) => x.id);
    eq(list, [other.id], 'the ended session leaves the list');
    eq(new URL(page.url()).hash, '#' + other.id, 'the page goes on with another session');
    await second.waitForFunction(() => location.hash !== '#s1', null, { timeout: 10000 });
    eq(new URL(second.url()).hash, '#' + other.id, 'a second page following it goes on too (event "ended")');
    eq(await page.$$eval('#session-picker option', (o) => o.map((x) => x.value)), [other.id], 'the picker no longer offers it');
    await second.close();
    await page.close();
  } finally {
    await server.stop();
  }
}

// Parameters and the world (issue 36): a session told its world through the
// API shows the next step with its arguments and the world; the helper says
// which toy they used (a select of the toys present), and the robot goes on
// with the toy left.
async function parametersAndWorld(context) {
  console.log('parameters: which toy');
  const server = await startServer(path.join(args.root, 'examples', 'future-work', 'toys-box-shelf.yaml'));
  try {
    const sid = (await server.api('POST', '/api/sessions', {})).id;
    const observed = await server.api('POST', `/api/sessions/${sid}/observe`, { world: '[banana frog box shelf]' });
    eq(Object.keys(observed.world || {}), ['banana', 'box', 'frog', 'shelf'], 'observe gives the world');
    const page = await context.newPage();
    await loadPage(page, server.url + '#' + sid);
    eq((await page.textContent('#world-line')).trim(), 'World: banana, box, frog, shelf', 'the page shows the world');
    await page.click('#btn-robot');
    if (!await waitSteps(page, 1, 'parameters: Open')) return;
    await page.waitForFunction(() => /^Put/.test(document.querySelector('#next-step').textContent), null, { timeout: 10000 });
    const next = (await viewOf(server, sid)).next.step;
    eq(Object.keys(next.arguments || {}), ['place', 'toy'], 'the next step has its arguments');
    check((await page.textContent('#next-step')).includes('toy ' + next.arguments.toy), 'the next step shows its toy');
    eq(await page.$$eval('#arg-toy option', (o) => o.map((x) => x.value)), ['banana', 'frog'], 'the toys present to choose from');
    eq(await page.inputValue('#arg-toy'), next.arguments.toy, 'the proposed toy is chosen');
    const other = next.arguments.toy === 'frog' ? 'banana' : 'frog';
    await page.selectOption('#arg-toy', other);
    await page.click('#btn-helper');
    if (!await waitSteps(page, 2, 'parameters: the helper\'s Put')) return;
    const view = await viewOf(server, sid);
    eq(view.state.steps[1].arguments, { place: next.arguments.place, toy: other }, 'the helper\'s toy is recorded');
    eq(view.next.step.arguments.toy, next.arguments.toy, 'the robot goes on with the toy left');
    eq((await page.$$eval('#timeline li[data-step]', (l) => l.map((x) => x.dataset.step)))[1],
       `Put(1, place=${next.arguments.place}, toy=${other})`, 'the timeline shows what the helper used');
    // The picker offers the same choices for the behavior picked.
    await page.click('#btn-other');
    await page.waitForSelector('#other-dialog[open]');
    eq(await page.inputValue('#other-behavior'), 'Put', 'the picker starts at the next step');
    eq(await page.$$eval('#other-arg-place option', (o) => o.map((x) => x.value)), ['box', 'shelf'], 'the places present to choose from');
    await page.selectOption('#other-arg-place', 'shelf');
    await page.click('#other-submit');
    if (!await waitSteps(page, 3, 'parameters: the picker\'s Put')) return;
    eq((await viewOf(server, sid)).state.steps[2].arguments, { place: 'shelf', toy: next.arguments.toy },
       'the picker records the objects chosen');
    await page.close();
  } finally {
    await server.stop();
  }
  // A toy outside what was learned ("blue or yellow") is a mistake in the check.
  const toy = await startServer(path.join(args.root, 'examples', 'future-work', 'blue-or-yellow-toy.yaml'));
  try {
    const sid = (await toy.api('POST', '/api/sessions', {})).id;
    await toy.api('POST', `/api/sessions/${sid}/record`, { step: 'Find(toy=red_toy)', actor: 'helper' });
    const page = await context.newPage();
    await page.goto(toy.url + '#' + sid);
    await page.waitForFunction(() => document.body.dataset.ready === 'true' && document.body.dataset.steps === '1', null, { timeout: 15000 });
    const said = await page.$$eval('#check li.mistake', (l) => l.map((x) => x.textContent));
    check(said.some((t) => t.includes("Step 1: Find's toy red_toy is not a toy that is blue or yellow")),
      `the check says the red toy is not one learned (${JSON.stringify(said)})`);
    await page.close();
  } finally {
    await toy.stop();
  }
}

// Asking the teacher (issue 31): robot-3's first question, "What must be
// done before CC?", answered through the panel (one toggle changed, Done);
// the server is told exactly the pressed behaviors, and this page and a
// second open page then show the next question.
async function askTheTeacher(context) {
  console.log('ask: the robot is not sure');
  const server = await startServer(path.join(args.root, 'examples', 'thesis', 'robot-3.yaml'));
  try {
    const page = await context.newPage();
    await page.setViewportSize({ width: 1280, height: 800 });
    await loadPage(page, server.url);
    const other = await context.newPage();
    await loadPage(other, server.url);
    const first = (await server.api('GET', '/api/questions')).questions;
    eq(await page.textContent('#ask-h'), 'The robot is not sure', 'the panel is titled');
    eq(await page.evaluate(() => document.body.dataset.question), first[0].text, 'the panel shows the top question');
    check((await page.textContent('#ask-text')).startsWith('What must be done before'), 'the question is in words');
    // Every other behavior is a toggle; the candidates at strength >= 1/2 start pressed.
    const task = await server.api('GET', '/api/task');
    const toggles = await page.$$eval('#ask-choices button', (b) => b.map((x) => ({ id: x.dataset.behavior, pressed: x.getAttribute('aria-pressed') })));
    eq(toggles.map((t) => t.id).sort(), task.behaviors.map((b) => b.id).filter((id) => id !== first[0].behavior).sort(), 'every other behavior is a toggle');
    const strong = first[0].candidates.filter((c) => c.strength >= 0.5).map((c) => c.behavior).sort();
    eq(toggles.filter((t) => t.pressed === 'true').map((t) => t.id).sort(), strong, 'the strong candidates start pressed');
    // Unpress one candidate, press F, Done.
    const dropped = strong[strong.length - 1];
    await page.click(`#ask-choices button[data-behavior="${dropped}"]`);
    await page.click('#ask-choices button[data-behavior="F"]');
    const told = strong.filter((id) => id !== dropped).concat(['F']).sort();
    await page.click('#ask-done');
    const next = first.find((q) => !(q.kind === 'preconditions' && q.behavior === first[0].behavior));
    try {
      await page.waitForFunction((t) => document.body.dataset.question !== t, first[0].text, { timeout: 15000 });
    } catch (e) { /* reported below */ }
    const after = await server.api('GET', '/api/questions');
    const toldNow = await server.api('GET', '/api/told');
    const toldEntry = toldNow.told.preconditions.find((p) => p.behavior === first[0].behavior);
    eq((toldEntry ? toldEntry.needs : []).slice().sort(), told, 'the server was told the pressed behaviors');
    check(!after.questions.some((q) => q.kind === 'preconditions' && q.behavior === first[0].behavior), 'the answered question is not asked again');
    eq(await page.evaluate(() => document.body.dataset.question), after.questions[0].text, 'the page shows the next question');
    check(!!next, 'robot-3 has a second question');
    // The page drew the new model's task graph (/api/task after the answer).
    const taskAfter = await server.api('GET', '/api/task');
    check(JSON.stringify(taskAfter.precedence) !== JSON.stringify(task.precedence), 'the answer changed the task graph');
    eq(await page.evaluate(() => JSON.stringify(window.preconApp.task.precedence)), JSON.stringify(taskAfter.precedence),
      'the page shows the new task graph');
    // The other page sees the new model on its next view.
    try {
      await other.waitForFunction((t) => document.body.dataset.question === t, after.questions[0].text, { timeout: 15000 });
    } catch (e) { /* reported below */ }
    eq(await other.evaluate(() => document.body.dataset.question), after.questions[0].text, 'a second open page shows the next question');
    eq(await other.evaluate(() => JSON.stringify(window.preconApp.task.precedence)), JSON.stringify(taskAfter.precedence),
      'a second open page shows the new task graph');
    if (after.questions[0].kind === 'required') {
      check(await page.isVisible('#ask-yes') && await page.isVisible('#ask-no') && await page.isVisible('#ask-skip'), 'a required question has Yes, No and Skip');
    }
    await page.click('#ask-skip');
    check(await page.evaluate(() => document.body.dataset.question) !== after.questions[0].text, 'Skip shows another question');
    await page.screenshot({ path: path.join(args.artifacts, 'robot-3-ask.png'), fullPage: true });
    await other.close();
    await page.close();
  } finally {
    await server.stop();
  }
}

// "Are Ha and Tu alternatives?" (the sandwich's filling): Skip up to it,
// Yes; the server is told the choice and does not ask it again.
async function askAlternatives(context) {
  console.log('ask: alternatives');
  const server = await startServer(path.join(args.root, 'tests', 'data', 'sandwich.yaml'));
  try {
    const page = await context.newPage();
    await loadPage(page, server.url);
    const asked = (await server.api('GET', '/api/questions')).questions;
    const at = asked.findIndex((q) => q.kind === 'alternatives');
    check(at >= 0, 'the sandwich asks whether Ha and Tu are alternatives');
    for (let i = 0; i < at; ++i) await page.click('#ask-skip');
    eq(await page.evaluate(() => document.body.dataset.question), 'Are Ha and Tu alternatives?', 'Skip leads to the alternatives question');
    check(await page.isVisible('#ask-yes') && await page.isVisible('#ask-no'), 'an alternatives question has Yes and No');
    await page.click('#ask-yes');
    try {
      await page.waitForFunction(() => document.body.dataset.question !== 'Are Ha and Tu alternatives?', null, { timeout: 15000 });
    } catch (e) { /* reported below */ }
    const told = await server.api('GET', '/api/told');
    eq(JSON.stringify(told.told.alternatives), JSON.stringify([['Ha', 'Tu']]), 'the server was told Ha and Tu are alternatives');
    const after = (await server.api('GET', '/api/questions')).questions;
    check(!after.some((q) => q.kind === 'alternatives'), 'the answered alternatives question is not asked again');
    await page.close();
  } finally {
    await server.stop();
  }
}

// "Would blue_ball do as Clean's toy?" (issue 36: a parameter whose category
// the demonstrations leave undetermined, blue or yellow toy or any toy):
// Yes, No and Skip. Yes tells the server the object fits, and the page
// shows the next question, which No answers; neither is asked again, and
// the other behavior's question stays. Skip moves on without telling.
async function askCategory(context) {
  console.log('ask: a parameter\'s category');
  const server = await startServer(path.join(args.root, 'examples', 'future-work', 'blue-or-yellow-toy.yaml'));
  try {
    const page = await context.newPage();
    await loadPage(page, server.url);
    const first = (await server.api('GET', '/api/questions')).questions;
    check(first.length >= 2 && first[0].kind === 'category' && first[1].kind === 'category',
      `the toys' first two questions are category questions (${first.map((q) => q.kind).join(' ')})`);
    eq(await page.evaluate(() => document.body.dataset.question), first[0].text, 'the panel shows the category question');
    const words = (await page.textContent('#ask-text')).trim();
    // The behavior by its name in words ("Clean up (Clean)'s toy").
    check(words.startsWith(`Would ${first[0].object} do as `) && words.includes(`(${first[0].behavior})'s ${first[0].parameter}?`),
      `the question is in words (${words})`);
    check(await page.isVisible('#ask-yes') && await page.isVisible('#ask-no') && await page.isVisible('#ask-skip'),
      'a category question has Yes, No and Skip');
    eq((await page.textContent('#ask-help')).trim(), `Yes: ${first[0].object} would do as its ${first[0].parameter}. No: it would not.`,
      'the help says what Yes and No mean');
    const answered = async (text) => {
      try {
        await page.waitForFunction((t) => document.body.dataset.question !== t, text, { timeout: 15000 });
      } catch (e) { /* reported below */ }
    };
    const toldOf = (told, key, parameter) => ((told[key] || []).find((e) => e.parameter === parameter) || { objects: [] }).objects;
    // Yes: the first object would do as that behavior's parameter.
    await page.click('#ask-yes');
    await answered(first[0].text);
    let told = (await server.api('GET', '/api/told')).told;
    const yesKey = `${first[0].behavior}.${first[0].parameter}`;
    eq(toldOf(told, 'fits', yesKey), [first[0].object], `Yes: the server was told ${first[0].object} fits ${yesKey}`);
    check(!('does_not_fit' in told), 'Yes tells nothing does not fit');
    eq((await page.textContent('#status')).trim(), `Thank you: the robot learned it again with your answer to "${first[0].text}"`,
      'the page says the answer was learned');
    let after = (await server.api('GET', '/api/questions')).questions;
    check(!after.some((q) => q.kind === 'category' && q.behavior === first[0].behavior && q.object === first[0].object),
      'the answered category question is not asked again');
    eq(await page.evaluate(() => document.body.dataset.question), after[0].text, 'the page shows the next question');
    // The answer is about one behavior's parameter: the other's question stays.
    check(after.some((q) => q.kind === 'category' && q.behavior === first[1].behavior),
      `${first[1].behavior}'s category question is still asked`);
    // No: the next one would not.
    await page.click('#ask-no');
    await answered(after[0].text);
    told = (await server.api('GET', '/api/told')).told;
    const noKey = `${after[0].behavior}.${after[0].parameter}`;
    eq(toldOf(told, 'does_not_fit', noKey), [after[0].object], `No: the server was told ${after[0].object} does not fit ${noKey}`);
    eq(toldOf(told, 'fits', yesKey), [first[0].object], 'the Yes before is still told');
    const last = (await server.api('GET', '/api/questions')).questions;
    const asked = (qs, q) => qs.some((x) => x.kind === 'category' && x.behavior === q.behavior && x.parameter === q.parameter && x.object === q.object);
    check(!asked(last, first[0]) && !asked(last, after[0]), 'neither answered category question is asked again');
    eq(await page.evaluate(() => document.body.dataset.question), last.length ? last[0].text : '', 'the page shows the question after');
    // Skip tells nothing.
    if (last.length > 1) {
      await page.click('#ask-skip');
      eq(await page.evaluate(() => document.body.dataset.question), last[1].text, 'Skip shows the question after it');
      eq((await server.api('GET', '/api/told')).told, told, 'Skip tells the server nothing');
    }
    await page.screenshot({ path: path.join(args.artifacts, 'toys-ask-category.png'), fullPage: true });
    await page.close();
  } finally {
    await server.stop();
  }
}

async function main() {
  const major = Number(process.versions.node.split('.')[0]);
  // playwright-core is pinned (package.json) at 1.61.1, its last release for
  // Node 18: Debian 12's nodejs. Later releases need Node 20.
  if (major < 18) { console.error(`browser_test: needs Node 18 or later (playwright-core 1.61), this is ${process.version}`); process.exit(1); }
  fs.mkdirSync(args.artifacts, { recursive: true });
  if (!fs.existsSync(args.chromium)) { console.error(`browser_test: no Chromium at ${args.chromium} (scripts/setup.sh test installs it)`); process.exit(1); }
  const { chromium } = await loadPlaywright();
  const expected = parseExpected(fs.readFileSync(path.join(args.root, 'tests', 'data', 'thesis_expected.yaml'), 'utf8'));
  const userData = fs.mkdtempSync(path.join(os.tmpdir(), 'precon-web-chromium-'));
  // A fresh profile (--user-data-dir, given by Playwright from userData).
  const context = await chromium.launchPersistentContext(userData, {
    executablePath: args.chromium, headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  // Nothing may leave 127.0.0.1: every request of every page is seen here,
  // and any other is aborted and fails the test.
  const outside = [];
  await context.route('**/*', (route) => {
    const u = new URL(route.request().url());
    if (u.protocol === 'http:' && u.hostname === '127.0.0.1') return route.continue();
    outside.push(route.request().url());
    return route.abort();
  });
  try {
    for (const p of context.pages()) await p.close();
    // --only ask (or end) runs that one alone (while working on it).
    if (!args.only) {
      await scenarioRun(context, expected, 'sim-4');
      await keyboardAndLayout(context);
      await generalizeMistake(context);
      await doneWithMistakes(context);
    }
    if (!args.only || args.only === 'ask') await askTheTeacher(context);
    if (!args.only || args.only === 'ask') await askAlternatives(context);
    if (!args.only || args.only === 'ask') await askCategory(context);
    if (!args.only || args.only === 'end') await endASession(context);
    if (!args.only || args.only === 'parameters') await parametersAndWorld(context);
  } catch (e) {
    check(false, 'the test ran to its end: ' + (e && e.stack || e));
  } finally {
    await context.close();
    fs.rmSync(userData, { recursive: true, force: true });
  }
  eq(outside, [], 'no request left 127.0.0.1');
  console.log(`screenshots in ${args.artifacts}`);
  if (failures.length) console.log('failed:\n  ' + failures.map((f) => f.split('\n')[0]).join('\n  '));
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
main();
