// Real-browser check of the report pages in headless Chromium (Debian's
// /usr/bin/chromium, driven by playwright-core). For every page given on the command
// line (an index.html with its report.md beside it) it asserts what a reviewer
// relies on, and fails with the list of what broke:
//  - no console error, page error or failed request;
//  - the body text is set in the intended sans-serif stack (not a default serif);
//  - at 1400 px and at 390 px nothing overflows the window horizontally except
//    inside a scroll container (`scrollWidth <= innerWidth`, and no element wider
//    than the window outside `.scroll`);
//  - every figure renders with non-zero size (with every <details> opened, as a
//    reader unfolds them), and every table figure shows both the computed and the
//    published markers;
//  - the smallest text of every inline SVG figure renders at >= 10 px at both
//    widths (a narrow screen scrolls a figure in its frame rather than shrink it);
//  - the page copied alone into an empty directory still shows every figure (it is
//    self-contained);
//  - report.md and index.html have the same headings in the same order.
// Screenshots of the first screen at both widths go to SHOTS (default target/).
//
// usage: node browser_check.mjs SHOTS PAGE.html [PAGE.html ...]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [shots, ...pages] = process.argv.slice(2);
if (!shots || pages.length === 0) {
  console.error('usage: node browser_check.mjs SHOTS PAGE.html [PAGE.html ...]');
  process.exit(2);
}
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'report-check-profile-'));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const problems = [];
const WIDTHS = [1400, 390];
const SERIF = /^\s*("?times|"?georgia|serif|"?liberation serif|"?dejavu serif|"?noto serif)/i;

// The headings of a Markdown file in order (ATX headings outside code fences),
// as plain text: markup and escapes removed.
function mdHeadings(md) {
  const out = [];
  let fence = false;
  for (const line of md.split('\n')) {
    if (/^\s*(```|~~~)/.test(line)) fence = !fence;
    const m = !fence && line.match(/^(#{1,6})\s+(.*?)\s*#*\s*$/);
    if (m) out.push(m[2].replace(/\\(.)/g, '$1').replace(/[*`]/g, '').replace(/\s+/g, ' ').trim());
  }
  return out;
}

// Figures on the page, with every <details> opened: size, the marker groups
// inside and the rendered size of their smallest text (px).
async function figures(page) {
  await page.$$eval('details', ds => ds.forEach(d => { d.open = true; }));
  // lazy images load once they are near the viewport: scroll through the page
  await page.evaluate(async () => {
    for (let y = 0; y < document.documentElement.scrollHeight; y += 800) { window.scrollTo(0, y); await new Promise(r => setTimeout(r, 20)); }
    window.scrollTo(0, 0);
  });
  await page.waitForLoadState('load');
  await page.evaluate(() => Promise.all([...document.images].map(i => i.complete ? 0 : new Promise(r => { i.onload = i.onerror = r; }))));
  return page.$$eval('figure svg, figure img, img', els => els.map(e => {
    const r = e.getBoundingClientRect();
    const fig = e.closest('figure');
    return {
      what: fig?.dataset.file || e.getAttribute('src') || e.getAttribute('aria-label') || e.tagName,
      kind: fig?.dataset.kind || '',
      img: e.tagName.toLowerCase() === 'img',
      ok: r.width > 0 && r.height > 0 && (e.tagName.toLowerCase() !== 'img' || (e.complete && e.naturalWidth > 0)),
      computed: e.querySelectorAll ? e.querySelectorAll('g.computed *').length : 0,
      reference: e.querySelectorAll ? e.querySelectorAll('g.reference *').length : 0,
      // inline SVG: smallest font-size attribute times the rendered scale; an <img>'s
      // text scales with its rendered width against its natural width
      src: e.tagName.toLowerCase() === 'img' ? e.getAttribute('src') : null,
      shown: r.width,
      font: (() => {
        if (e.tagName.toLowerCase() === 'img') return Infinity;
        const vb = e.viewBox && e.viewBox.baseVal && e.viewBox.baseVal.width ? e.viewBox.baseVal.width : parseFloat(e.getAttribute('width')) || r.width;
        const sizes = [...e.querySelectorAll('[font-size]')].map(t => parseFloat(t.getAttribute('font-size'))).filter(v => v > 0);
        return sizes.length ? Math.min(...sizes) * r.width / vb : Infinity;
      })(),
    };
  }));
}

