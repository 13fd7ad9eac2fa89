// The bridge's page in a real browser: Debian's Chromium, headless, driven
// by puppeteer-core. It opens http://127.0.0.1:PORT/ (the page connects to
// the bridge's WebSocket), waits until the page has subscribed, then
// connects its own Foxglove client (@foxglove/ws-protocol) to every channel
// and decodes fzm/mobile/state (@foxglove/omgidl-serialization): the ground
// truth. While the run goes on, an observer it adds to the page records,
// each time the page changes the robot's DOM (data-x, data-y, data-step,
// data-px, data-py), that DOM and the canvas pixel at the drawn centre: in
// the same task as the drawing, so each record is one frame as drawn. A
// lockstep run is fast (~360 steps in about a second here), too fast to
// sample from outside the page.
//
//   node check_page.mjs --url http://127.0.0.1:PORT/ --chromium PATH --robot ID
//                       [--screenshot FILE] [--timeout S] [--min-travel M]
//
// Prints "subscribed" once both clients are subscribed; when the clock's
// last sample (running: false) has come and the page shows the run's last
// step (at most 10 s more), or at the timeout, saves the screenshot and prints a JSON report. Exit 0 only if:
// the page drew the robot at every recorded step within 1 cm of the state
// the simulator published for that step, on a pixel of the robot's colour,
// at >= half the run's steps, over >= --min-travel metres, and last at the
// run's last state; the walls, obstacles, scan and path were drawn; no
// page error. Exit 3 when Chromium cannot be started.
import puppeteer from "puppeteer-core";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";

const { FoxgloveClient } = wsProtocol;
const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;

const args = { url: "", chromium: "", robot: "r1", screenshot: "", timeout: 60, minTravel: 1.0 };
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (a === "--url") args.url = process.argv[++i];
  else if (a === "--chromium") args.chromium = process.argv[++i];
  else if (a === "--robot") args.robot = process.argv[++i];
  else if (a === "--screenshot") args.screenshot = process.argv[++i];
  else if (a === "--timeout") args.timeout = Number(process.argv[++i]);
  else if (a === "--min-travel") args.minTravel = Number(process.argv[++i]);
  else {
    console.error(`check_page: unknown argument ${a}`);
    process.exit(2);
  }
}

const kTolerance = 0.01; // metres
const kRobotColor = [51, 115, 230]; // the scene's robot colour (0.2, 0.45, 0.9)
const errors = [];
const error = (m) => {
  if (errors.length < 50) errors.push(m);
};

// Only on loopback: no DNS, no background traffic, no sandbox as root.
const chromeArgs = [
  "--headless=new",
  "--disable-gpu",
  "--no-first-run",
  "--no-default-browser-check",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-domain-reliability",
  "--disable-breakpad",
  "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
  "--window-size=1300,800",
];
if (process.getuid && process.getuid() === 0) chromeArgs.push("--no-sandbox");

let browser;
try {
  browser = await puppeteer.launch({
    executablePath: args.chromium,
    headless: true,
    pipe: true,
    args: chromeArgs,
    defaultViewport: { width: 1300, height: 800 },
    timeout: 30000,
  });
} catch (e) {
  console.error(`check_page: cannot start Chromium ${args.chromium}: ${e.message}`);
  process.exit(3);
}

const truth = new Map(); // step -> {x, y}
let lastStep = -1;
let clockEnded = false;
let samples = []; // what the page drew, frame by frame
let finished = false;
let client;

let timer;
async function finish(why) {
  if (finished) return;
  finished = true;
  clearTimeout(timer);
  let final = null;
  try {
    samples = await page.evaluate(() => window.fzmTestFrames ?? []);
    final = await sample();
    if (args.screenshot) await page.screenshot({ path: args.screenshot });
  } catch (e) {
    error(`final sample: ${e.message}`);
  }
  const checked = samples.filter((s) => truth.has(s.step));
  for (const s of checked) {
    const t = truth.get(s.step);
    const d = Math.hypot(s.x - t.x, s.y - t.y);
    if (d > kTolerance)
      error(`step ${s.step}: drawn at (${s.x}, ${s.y}), the simulator says (${t.x}, ${t.y}): ${d} m`);
    if (s.pixel.some((v, i) => Math.abs(v - kRobotColor[i]) > 12))
      error(`step ${s.step}: the canvas at the drawn centre is rgb(${s.pixel}), not the robot's colour`);
  }
  const steps = new Set(checked.map((s) => s.step));
  if (!clockEnded) error(`ended (${why}) before the clock's last sample`);
  if (steps.size < Math.max(5, truth.size / 2))
    error(`the robot was drawn at ${steps.size} distinct steps of ${truth.size} (half wanted)`);
  const unknown = samples.filter((s) => !truth.has(s.step)).length;
  if (unknown > 0) error(`${unknown} samples at a step the ground-truth client did not see`);
  let travel = 0;
  if (checked.length >= 2) {
    const a = checked[0];
    const b = checked[checked.length - 1];
    travel = Math.hypot(b.x - a.x, b.y - a.y);
  }
  if (travel < args.minTravel) error(`the drawn robot moved ${travel} m (>= ${args.minTravel} wanted)`);
  if (final) {
    if (final.robot === null) error(`robot ${args.robot} not in the page's DOM at the end`);
    else if (final.robot.step !== lastStep)
      error(`at the end the page shows step ${final.robot.step}, the run's last is ${lastStep}`);
    if (!(final.counts.walls > 0)) error("no wall drawn");
    if (!(final.counts.obstacles > 0)) error("no obstacle drawn");
    if (!(final.counts["scan-points"] > 0)) error("no scan point drawn");
    if (!(final.robot?.path > 10)) error("no path drawn");
    if (final.state !== "subscribed") error(`the page's connection is ${final.state}`);
  }
  const report = {
    why,
    browserPid: browser.process()?.pid ?? 0,
    truthSteps: truth.size,
    lastStep,
    samples: samples.length,
    checkedSteps: steps.size,
    firstStep: checked[0]?.step,
    travel,
    final,
    errors,
  };
  console.log(JSON.stringify(report, null, 1));
  try {
    client?.close();
  } catch {}
  await browser.close().catch(() => {});
  process.exit(errors.length === 0 ? 0 : 1);
}

