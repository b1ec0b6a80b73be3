// Saves a screenshot of a viewer page, for the docs:
//   node web/scripts/screenshot.mjs URL OUT.png [WAIT_FOR_LOADED=final]
// Waits until the page marks itself loaded (document.body.dataset.loaded), as the browser
// tests do, with Debian's chromium driven by playwright-core (web/package.json).
import { chromium } from 'playwright-core';

const [url, out, loaded = 'final'] = process.argv.slice(2);
if (!url || !out) {
  console.error('usage: node web/scripts/screenshot.mjs URL OUT.png [loaded-state]');
  process.exit(2);
}
const browser = await chromium.launch({
  executablePath: process.env.UAVRECON_CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  page.setDefaultNavigationTimeout(180000);
  await page.goto(url);
  await page.waitForFunction((state) => document.body.dataset.loaded === state, loaded, { timeout: 180000 });
  await page.waitForTimeout(1000);
  await page.screenshot({ path: out });
  console.error(`saved ${out}`);
} finally {
  await browser.close();
}