// The smallest text of an SVG file shown by an <img> (rendered width `shown`), read
// from disk beside the page: smallest font-size times the rendered scale.
function imgFont(pageFile, src, shown) {
  const f = path.resolve(path.dirname(pageFile), src);
  if (!src || !fs.existsSync(f)) return Infinity;
  const svg = fs.readFileSync(f, 'utf8');
  const w = parseFloat((svg.match(/<svg[^>]*\swidth="([\d.]+)/) || [])[1]);
  const sizes = [...svg.matchAll(/font-size="([\d.]+)/g)].map(m => parseFloat(m[1])).filter(v => v > 0);
  return w > 0 && sizes.length ? Math.min(...sizes) * shown / w : Infinity;
}

async function open(url, width, label) {
  const page = await browser.newPage();
  await page.setViewportSize({ width, height: 900 });
  page.on('console', m => { if (m.type() === 'error') problems.push(`${label}: console error: ${m.text()}`); });
  page.on('pageerror', e => problems.push(`${label}: page error: ${e.message}`));
  page.on('requestfailed', r => problems.push(`${label}: request failed: ${r.url()} ${r.failure()?.errorText}`));
  await page.goto(url, { waitUntil: 'load' });
  return page;
}

for (const file of pages) {
  const name = path.basename(path.dirname(path.resolve(file)));
  const url = pathToFileURL(path.resolve(file)).href;
  let count = 0;
  for (const width of WIDTHS) {
    const label = `${file} @${width}px`;
    const page = await open(url, width, label);
    const font = await page.evaluate(() => getComputedStyle(document.body).fontFamily);
    if (SERIF.test(font) || !/sans-serif/.test(font)) problems.push(`${label}: body font is "${font}", not the sans-serif stack`);
    const figs = await figures(page);
    for (const f of figs) if (f.src) f.font = imgFont(file, f.src, f.shown);
    const overflow = await page.evaluate(() => {
      const w = window.innerWidth;
      const doc = document.documentElement.scrollWidth;
      const wide = [];
      for (const e of document.querySelectorAll('body *')) {
        if (e.closest('.scroll')) continue;
        const r = e.getBoundingClientRect();
        if (r.right > w + 1 && getComputedStyle(e).position !== 'fixed') wide.push(`${e.tagName.toLowerCase()}${e.id ? '#' + e.id : ''}${e.className && typeof e.className === 'string' ? '.' + e.className.split(' ')[0] : ''} (right edge ${Math.round(r.right)})`);
      }
      return { w, doc, wide: wide.slice(0, 5), n: wide.length };
    });
    if (overflow.doc > overflow.w) problems.push(`${label}: page scrolls sideways (scrollWidth ${overflow.doc} > innerWidth ${overflow.w})`);
    if (overflow.n) problems.push(`${label}: ${overflow.n} elements wider than the window outside a scroll container, e.g. ${overflow.wide.join(', ')}`);
    if (figs.length === 0) problems.push(`${label}: no figures on the page`);
    for (const f of figs) {
      if (!f.ok) problems.push(`${label}: figure ${f.what} does not render (zero size or not loaded)`);
      else if (f.font < 9.95) problems.push(`${label}: figure ${f.what}: smallest text renders at ${f.font.toFixed(1)} px (< 10 px)`);
      if (f.kind === 'table' && (f.computed === 0 || f.reference === 0))
        problems.push(`${label}: table figure ${f.what} lacks computed or published markers (${f.computed} / ${f.reference})`);
    }
    if (!figs.some(f => f.kind === 'table') && /<h2[^>]*>Table 1/.test(await page.content()))
      problems.push(`${label}: the paper tables' figures are not marked as table figures (no computed / published marker groups)`);
    count = figs.length;
    fs.mkdirSync(shots, { recursive: true });
    await page.screenshot({ path: path.join(shots, `${name}-${width}.png`) });
    // the first table, table figure and sweep figure of the page, as a reviewer sees them
    for (const [what, sel] of [['table', 'div.scroll:not(.plot-frame)'], ['table-figure', 'figure[data-kind="table"]'], ['sweep-figure', 'figure[data-kind="sweep"]'],
                               ['campbell-figure', 'figure[data-kind="campbell"]'], ['shape-figure', 'figure[data-kind="shape"]']]) {
      const el = await page.$(sel);
      if (el) await el.screenshot({ path: path.join(shots, `${name}-${what}-${width}.png`) });
    }
    await page.close();
  }
  // the page alone in an empty directory
  const alone = fs.mkdtempSync(path.join(os.tmpdir(), 'report-alone-'));
  fs.copyFileSync(file, path.join(alone, 'index.html'));
  {
    const label = `${file} copied alone`;
    const page = await open(pathToFileURL(path.join(alone, 'index.html')).href, 1400, label);
    const figs = await figures(page);
    const shown = figs.filter(f => f.ok).length;
    if (shown < count || count === 0) problems.push(`${label}: ${shown} of ${count} figures shown`);
    await page.close();
  }
  fs.rmSync(alone, { recursive: true, force: true });
  // the same headings in both formats
  const md = path.join(path.dirname(file), 'report.md');
  if (!fs.existsSync(md)) problems.push(`${file}: no report.md beside it`);
  else {
    const page = await open(url, 1400, `${file} headings`);
    const html = await page.$$eval('h1, h2, h3, h4, h5, h6', hs => hs.map(h => h.textContent.replace(/\s+/g, ' ').trim()));
    await page.close();
    const mdh = mdHeadings(fs.readFileSync(md, 'utf8'));
    const n = Math.max(html.length, mdh.length);
    for (let i = 0; i < n; i++) {
      if (html[i] !== mdh[i]) {
        problems.push(`${file}: heading ${i + 1} differs: index.html "${html[i] ?? '(none)'}" vs report.md "${mdh[i] ?? '(none)'}" (${html.length} vs ${mdh.length} headings)`);
        break;
      }
    }
  }
  console.log(`${file}: ${count} figures checked at ${WIDTHS.join(' and ')} px`);
}
await browser.close();
fs.rmSync(profile, { recursive: true, force: true });
if (problems.length) { console.error(problems.join('\n')); process.exit(1); }
console.log(`browser check passed; screenshots in ${shots}`);
