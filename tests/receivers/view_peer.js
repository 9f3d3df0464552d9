// Headless Chromium (Debian's, driven by playwright-core from npm) on usolver-view's page: waits
// until the page has drawn MIN_FRAMES updates, prints what it holds (#usolver-status's data and
// window.usolverView.subjects: each subject's frame number and joint positions) as one JSON line,
// and saves a screenshot.   node view_peer.js NODE_MODULES URL MIN_FRAMES SCREENSHOT.png
'use strict';
const [modules, url, minFrames, screenshot] = process.argv.slice(2);
const { chromium } = require(require('path').join(modules, 'playwright-core'));
(async () => {
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction((n) => Number(document.getElementById('usolver-status').dataset.frames) >= n, Number(minFrames),
    { timeout: 30000 });
  const state = await page.evaluate(() => {
    const s = document.getElementById('usolver-status').dataset;
    const subjects = {};
    for (const [name, v] of Object.entries(window.usolverView.subjects)) subjects[name] = { frame: v.frame, joints: v.joints, markers: v.markers.length };
    return { frames: Number(s.frames), subjects_drawn: Number(s.subjects), joints_drawn: Number(s.joints), subjects,
             table: document.getElementById('subjects').innerText };
  });
  await page.screenshot({ path: screenshot });
  console.log(JSON.stringify({ ...state, errors }));
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
