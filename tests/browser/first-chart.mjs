// A measurement, not a test (`make bench-first-chart`): in headless Chromium against the
// production build, the time from navigation to the first chart drawn with the shipped
// reference curves, and to the map panel drawn (issue 30: within the first chart + 100 ms), over
// five fresh page loads.
import { serve, browser } from './harness.mjs';

const server = await serve();
const chrome = await browser();
try {
  const times = [];
  const maps = [];
  for (let k = 0; k < 5; k++) {
    const ctx = await chrome.newContext({ viewport: { width: 1400, height: 1000 } });
    const page = await ctx.newPage();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__playground.firstChartMs, null, { timeout: 60000 });
    times.push(await page.evaluate(() => window.__playground.firstChartMs));
    await page.waitForFunction(() => window.__playground.mapMs, null, { timeout: 60000 });
    maps.push(await page.evaluate(() => window.__playground.mapMs));
    await ctx.close();
  }
  times.sort((a, b) => a - b);
  maps.sort((a, b) => a - b);
  console.log(JSON.stringify({
    first_chart_ms: times.map((t) => Math.round(t)),
    median_ms: Math.round(times[2]),
    map_panel_ms: maps.map((t) => Math.round(t)),
    map_median_ms: Math.round(maps[2]),
  }));
} finally {
  await chrome.close();
  server.stop();
}
