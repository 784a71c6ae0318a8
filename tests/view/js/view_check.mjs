// coflow view's page in Debian's headless Chromium during a lockstep flight (tests/view):
//   1. hostile requests and frames to the server are answered, counted, and it serves on;
//   2. the page loads and shows the scenario's agents before the run starts;
//   3. `coflow run` starts (the command after "--"); the DOM shows every agent flying;
//   4. HOLD is pressed: acknowledged, every agent's row shows "hold", the planner logs the
//      mission's sequence number; a screenshot is kept (the artifact);
//   5. GO is pressed: the planner logs it, and the flight ends at the goal.
// Usage: node view_check.mjs URL OUT_DIR AGENTS -- coflow run ... --out RUN_DIR ...
import { spawn } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import path from "node:path";
import puppeteer from "puppeteer-core";

const [url, outDir, agentsArg, dashdash, ...runCommand] = process.argv.slice(2);
if (!url || !outDir || !agentsArg || dashdash !== "--" || runCommand.length === 0) {
  console.error("usage: node view_check.mjs URL OUT_DIR AGENTS -- coflow run ...");
  process.exit(2);
}
const agents = Number(agentsArg);
const runDir = runCommand[runCommand.indexOf("--out") + 1];
const plannerLog = path.join(runDir, "logs", "coflow_planner.log");
fs.mkdirSync(outDir, { recursive: true });

function fail(why) {
  console.error("view_check: FAILED: " + why);
  process.exit(1);
}
const { hostname, port } = new URL(url);

// Raw bytes to the server; what it answers before it closes (or `ms` passes).
function exchange(bytes, ms = 5000) {
  return new Promise((resolve, reject) => {
    const s = net.connect(Number(port), hostname);
    const got = [];
    const timer = setTimeout(() => { s.destroy(); resolve(Buffer.concat(got)); }, ms);
    s.on("connect", () => s.write(bytes));
    s.on("data", (d) => got.push(d));
    s.on("close", () => { clearTimeout(timer); resolve(Buffer.concat(got)); });
    // A reset after the answer arrived still leaves the answer to judge.
    s.on("error", (e) => (got.length ? resolve(Buffer.concat(got)) : reject(e)));
  });
}