const page = await browser.newPage();
timer = setTimeout(() => finish("timeout"), args.timeout * 1000);
page.on("pageerror", (e) => error(`page error: ${e.message}`));
page.on("console", (m) => {
  if (m.type() === "error") error(`page console: ${m.text()}`);
});
try {
  await page.goto(args.url, { waitUntil: "load", timeout: 20000 });
  await page.waitForFunction(() => document.body.dataset.state === "subscribed", { timeout: 20000 });
} catch (e) {
  error(`the page did not connect: ${e.message}`);
  await finish("page");
}

// Every frame the page draws of the robot, recorded in the page as it is
// drawn (a MutationObserver's callback runs at the end of the drawing task).
await page.evaluate((robot) => {
  window.fzmTestFrames = [];
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const take = () => {
    const li = document.querySelector(`#robots li[data-robot="${robot}"]`);
    if (!li) return;
    const step = Number(li.dataset.step);
    const frames = window.fzmTestFrames;
    if (frames.length > 0 && frames[frames.length - 1].step === step) return;
    const d = ctx.getImageData(Math.round(Number(li.dataset.px)), Math.round(Number(li.dataset.py)), 1, 1).data;
    frames.push({ x: Number(li.dataset.x), y: Number(li.dataset.y), step, path: Number(li.dataset.path),
                  pixel: [d[0], d[1], d[2]] });
  };
  new MutationObserver(take).observe(document.getElementById("robots"), { subtree: true, childList: true, attributes: true });
}, args.robot);

// One task of the page: the DOM's robot and the canvas under it agree by construction.
async function sample() {
  return page.evaluate((robot) => {
    const li = document.querySelector(`#robots li[data-robot="${robot}"]`);
    const counts = {};
    for (const dd of document.querySelectorAll("#scene dd")) counts[dd.dataset.count] = Number(dd.textContent);
    let r = null;
    if (li) {
      const px = Number(li.dataset.px);
      const py = Number(li.dataset.py);
      const ctx = document.getElementById("view").getContext("2d");
      const d = ctx.getImageData(Math.round(px), Math.round(py), 1, 1).data;
      r = {
        x: Number(li.dataset.x),
        y: Number(li.dataset.y),
        step: Number(li.dataset.step),
        path: Number(li.dataset.path),
        pixel: [d[0], d[1], d[2]],
      };
    }
    return { robot: r, counts, state: document.body.dataset.state };
  }, args.robot);
}

// The ground truth, subscribed to every channel (the bridge's
// --ready-when-clients counts such clients).
client = new FoxgloveClient({ ws: new WebSocket(args.url.replace(/^http/, "ws"), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoders = new Map(); // subscription id -> {topic, reader}
client.on("error", (e) => error(`client error: ${e?.message ?? e}`));
client.on("advertise", (channels) => {
  for (const ch of channels) {
    const wanted = ch.topic === "fzm/mobile/state" || ch.topic === "fzm/sim/clock";
    const reader = wanted ? new MessageReader(ch.schemaName, parseIDL(ch.schema)) : null;
    decoders.set(client.subscribe(ch.id), { topic: ch.topic, reader });
  }
  console.log("subscribed");
});
client.on("message", ({ subscriptionId, data }) => {
  const d = decoders.get(subscriptionId);
  if (!d?.reader) return;
  const msg = d.reader.readMessage(data);
  if (d.topic === "fzm/mobile/state" && msg.robot_id === args.robot) {
    const step = Number(msg.step);
    truth.set(step, { x: msg.pose.x_m, y: msg.pose.y_m });
    lastStep = Math.max(lastStep, step);
  } else if (d.topic === "fzm/sim/clock" && msg.running === false && !clockEnded) {
    clockEnded = true;
    // The page may still be drawing what came before (a loaded machine):
    // wait, up to 10 s, until it shows the run's last step.
    (async () => {
      const until = Date.now() + 10000;
      while (!finished && Date.now() < until) {
        const s = await sample().catch(() => null);
        if (s?.robot && s.robot.step >= lastStep) break;
        await new Promise((r) => setTimeout(r, 100));
      }
      finish("clock ended");
    })();
  }
});

