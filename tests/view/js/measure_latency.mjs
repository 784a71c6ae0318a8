// coflow view's latency from a sample to the page (docs/view.md), off the test path: the
// page in headless Chromium during one flight (the command after "--"); each frame with a
// newer sample than the one before counts: its newest sample's DDS source timestamp
// against the page's clock at receipt (one host, one CLOCK_REALTIME).
// Usage: node measure_latency.mjs URL -- coflow run ...   (prints one JSON object)
import { spawn } from "node:child_process";
import puppeteer from "puppeteer-core";

const [url, dashdash, ...runCommand] = process.argv.slice(2);
if (!url || dashdash !== "--" || runCommand.length === 0) {
  console.error("usage: node measure_latency.mjs URL -- coflow run ...");
  process.exit(2);
}
const browser = await puppeteer.launch({
  executablePath: process.env.COFLOW_CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--no-proxy-server",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 820 });
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => window.coflowView.connected, { timeout: 30000 });
  const run = spawn(runCommand[0], runCommand.slice(1), { stdio: ["ignore", "ignore", "inherit"] });
  const code = await new Promise((resolve) => run.on("exit", resolve));
  const got = await page.evaluate(() => ({
    total: window.coflowView.latencies_ms,
    at_server: window.coflowView.at_server_ms,
    transit: window.coflowView.transit_ms,
    oldest: window.coflowView.waited_ms,
    frames: window.coflowView.frames,
  }));
  const stats = (v) => {
    const s = [...v].sort((a, b) => a - b);
    const q = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))];
    return { n: s.length, p50_ms: q(0.5), p90_ms: q(0.9), p99_ms: q(0.99), max_ms: s[s.length - 1] };
  };
  console.log(JSON.stringify({ run_exit: code, frames: got.frames, sample_to_page: stats(got.total),
    sample_age_when_sent: stats(got.at_server), server_to_page: stats(got.transit),
    oldest_new_sample_to_page: stats(got.oldest) }, null, 1));
} finally {
  await browser.close();
}