async function hostileInput() {
  let r = (await exchange("GARBAGE\r\n\r\n")).toString();
  if (!r.startsWith("HTTP/1.1 400")) fail("garbage request answered: " + r.slice(0, 40));
  r = (await exchange("GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n")).toString();
  if (!r.startsWith("HTTP/1.1 403")) fail("foreign Host answered: " + r.slice(0, 40));
  r = (await exchange("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nOrigin: http://evil.example\r\n" +
    "Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n" +
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n")).toString();
  if (!r.startsWith("HTTP/1.1 403")) fail("foreign Origin's upgrade answered: " + r.slice(0, 40));
  r = (await exchange("X".repeat(20000))).toString();
  if (!r.startsWith("HTTP/1.1 400")) fail("oversized request answered: " + r.slice(0, 40));
  // An upgrade, then an unmasked frame (a client's must be masked): a close frame, 1002.
  const upgraded = await exchange(Buffer.concat([
    Buffer.from("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n" +
      "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n"),
    Buffer.from([0x81, 0x02, 0x68, 0x69])]));
  const text = upgraded.toString("latin1");
  if (!text.startsWith("HTTP/1.1 101") || !text.includes("s3pPLMBiTxaQ9kYGzzhZRbK+xOo="))
    fail("upgrade not accepted: " + text.slice(0, 60));
  const closeAt = upgraded.indexOf(Buffer.from([0x88]));
  if (closeAt < 0 || upgraded.readUInt16BE(closeAt + 2) !== 1002) fail("no close 1002 after a bad frame");
  const state = JSON.parse((await exchange(`GET /state.json HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n`))
    .toString().split("\r\n\r\n")[1]);
  const c = state.counters;
  if (c.bad_requests < 4 || c.bad_frames < 1) fail("hostile input not counted: " + JSON.stringify(c));
  console.log("view_check: hostile input answered and counted " + JSON.stringify(c));
}

// A client frame, masked as RFC 6455 requires.
function masked(text) {
  const p = Buffer.from(text);
  const mask = Buffer.from([0x1f, 0x2e, 0x3d, 0x4c]);
  const head = p.length < 126 ? Buffer.from([0x81, 0x80 | p.length])
    : Buffer.from([0x81, 0x80 | 126, p.length >> 8, p.length & 0xff]);
  return Buffer.concat([head, mask, Buffer.from(p.map((b, i) => b ^ mask[i % 4]))]);
}

// The Foxglove channel: serverInfo and advertise, a subscription, one Message Data.
function foxglove() {
  return new Promise((resolve, reject) => {
    const s = net.connect(Number(port), hostname);
    let buf = Buffer.alloc(0);
    let upgraded = false;
    const texts = [];
    const timer = setTimeout(() => { s.destroy(); reject(new Error("no Foxglove message")); }, 20000);
    s.on("connect", () => s.write("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n" +
      "Connection: Upgrade\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n" +
      "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n"));
    s.on("data", (d) => {
      buf = Buffer.concat([buf, d]);
      if (!upgraded) {
        const end = buf.indexOf("\r\n\r\n");
        if (end < 0) return;
        const head = buf.subarray(0, end).toString();
        if (!head.startsWith("HTTP/1.1 101") || !head.includes("Sec-WebSocket-Protocol: foxglove.websocket.v1"))
          fail("Foxglove upgrade answered: " + head.slice(0, 60));
        upgraded = true;
        buf = buf.subarray(end + 4);
      }
      while (buf.length >= 2) {
        const op = buf[0] & 0x0f;
        let len = buf[1] & 0x7f;
        let at = 2;
        if (len === 126) { if (buf.length < 4) return; len = buf.readUInt16BE(2); at = 4; }
        else if (len === 127) { if (buf.length < 10) return; len = Number(buf.readBigUInt64BE(2)); at = 10; }
        if (buf.length < at + len) return;
        const payload = buf.subarray(at, at + len);
        buf = buf.subarray(at + len);
        if (op === 1) {
          texts.push(JSON.parse(payload.toString()));
          if (texts.length === 2)
            s.write(masked(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: 1 }] })));
        } else if (op === 2) {
          clearTimeout(timer);
          s.destroy();
          resolve({ texts, opcode: payload[0], sub: payload.readUInt32LE(1),
                    json: JSON.parse(payload.subarray(13).toString()) });
          return;
        }
      }
    });
    s.on("error", reject);
  });
}

async function foxgloveChannel() {
  const f = await foxglove();
  if (f.texts[0].op !== "serverInfo" || f.texts[1].op !== "advertise" ||
      f.texts[1].channels[0].topic !== "/coflow/view")
    fail("Foxglove preamble: " + JSON.stringify(f.texts).slice(0, 200));
  if (f.opcode !== 1 || f.sub !== 5 || f.json.type !== "state" || f.json.agents.length !== agents)
    fail("Foxglove message: " + JSON.stringify(f).slice(0, 200));
  console.log("view_check: Foxglove channel /coflow/view subscribed, a state received");
}

function untilLogged(pattern, timeoutMs) {
  const until = Date.now() + timeoutMs;
  return new Promise((resolve) => {
    const look = () => {
      const text = fs.existsSync(plannerLog) ? fs.readFileSync(plannerLog, "utf8") : "";
      const line = text.split("\n").find((l) => l.includes(pattern));
      if (line) return resolve(line);
      if (Date.now() > until) return resolve(null);
      setTimeout(look, 100);
    };
    look();
  });
}

