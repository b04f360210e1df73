// Drives replay.html in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core): the canvas draws, the slider and play move the robots,
// the layers and the hover work, and the page logs no errors. Also times a
// 20-robot, 3000-frame replay.
//
// usage: node test_replay.mjs FORMATION_CLI SOURCE_DIR WRITE_TEST_REPLAY
// Prints one line per check and a closing "N passed, M failed"; exits 1 on a failure.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

import { chromium } from 'playwright-core';

const [cli, sourceDir, writer] = process.argv.slice(2);
if (!cli || !sourceDir || !writer) {
  console.error('usage: node test_replay.mjs FORMATION_CLI SOURCE_DIR WRITE_TEST_REPLAY');
  process.exit(2);
}
const CHROMIUM = process.env.FORMATION_CHROMIUM || '/usr/bin/chromium';
const SCREENSHOT = '/tmp/replay_check.png';

let passed = 0;
let failed = 0;
function check(name, ok, detail = '') {
  if (ok) {
    passed++;
    console.log(`ok - ${name}${detail ? ` (${detail})` : ''}`);
  } else {
    failed++;
    console.log(`not ok - ${name}${detail ? `: ${detail}` : ''}`);
  }
}
function info(line) {
  console.log(`# ${line}`);
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-browser-'));

function writeReplay(name, ...args) {
  const out = path.join(work, name);
  execFileSync(writer, [out, ...args.map(String)], { stdio: ['ignore', 'pipe', 'inherit'] });
  return out;
}

// Attaches error collection to a page and opens a replay in it.
async function open(context, file) {
  const page = await context.newPage();
  const problems = [];
  page.on('console', (msg) => {
    // Chromium suggests willReadFrequently when this test reads pixels back;
    // that is about the test, not the page.
    if (msg.type() === 'warning' && /willReadFrequently/.test(msg.text())) return;
    if (msg.type() === 'error' || msg.type() === 'warning') problems.push(`console.${msg.type()}: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()}`));
  const requests = [];
  page.on('request', (req) => requests.push(req.url()));
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.replay && window.replay.ready === true, null, { timeout: 30000 });
  // Two animation frames, so whatever was scheduled has been drawn.
  await nextFrames(page);
  return { page, problems, requests };
}

function nextFrames(page) {
  return page.evaluate(
    () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(() => done()))),
  );
}

// Pixel statistics of the canvas: how many pixels are far from white or the
// grey outside the walls, and a hash that changes with any pixel.
function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let coloured = 0;
    let hash = 2166136261;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (Math.max(r, g, b) - Math.min(r, g, b) > 60) coloured++;
      if (i % 64 === 0) colours.add((r << 16) | (g << 8) | b);
      hash = Math.imul(hash ^ r ^ (g << 8) ^ (b << 16), 16777619);
    }
    return { width: c.width, height: c.height, coloured, distinct: colours.size, hash: hash >>> 0 };
  });
}


// Whether the 9 x 9 pixels round (x, y) are mostly red (the heading line
// across the disc is white).
function redAround(page, x, y) {
  return page.evaluate(([px, py]) => {
    const c = document.getElementById('view');
    const s = c.width / c.clientWidth;
    const d = c.getContext('2d').getImageData(Math.round(px * s) - 4, Math.round(py * s) - 4, 9, 9).data;
    let red = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > 170 && d[i + 1] < 90 && d[i + 2] < 90) red++;
    return red;
  }, [x, y]);
}
const dist = (a, b) => Math.hypot(a.x - b.x, a.y - b.y);

async function main() {
  const small = writeReplay('replay_small.html', 5, 30);
  const big = writeReplay('replay_20x3000.html', 20, 300);
  const smallText = fs.readFileSync(small, 'utf8');
  check('the replay names no network resource', !/https?:\/\/|<script src|<link /i.test(smallText));
  const bigSize = fs.statSync(big).size;
  check('20 robots x 3001 frames fit in 2 MB', bigSize <= 2000000, `${bigSize} bytes`);

  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
  });
  try {
    await smallChecks(context, small);
    await bigChecks(context, big, bigSize);
    await cliChecks(context);
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
}

