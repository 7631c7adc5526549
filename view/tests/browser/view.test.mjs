// stp view in a real browser (Debian's Chromium, driven by playwright-core): the page against a
// live embedded match with two teams, against a recorded match, and against a made-up game of
// twelve robots and 500 shapes for its frame rate. Run by `make test` after `cargo test`, which
// builds target/debug/stp and the synthetic_log example; screenshots go to target/view-*.png
// and the measured speed to target/view-speed.json (docs/measurements.md).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { mkdtempSync, writeFileSync, readFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const root = fileURLToPath(new URL("../../..", import.meta.url));
const target = join(root, "target");
const stpBin = process.env.STP_BIN || join(target, "debug", "stp");
const synthetic = join(target, "debug", "examples", "synthetic_log");
const chromiumPath = process.env.CHROMIUM || "/usr/bin/chromium";
const work = mkdtempSync(join(tmpdir(), "stp-view-"));
const children = [];

after(() => {
  for (const c of children) if (c.exitCode === null) c.kill("SIGKILL");
});

/** Runs a command to its end; rejects on a non-zero exit, with its stderr. */
function run(cmd, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(cmd, args, { cwd: root, stdio: ["ignore", "pipe", "pipe"] });
    let err = "";
    child.stderr.on("data", (d) => { err += d; });
    child.on("exit", (code) => (code === 0 ? resolve() : reject(new Error(`${cmd} ${args.join(" ")}: exit ${code}\n${err}`))));
  });
}

/** Starts a server that prints "stp view: http://ADDR/"; resolves with the child and its URL. */
function serve(args) {
  return new Promise((resolve, reject) => {
    const child = spawn(stpBin, args, { cwd: root, stdio: ["ignore", "pipe", "pipe"] });
    children.push(child);
    let seen = "";
    const look = (data) => {
      seen += data;
      // The whole line: output comes in pieces, and a piece can end inside the address
      // ("http://127.0.0.1" before ":43253/"), which made the page open a port-less URL.
      const m = seen.match(/stp view: (http:\/\/\S+)\r?\n/);
      if (m) resolve({ child, url: m[1] });
    };
    child.stdout.on("data", look);
    child.stderr.on("data", look);
    child.on("exit", (code) => reject(new Error(`stp ${args.join(" ")} ended (${code}) before serving:\n${seen}`)));
    // unref: a pending timer must not keep the test process alive once the server answered.
    setTimeout(() => reject(new Error(`no address from stp ${args.join(" ")} in 60 s:\n${seen}`)), 60000).unref();
  });
}

async function browser() {
  return chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
}

/** Serves `args`, opens the page in a fresh browser, runs `body(page, server)`; closes both. */
async function withPage(args, body) {
  const server = await serve(args);
  const b = await browser();
  try {
    const page = await b.newPage({ viewport: { width: 1400, height: 800 } });
    await page.goto(server.url);
    await body(page, server);
  } finally {
    await b.close();
    server.child.kill("SIGKILL");
  }
}

const field = (page, name) => page.$eval("#field", (el, n) => el.dataset[n], name);
const number = async (page, name) => Number(await field(page, name));

/** Waits until `check(value of data-NAME)` holds. */
async function until(page, name, check, what, seconds = 30) {
  const deadline = Date.now() + seconds * 1000;
  let value;
  while (Date.now() < deadline) {
    value = await field(page, name);
    if (check(value)) return value;
    await page.waitForTimeout(50);
  }
  assert.fail(`${what}: data-${name} is ${value} after ${seconds} s`);
}

/** Seconds of CPU a process has used (utime + stime from /proc). */
function cpuSeconds(pid) {
  const fields = readFileSync(`/proc/${pid}/stat`, "utf8").split(") ")[1].split(" ");
  return (Number(fields[11]) + Number(fields[12])) / 100;
}

const speed = {};

test("a live match: both teams drawn, frames advance, the play's shapes appear", async () => {
  await withPage(["match", "--minutes", "2", "--view", "0", "--speed", "2", "--seed", "3"], async (page) => {
    await until(page, "connected", (v) => v === "true", "connected");
    await until(page, "robots", (v) => Number(v) === 12, "twelve robots");
    const first = await number(page, "frame");
    await page.waitForTimeout(500);
    const later = await number(page, "frame");
    assert.ok(later > first, `frames advance: ${first} then ${later}`);
    // offense.lua draws the supporter's line and the waiter's spot on layer "play".
    const deadline = Date.now() + 45000;
    let layers = {};
    while (Date.now() < deadline) {
      layers = await page.evaluate(() => window.stpView.drawnByLayer());
      if ((layers.play || 0) >= 2) break;
      await page.waitForTimeout(100);
    }
    assert.ok((layers.play || 0) >= 2, `shapes of the play drawn: ${JSON.stringify(layers)}`);
    assert.ok((layers.plan || 0) > 0, `the move skills' plans drawn: ${JSON.stringify(layers)}`);
    // Switching a layer off stops drawing it.
    await page.click('input[data-layer="play"]');
    await page.waitForTimeout(200);
    layers = await page.evaluate(() => window.stpView.drawnByLayer());
    assert.equal(layers.play || 0, 0);
    await page.click('input[data-layer="play"]');
    await page.waitForTimeout(200);
    await page.screenshot({ path: join(target, "view-live.png") });
  });
});

