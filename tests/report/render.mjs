// Opens workcell's HTML reports in headless Chromium (Debian's chromium, driven by puppeteer-core
// from web/), offline: fails on any console error, page error or request for another file, and on
// any interactive plot whose canvas stayed blank; saves a PNG screenshot of each page.
// Usage: node render.mjs SCREENSHOT_DIR REPORT.html...
import path from 'node:path';
import {createRequire} from 'node:module';
import {fileURLToPath, pathToFileURL} from 'node:url';

const require = createRequire(path.join(path.dirname(fileURLToPath(import.meta.url)), '../../web/'));
const puppeteer = require('puppeteer-core');

const [shotDir, ...pages] = process.argv.slice(2);
if (!shotDir || pages.length === 0) {
  console.error('usage: node render.mjs SCREENSHOT_DIR REPORT.html...');
  process.exit(2);
}
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-extensions'],
});
let failures = 0;
for (const file of pages) {
  const url = pathToFileURL(path.resolve(file)).href;
  const problems = [];
  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 900});
  await page.setOfflineMode(true);
  await page.setRequestInterception(true);
  page.on('request', r => {
    if (r.url() === url) return r.continue();
    problems.push(`requested ${r.url()}`);
    r.abort();
  });
  page.on('console', m => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', e => problems.push(`page error: ${e.message}`));
  await page.goto(url, {waitUntil: 'load'});
  // Every figure.plot holds one uPlot canvas; count its drawn (non-transparent) pixels.
  const plots = await page.evaluate(() => Array.from(document.querySelectorAll('figure.plot'), fig => {
    const title = JSON.parse(fig.querySelector('script.plot-data').textContent).title;
    const canvas = fig.querySelector('.chart canvas');
    if (!canvas) return {title, drawn: 0};
    const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let drawn = 0;
    for (let i = 3; i < data.length; i += 4) if (data[i] !== 0) drawn++;
    return {title, drawn};
  }));
  const marked = await page.evaluate(() => document.body.dataset.plots);
  // The page's plot script marks the body when it has run (appendix I's page has no figure).
  if (marked !== String(plots.length)) problems.push(`the plot script drew ${marked} of ${plots.length} plots`);
  // Axes and grid alone draw a few thousand pixels; the data lines add more.
  for (const p of plots) if (p.drawn < 2000) problems.push(`plot "${p.title}" is blank (${p.drawn} pixels drawn)`);
  const shot = path.join(shotDir, path.basename(path.dirname(path.resolve(file))) + '.png');
  await page.screenshot({path: shot, fullPage: true});
  console.log(`${file}: ${plots.length} plots, ${problems.length} problems; screenshot ${shot}`);
  for (const p of problems) console.log(`  ${p}`);
  if (problems.length) failures++;
  await page.close();
}
await browser.close();
console.log(`${pages.length - failures} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