async function press(page, name, count) {
  await page.click("#" + name);
  await page.waitForFunction((n) => window.coflowView.acks.length >= n, { timeout: 20000 }, count);
  const ack = await page.evaluate(() => window.coflowView.acks[window.coflowView.acks.length - 1]);
  if (ack.command !== name || !ack.ok) fail(name + " not sent: " + JSON.stringify(ack));
  // The planner and every agent read missions.
  if (ack.readers < agents + 1) fail(name + " reached " + ack.readers + " readers, not " + (agents + 1));
  return ack;
}

// Every agent row shows `mode` (the DOM's data-mode, which the page sets with the text).
function allRows(page, mode, timeout) {
  return page.waitForFunction((n, m) => {
    const rows = [...document.querySelectorAll("#agents tr")];
    return rows.length === n && rows.every((r) => r.dataset.mode === m &&
      r.querySelector(".mode").textContent === m);
  }, { timeout }, agents, mode);
}

await hostileInput();
await foxgloveChannel();
const browser = await puppeteer.launch({
  executablePath: process.env.COFLOW_CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--no-proxy-server",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-default-apps", "--disable-dev-shm-usage"],
});
let run = null;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 820 });
  const consoleErrors = [];
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction((n) => window.coflowView.connected &&
    document.querySelectorAll("#agents tr").length === n, { timeout: 30000 }, agents);
  console.log("view_check: page connected, " + agents + " agents listed before the run");

  run = spawn(runCommand[0], runCommand.slice(1), { stdio: ["ignore", "pipe", "inherit"] });
  const runOut = [];
  run.stdout.on("data", (d) => runOut.push(d));
  const runEnd = new Promise((resolve) => run.on("exit", (code) => resolve(code)));

  await allRows(page, "flying", 90000);
  console.log("view_check: every agent flying on the page");

  const hold = await press(page, "hold", 1);
  await allRows(page, "hold", 60000);
  const held = await untilLogged(`mission seq=${hold.seq} command=1`, 60000);
  if (!held) fail(`the planner did not log mission seq=${hold.seq} command=1 (${plannerLog})`);
  console.log("view_check: HOLD reached the planner: " + held.trim());
  // A moment of holding on the plots: wait for a few more frames (by count, not by time).
  const frames = await page.evaluate(() => window.coflowView.frames);
  await page.waitForFunction((f) => window.coflowView.frames >= f + 10, { timeout: 30000 }, frames);
  await page.screenshot({ path: path.join(outDir, "view_hold.png") });
  fs.writeFileSync(path.join(outDir, "dom_hold.txt"),
    await page.evaluate(() => document.querySelector("main").innerText));

  const go = await press(page, "go", 2);
  const released = await untilLogged(`mission seq=${go.seq} command=0`, 60000);
  if (!released) fail(`the planner did not log mission seq=${go.seq} command=0`);
  console.log("view_check: GO reached the planner: " + released.trim());
  const code = await runEnd;
  run = null;
  const summary = JSON.parse(fs.readFileSync(path.join(runDir, "summary.json"), "utf8"));
  if (code !== 0 || !summary.reached) fail(`the flight did not arrive (exit ${code}, reached ${summary.reached})`);
  await page.waitForFunction(() => window.coflowView.last.planner.status === "arrived", { timeout: 30000 })
    .catch(() => {});
  await page.screenshot({ path: path.join(outDir, "view_end.png") });
  const lat = await page.evaluate(() => window.coflowView.latencies_ms);
  const sorted = [...lat].sort((a, b) => a - b);
  const q = (p) => sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : null;
  fs.writeFileSync(path.join(outDir, "latency.json"), JSON.stringify(
    { frames: lat.length, p50_ms: q(0.5), p99_ms: q(0.99), max_ms: sorted[sorted.length - 1] }, null, 1));
  if (consoleErrors.length) fail("the page threw: " + consoleErrors.join("; "));
  console.log(`view_check: passed (${lat.length} frames; screenshots in ${outDir})`);
} finally {
  if (run) run.kill("SIGTERM");
  await browser.close();
}