test("a simulator with --view-control: a robot dragged is placed there, its move plotted, pause and resume", async () => {
  await withPage(["sim", "--url", "memq://", "--view", "0", "--view-control", "--seconds", "120"], async (page) => {
    await until(page, "robots", (v) => Number(v) === 12, "twelve robots");
    const robot = await page.evaluate(() => window.stpView.robot("blue", 4));
    assert.ok(robot, "blue 4 drawn");
    const to = await page.evaluate(() => window.stpView.pageOf(1.25, -2.0));
    await page.mouse.move(robot.pageX, robot.pageY);
    await page.mouse.down();
    await page.mouse.move((robot.pageX + to.pageX) / 2, (robot.pageY + to.pageY) / 2);
    await page.mouse.move(to.pageX, to.pageY);
    await page.mouse.up();
    // Clicking it selected it; the simulator placed it where it was dropped.
    assert.deepEqual(await page.evaluate(() => window.stpView.selected()), { team: "blue", id: 4 });
    const deadline = Date.now() + 10000;
    let placed = null;
    while (Date.now() < deadline) {
      placed = await page.evaluate(() => window.stpView.robot("blue", 4));
      if (Math.hypot(placed.x - 1.25, placed.y + 2.0) < 0.05) break;
      await page.waitForTimeout(50);
    }
    assert.ok(Math.hypot(placed.x - 1.25, placed.y + 2.0) < 0.05, `placed at ${placed.x}, ${placed.y}`);
    // The plot collects the selected robot's samples, one a frame.
    const before = await page.evaluate(() => window.stpView.plotSamples());
    await page.waitForTimeout(500);
    const after = await page.evaluate(() => window.stpView.plotSamples());
    assert.ok(after > before, `plot samples ${before} then ${after}`);
    await page.screenshot({ path: join(target, "view-control.png") });
    // Pause stops the simulator (no more frames), resume starts it again.
    await page.click("#sim-pause");
    let still = false;
    for (let tries = 0; tries < 20 && !still; tries++) {
      const a = await number(page, "frame");
      await page.waitForTimeout(300);
      still = (await number(page, "frame")) === a;
    }
    assert.ok(still, "the paused simulator sends no new frames");
    const paused = await number(page, "frame");
    await page.click("#sim-resume");
    await until(page, "frame", (v) => Number(v) > paused, "frames again after resume", 10);
  });
});

test("a recorded match: a seek to the goal's bookmark lands on it, a step moves one frame", async () => {
  const log = join(work, "match.lcm");
  await run(stpBin, ["match", "--minutes", "1", "--robots", "6,0", "--seed", "2", "--record", log]);
  assert.ok(existsSync(log));
  await withPage(["view", "--log", log, "--port", "0"], async (page, { child, url }) => {
    await until(page, "index", (v) => Number(v) >= 0, "a replay frame");
    // The first frames come before the robots are placed on the field.
    await page.click("#step-forward");
    await until(page, "robots", (v) => Number(v) === 6, "yellow's six robots");
    const goals = await page.$$('#bookmarks li[data-kind="goal"]');
    assert.ok(goals.length >= 1, "a goal bookmark");
    const kinds = await page.$$eval("#bookmarks li", (lis) => lis.map((li) => li.dataset.kind));
    const goalIndex = kinds.indexOf("goal");
    await goals[0].click();
    await until(page, "bookmark", (v) => Number(v) === goalIndex, "the goal's bookmark shown");
    const score = await page.textContent("#score");
    assert.match(score, /yellow 1 : 0 blue/);
    const at = await number(page, "index");
    const frameAt = await number(page, "frame");
    await page.click("#step-forward");
    await until(page, "index", (v) => Number(v) === at + 1, "one frame on");
    assert.equal(await number(page, "frame"), frameAt + 1);
    await page.click("#step-back");
    await until(page, "index", (v) => Number(v) === at, "one frame back");
    assert.equal(await number(page, "frame"), frameAt);
    await page.keyboard.press("ArrowRight");
    await until(page, "index", (v) => Number(v) === at + 1, "one frame on by key");
    await page.screenshot({ path: join(target, "view-replay.png") });
    // The server restarts on its port: the page left open reconnects by itself.
    const port = new URL(url).port;
    child.kill("SIGKILL");
    await until(page, "connected", (v) => v === "false", "the page sees the server gone", 10);
    const again = await serve(["view", "--log", log, "--port", port]);
    try {
      await until(page, "connected", (v) => v === "true", "the page reconnected", 15);
      await until(page, "index", (v) => Number(v) === 0, "the restarted server's first frame", 10);
    } finally {
      again.child.kill("SIGKILL");
    }
  });
});

test("twelve robots and 500 shapes: the page's frame rate and the server's CPU (measured)", async () => {
  const log = join(work, "synthetic.lcm");
  await run(synthetic, [log, "3000", "250"]);
  await withPage(["view", "--log", log, "--port", "0"], async (page, { child }) => {
    await until(page, "index", (v) => Number(v) >= 0, "a replay frame");
    await page.evaluate(() => window.stpView.send({ type: "play" }));
    await until(page, "shapes", (v) => Number(v) >= 500, "500 shapes drawn");
    await page.waitForTimeout(1500);
    const cpu0 = cpuSeconds(child.pid);
    const received0 = await number(page, "received");
    const t0 = Date.now();
    await page.waitForTimeout(1000 * Number(process.env.VIEW_MEASURE_SECONDS || 5));
    const seconds = (Date.now() - t0) / 1000;
    speed.server_core_share = (cpuSeconds(child.pid) - cpu0) / seconds;
    speed.frames_received_per_s = ((await number(page, "received")) - received0) / seconds;
    speed.page_fps = await number(page, "fps");
    speed.robots = await number(page, "robots");
    speed.shapes = await number(page, "shapes");
    speed.frame_bytes = await number(page, "bytes");
    assert.equal(speed.robots, 12);
    writeFileSync(join(target, "view-speed.json"), JSON.stringify(speed, null, 2) + "\n");
    console.log(`view speed: ${JSON.stringify(speed)}`);
  });
});