async function smallChecks(context, file) {
  const { page, problems, requests } = await open(context, file);
  const hook = await page.evaluate(() => ({
    frameCount: window.replay.frameCount,
    robotCount: window.replay.robotCount,
    frame: window.replay.frame(),
    layers: window.replay.layers(),
  }));
  check('the hook reports 301 frames of 5 robots', hook.frameCount === 301 && hook.robotCount === 5,
    `${hook.frameCount} frames, ${hook.robotCount} robots`);
  check('it opens at frame 0', hook.frame === 0);

  const stats = await canvasStats(page);
  check('the canvas fills the window', stats.width === 1280 && stats.height === 800, `${stats.width} x ${stats.height}`);
  check('the canvas is drawn (robots, obstacles, goal)', stats.coloured > 500 && stats.distinct > 20,
    `${stats.coloured} coloured pixels, ${stats.distinct} distinct colours sampled`);

  const p0 = await page.evaluate(() => window.replay.robotScreenPosition(0));
  const red0 = await redAround(page, p0.x, p0.y);
  check('the leader is drawn red where the hook says', red0 >= 40,
    `${red0} of 81 pixels red round (${p0.x.toFixed(0)}, ${p0.y.toFixed(0)})`);

  // The slider, as a user moves it: a new value and an input event.
  await page.evaluate(() => {
    const s = document.getElementById('slider');
    s.value = '150';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await nextFrames(page);
  const afterSlider = await page.evaluate(() => ({
    frame: window.replay.frame(),
    pos: window.replay.robotScreenPosition(0),
    label: document.getElementById('time').textContent,
  }));
  check('the slider sets the frame', afterSlider.frame === 150, `frame ${afterSlider.frame}`);
  check('the slider moves the robots', dist(afterSlider.pos, p0) > 20, `${dist(afterSlider.pos, p0).toFixed(1)} px`);
  const red1 = await redAround(page, afterSlider.pos.x, afterSlider.pos.y);
  check('the leader is drawn at its new place', red1 >= 40, `${red1} of 81 pixels red`);
  check('and no longer at its old one', (await redAround(page, p0.x, p0.y)) === 0);
  check('the time is shown', /t = 15\.00 \/ 30\.00 s/.test(afterSlider.label), afterSlider.label);

  // Play, by the button; then pause by the space key.
  await page.click('#play');
  await page.waitForTimeout(700);
  const playing = await page.evaluate(() => ({ frame: window.replay.frame(), on: window.replay.isPlaying() }));
  check('play advances the frames', playing.on && playing.frame > 150, `frame ${playing.frame}`);
  await page.keyboard.press('Space');
  const paused = await page.evaluate(() => window.replay.frame());
  await page.waitForTimeout(300);
  const still = await page.evaluate(() => ({ frame: window.replay.frame(), on: window.replay.isPlaying() }));
  check('space pauses', !still.on && still.frame === paused, `frame ${paused} then ${still.frame}`);
  await page.selectOption('#speed', '16');
  await page.keyboard.press('Space');
  await page.waitForTimeout(600);
  const fast = await page.evaluate(() => window.replay.frame());
  check('16x plays faster', fast - still.frame > 40, `${fast - still.frame} frames in 0.6 s`);
  await page.keyboard.press('Space');
  await page.evaluate(() => window.replay.setFrame(100));
  await nextFrames(page);

  // Layers: each toggle changes pixels, and back.
  for (const layer of ['beams', 'trails', 'links']) {
    const before = await canvasStats(page);
    await page.click(`#${layer}`);
    await nextFrames(page);
    const after = await canvasStats(page);
    const layers = await page.evaluate(() => window.replay.layers());
    check(`toggling ${layer} changes the picture`, after.hash !== before.hash,
      `${layer} ${layers[layer] ? 'on' : 'off'}, ${before.coloured} -> ${after.coloured} coloured pixels`);
    await page.click(`#${layer}`);
    await nextFrames(page);
    const back = await canvasStats(page);
    check(`toggling ${layer} back restores it`, back.hash === before.hash);
  }

  // Hover over a robot: a tooltip with its name and state.
  const p1 = await page.evaluate(() => window.replay.robotScreenPosition(0));
  await page.mouse.move(p1.x, p1.y);
  await nextFrames(page);
  const tip = await page.evaluate(() => {
    const t = document.getElementById('tip');
    return { hidden: t.hidden, text: t.textContent };
  });
  check('hovering names the robot and its state',
    !tip.hidden && /leader/.test(tip.text) && /x\s*-?\d+\.\d{3}\s*m/.test(tip.text) && /v\s*0\.400\s*m\/s/.test(tip.text)
      && /rad\/s/.test(tip.text),
    tip.text.replace(/\s+/g, ' ').trim());

  await page.screenshot({ path: SCREENSHOT });
  info(`screenshot: ${SCREENSHOT}`);

  // Zoom about the mouse and pan by dragging.
  await page.mouse.move(640, 400);
  const beforeZoom = await page.evaluate(() => window.replay.robotScreenPosition(3));
  await page.mouse.wheel(0, -400);
  await nextFrames(page);
  const afterZoom = await page.evaluate(() => window.replay.robotScreenPosition(3));
  const grow = dist(afterZoom, { x: 640, y: 400 }) / dist(beforeZoom, { x: 640, y: 400 });
  check('the wheel zooms in about the mouse', grow > 1.3, `distances grew ${grow.toFixed(2)}x`);
  await page.mouse.move(600, 300);
  await page.mouse.down();
  await page.mouse.move(700, 350, { steps: 5 });
  await page.mouse.up();
  await nextFrames(page);
  const afterPan = await page.evaluate(() => window.replay.robotScreenPosition(3));
  check('dragging pans', Math.abs(afterPan.x - afterZoom.x - 100) < 1 && Math.abs(afterPan.y - afterZoom.y - 50) < 1,
    `moved (${(afterPan.x - afterZoom.x).toFixed(1)}, ${(afterPan.y - afterZoom.y).toFixed(1)})`);
  await page.click('#fit');
  await nextFrames(page);
  const fitted = await page.evaluate(() => window.replay.robotScreenPosition(3));
  check('fit restores the first view', dist(fitted, beforeZoom) < 1);

  const hookErrors = await page.evaluate(() => window.replay.errors.slice());
  const external = requests.filter((u) => !u.startsWith('file:') && !u.startsWith('data:'));
  check('the page logs no errors', problems.length === 0 && hookErrors.length === 0,
    [...problems, ...hookErrors].join('; '));
  check('the page makes no requests but its own file', external.length === 0 && requests.length === 1,
    requests.join(', '));
  await page.close();
}

async function bigChecks(context, file, size) {
  const { page, problems } = await open(context, file);
  const frames = await page.evaluate(() => window.replay.frameCount);
  check('the big replay keeps every frame', frames === 3001, `${frames} frames`);
  // Playback draws frame after frame (trails added incrementally); a zoom redraws everything.
  const perFrame = await page.evaluate(() => window.replay.timeDraw(300, 1000, true));
  const beamsOn = await page.evaluate(() => {
    window.replay.setLayer('beams', true);
    return window.replay.timeDraw(300, 1300, true);
  });
  // A zoom step by the wheel: the world redrawn, the trails moved and scaled.
  const zoom = await page.evaluate(() => {
    const c = document.getElementById('view');
    window.replay.setFrame(2999);
    let total = 0;
    for (let k = 0; k < 10; k++) {
      c.dispatchEvent(new WheelEvent('wheel', { deltaY: k % 2 ? 50 : -50, clientX: 640, clientY: 400, cancelable: true }));
      const t0 = performance.now();
      window.replay.setFrame(2999);
      c.getContext('2d').getImageData(0, 0, 1, 1);
      total += performance.now() - t0;
    }
    return total / 10;
  });
  // All 20 trails of 3000 frames drawn afresh, as once a zoom has settled.
  const full = await page.evaluate(() => {
    const c = document.getElementById('view');
    let total = 0;
    for (let k = 0; k < 5; k++) {
      window.replay.setLayer('trails', false);
      const t0 = performance.now();
      window.replay.setLayer('trails', true);
      c.getContext('2d').getImageData(0, 0, 1, 1);
      total += performance.now() - t0;
    }
    return total / 5;
  });
  // Real playback: animation frames counted over two seconds at 16x.
  const fps = await page.evaluate(() => new Promise((done) => {
    window.replay.setFrame(0);
    window.replay.setSpeed(16);
    window.replay.play();
    let n = 0;
    const t0 = performance.now();
    function count(now) {
      n++;
      if (now - t0 < 2000) requestAnimationFrame(count);
      else {
        window.replay.pause();
        done(n / ((now - t0) / 1000));
      }
    }
    requestAnimationFrame(count);
  }));
  info(`20 robots x 3001 frames: ${size} bytes; one frame drawn in ${perFrame.toFixed(2)} ms ` +
    `(${beamsOn.toFixed(2)} ms with beams), ${zoom.toFixed(2)} ms for a zoom step, ` +
    `${full.toFixed(2)} ms to redraw all trails; playback at ${fps.toFixed(0)} frames/s ` +
    '(headless Chromium, software rendering)');
  // The times are figures to read, not a pass mark: on a shared, loaded
  // machine a frame's time says more of the load than of the player.
  check('the big replay logs no errors', problems.length === 0, problems.join('; '));
  await page.close();
}

// The page `formation run --replay` writes must pass too.
async function cliChecks(context) {
  const out = path.join(work, 'cli-run');
  const scenario = path.join(sourceDir, 'scenarios', 'thesis', 'ch8-one-obstacle.yaml');
  try {
    execFileSync(cli, ['run', scenario, '--out', out, '--quiet', '--replay'], { stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (err) {
    check('formation run succeeds', false, String(err.stderr || err.message));
    return;
  }
  const file = path.join(out, 'replay.html');
  if (!fs.existsSync(file)) {
    check('formation run --replay writes replay.html', false, file);
    return;
  }
  const { page, problems } = await open(context, file);
  const stats = await canvasStats(page);
  const frames = await page.evaluate(() => window.replay.frameCount);
  check("the CLI's replay draws", stats.coloured > 200 && frames > 1, `${frames} frames`);
  check("the CLI's replay logs no errors", problems.length === 0, problems.join('; '));
  await page.close();
}

try {
  await main();
} catch (err) {
  check('the browser test ran to its end', false, err && err.stack ? err.stack : String(err));
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
