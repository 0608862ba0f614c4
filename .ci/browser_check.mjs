// Renders report/index.html in headless Chromium (Debian's /usr/bin/chromium) with
// playwright-core, saves a screenshot under target/, and fails on any console error,
// failed request or figure that did not load.
import { chromium } from 'playwright-core';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const root = process.argv[2];
const page_url = pathToFileURL(path.join(root, 'report', 'index.html')).href;
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const problems = [];
const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
page.on('console', m => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
page.on('pageerror', e => problems.push(`page error: ${e.message}`));
page.on('requestfailed', r => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
await page.goto(page_url, { waitUntil: 'load' });
const images = await page.$$eval('img', imgs => imgs.map(i => ({ src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })));
for (const i of images) if (!i.ok) problems.push(`figure did not load: ${i.src}`);
if (images.length === 0) problems.push('no figures on the page');
const shot = path.join(root, 'target', 'report-screenshot.png');
await page.screenshot({ path: shot, fullPage: true });
await browser.close();
if (problems.length) { console.error(problems.join('\n')); process.exit(1); }
console.log(`browser check: ${images.length} figures loaded, no console errors; screenshot ${shot}`);
