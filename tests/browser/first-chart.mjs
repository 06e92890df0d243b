// A measurement, not a test (`make bench-first-chart`): in headless Chromium against the
// production build, the time from navigation to the first chart drawn with the shipped
// reference curves, over five fresh page loads.
import { serve, browser } from './harness.mjs';

const server = await serve();
const chrome = await browser();
try {
  const times = [];
  for (let k = 0; k < 5; k++) {
    const ctx = await chrome.newContext({ viewport: { width: 1400, height: 1000 } });
    const page = await ctx.newPage();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__playground.firstChartMs, null, { timeout: 60000 });
    times.push(await page.evaluate(() => window.__playground.firstChartMs));
    await ctx.close();
  }
  times.sort((a, b) => a - b);
  console.log(JSON.stringify({ first_chart_ms: times.map((t) => Math.round(t)), median_ms: Math.round(times[2]) }));
} finally {
  await chrome.close();
  server.stop();
}
