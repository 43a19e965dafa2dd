// The web page in a real browser: serves web/dist on 127.0.0.1, drives Debian's headless Chromium (SwiftShader:
// WebGL2 on the CPU) with playwright-core and checks what a user sees. Usage:
//   node web/test/browser-test.mjs [--screenshot FILE.png]
// Checks: the first frame shows the hull at the centre of the scene; the rudder keys change the predicted yaw rate
// the panel shows and bend the trail; picking the zig-zag (key 3) switches the rudder's sign; the canvas follows a
// resize and the device pixel ratio; a maneuver file dropped on the page runs; no console error. Its frame rate and
// its first frame are measured against the present-only floor (every frame clears the canvas and presents it,
// nothing else): what this browser and machine give a canvas that does nothing, so that the limits hold on a loaded
// machine as on an idle one. The frame rates are measured in the same page, in turns (`window.dorsal.floor(on)`
// switches it): RATE_CYCLES windows of the lab turning and of the floor, one after the other, each rate the median
// of its windows, so that both meet the same state of the machine (a floor measured once, in a browser of its own,
// gave ratios from 0.63 to 0.92 for one build). The first frame is measured against the page at `?floor`, loaded
// after the lab in a browser started afresh as the lab's was. The test fails where the lab's frame rate is under
// FRAME_RATIO_FLOOR of the floor's, where its first frame takes over FIRST_FRAME_RATIO_LIMIT times the floor's, or
// where either page shows no frame within FIRST_FRAME_TIMEOUT_MS.
// Prints one JSON line with what it measured (time to interactive, frame rates and their ratio, backend, wasm size).
import { createServer } from "node:http";
import { readFile, mkdtemp, rm, stat } from "node:fs/promises";
import { writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, extname, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { inflateSync } from "node:zlib";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, "..", "dist");
const args = process.argv.slice(2);
const screenshotPath = args.includes("--screenshot") ? args[args.indexOf("--screenshot") + 1] : null;
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };

/** The lab's frame rate over the floor's, below which the test fails (the 0.6: the lab measures 0.69–0.79
 * here, docs/performance.md, so only a frame that lost much fails). */
const FRAME_RATIO_FLOOR = 0.6;
/** Windows of each kind (the lab turning, the floor) in the turns that measure their frame rates. */
const RATE_CYCLES = 5;
/** How long each window counts frames (ms), after RATE_SETTLE_MS from its switch (the lab's first frame back
 * draws its panels whole). */
const RATE_WINDOW_MS = 1500;
const RATE_SETTLE_MS = 300;
/** The lab's first frame over the floor page's first frame, above which the test fails. */
const FIRST_FRAME_RATIO_LIMIT = 3.0;
/** No frame at all within this time is a page that does not work (ms). */
const FIRST_FRAME_TIMEOUT_MS = 60000;

function fail(why) {
  console.error(`browser test: FAIL: ${why}`);
  process.exitCode = 1;
  throw new Error(why);
}

// A PNG (8-bit RGB or RGBA, as Chromium writes them) as { width, height, channels, data }.
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString("ascii", pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4);
      if (body[8] !== 8) fail("PNG bit depth is not 8");
      channels = { 2: 3, 6: 4 }[body[9]];
    } else if (type === "IDAT") idat.push(body);
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat)), stride = width * channels;
  const data = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? data[y * stride + x - channels] : 0, b = y > 0 ? data[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? data[(y - 1) * stride + x - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const pred = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      data[y * stride + x] = (line[x] + pred) & 255;
    }
  }
  return { width, height, channels, data };
}
const pixel = (img, x, y) => {
  const i = (Math.round(y) * img.width + Math.round(x)) * img.channels;
  return [img.data[i], img.data[i + 1], img.data[i + 2]];
};
const distance = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
// The share of pixels in a w×h box at (x, y) that differ between two images by more than 30 (of 441).
function changed(a, b, [x, y, w, h]) {
  let n = 0, total = 0;
  for (let j = y; j < y + h; j += 2) for (let i = x; i < x + w; i += 2) {
    total++;
    if (distance(pixel(a, i, j), pixel(b, i, j)) > 30) n++;
  }
  return n / total;
}

const server = createServer(async (req, res) => {
  const pathname = new URL(req.url, "http://127.0.0.1").pathname;
  const path = pathname === "/" ? "/index.html" : pathname;
  try {
    const body = await readFile(join(dist, path));
    res.writeHead(200, { "Content-Type": types[extname(path)] ?? "application/octet-stream" });
    res.end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const url = `http://127.0.0.1:${server.address().port}/`;
const profile = await mkdtemp(join(tmpdir(), "dorsal-chromium-"));
// No network on the test machine: nothing in the background, a fresh profile (`profile`, or Playwright's own).
const browserArgs = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     "--no-first-run", "--disable-quic"];
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 720 },
  args: browserArgs,
});
const errors = [];
const logs = [];
let result = {};

/** Waits for `page`'s first frame: the time from its navigation to it (ms), or a failure naming why there was none. */
async function firstFrame(page) {
  await page.waitForFunction(() => window.dorsalReadyMs !== undefined || window.dorsalError !== undefined,
                             null, { timeout: FIRST_FRAME_TIMEOUT_MS });
  const pageError = await page.evaluate(() => window.dorsalError);
  if (pageError) fail(`the page says: ${pageError}`);
  return page.evaluate(() => window.dorsalReadyMs);
}

/** Frames `page` presented per second of its own clock over `ms`. */
async function framesPerSecond(page, ms) {
  const counted = () => page.evaluate(() => [performance.now(), window.dorsal.status().frames_presented]);
  const [fromMs, fromFrames] = await counted();
  await page.waitForTimeout(ms);
  const [toMs, toFrames] = await counted();
  return (toFrames - fromFrames) / ((toMs - fromMs) / 1000);
}

const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b), mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
};

/** The lab's and the floor's frame rates in `page` (frames/s, each the median of its RATE_CYCLES windows), taken in
 * turns, the floor first and the lab last, so that the page is the lab's when they are done. */
async function alternatedRates(page) {
  const rates = { lab: [], floor: [] };
  for (let i = 0; i < RATE_CYCLES; i++) {
    for (const kind of ["floor", "lab"]) {
      await page.evaluate((on) => window.dorsal.floor(on), kind === "floor");
      await page.waitForTimeout(RATE_SETTLE_MS);
      rates[kind].push(await framesPerSecond(page, RATE_WINDOW_MS));
    }
  }
  return { lab: median(rates.lab), floor: median(rates.floor), windows: rates };
}
try {
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => {
    logs.push(`${m.type()}: ${m.text()}`);
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => {
    logs.push(`pageerror: ${e}`);
    errors.push(String(e));
  });
  const started = Date.now();
  await page.goto(url);
  const interactiveMs = await firstFrame(page);
  const status = () => page.evaluate(() => window.dorsal.status());
  // This Chromium offers WebGPU without an adapter: the page must have fallen back to WebGL2.
  const backend = (await status()).backend;
  if (backend !== "Gl") fail(`backend ${backend}, not WebGL2's`);
  const shot = async () => decodePng(await page.screenshot());
  await page.waitForTimeout(500);

  // The hull at the centre of the scene: most pixels there differ from the scene's corner (water).
  let s = await status();
  const [vx, vy, vw, vh] = s.viewport_px;
  const dpr = await page.evaluate(() => window.devicePixelRatio);
  const first = await shot();
  const k = first.width / (1280 * dpr) * dpr; // screenshot px per device px
  const [cx, cy] = [(vx + vw / 2) * k / dpr, (vy + vh / 2) * k / dpr];
  const background = pixel(first, (vx + 4) * k / dpr, (vy + vh - 4) * k / dpr);
  let hullPixels = 0, samples = 0;
  for (let j = -6; j <= 6; j++) for (let i = -12; i <= 12; i++) {
    samples++;
    if (distance(pixel(first, cx + 2 * i, cy + j), background) > 40) hullPixels++;
  }
  if (hullPixels / samples < 0.5) fail(`no hull at the scene's centre (${hullPixels}/${samples} pixels differ)`);

  // The rudder keys: the prediction the panel shows changes, the panel's pixels change, the trail bends.
  const before = s;
  await page.mouse.click(cx, cy);
  for (let i = 0; i < 10; i++) await page.keyboard.press("ArrowRight");
  // The frame rate while the vehicle turns, against the floor's in the same page: frames presented over the page's
  // own clock, from a second after the presses (each press restarts the run and its prediction: those frames are
  // the slider's cost, not the turn's). The lab's time stands while the floor's frames run.
  await page.waitForTimeout(1000);
  const rates = await alternatedRates(page);
  const [framesPerS, floorFramesPerS] = [rates.lab, rates.floor];
  if ((await status()).floor) fail("the page is still showing the floor's frames");
  s = await status();
  if (!(Math.abs(s.rudder_deg - 10) < 1e-6)) fail(`rudder ${s.rudder_deg} deg after ten presses of →`);
  if (!(Math.abs(s.predicted_yaw_rate_deg_s - before.predicted_yaw_rate_deg_s) > 1)) {
    fail(`predicted yaw rate ${before.predicted_yaw_rate_deg_s} → ${s.predicted_yaw_rate_deg_s} deg/s`);
  }
  const turned = await shot();
  const panel = [Math.round((vx + vw) * k / dpr) + 4, 0, Math.round(first.width - (vx + vw) * k / dpr) - 8,
                 Math.round(first.height * 0.6)];
  const panelChange = changed(first, turned, panel);
  if (!(panelChange > 0.002)) fail(`the panel did not change with the rudder (${panelChange})`);
  // Back from the floor's frames (which clear the canvas), the panels are drawn again: most of them as they were.
  if (!(panelChange < 0.5)) fail(`the panels were not drawn again after the floor's frames (${panelChange})`);
  const bend = Math.abs(s.heading_deg - before.heading_deg);
  if (!(bend > 5)) fail(`the trail did not bend: heading ${before.heading_deg} → ${s.heading_deg} deg`);

  // The zig-zag (key 3): the rudder's sign switches.
  await page.keyboard.press("Digit3");
  const signs = new Set();
  let zigzag = null;
  for (let i = 0; i < 300 && signs.size < 2; i++) {
    await page.waitForTimeout(100);
    zigzag = await status();
    if (zigzag.maneuver.includes("zig") && zigzag.commanded_rudder_deg !== 0) {
      signs.add(Math.sign(zigzag.commanded_rudder_deg));
    }
  }
  if (!zigzag.maneuver.includes("zig")) fail(`key 3 picked ${zigzag.maneuver}, not the zig-zag`);
  if (signs.size < 2) fail(`the zig-zag's rudder did not switch sign: ${JSON.stringify(zigzag)}`);
  await page.waitForTimeout(1500);
  if (screenshotPath) writeFileSync(screenshotPath, await page.screenshot());

  // A maneuver file dropped on the page runs (the lab reads its text; its name says what it is).
  const dropped = await readFile(join(here, "..", "..", "assets", "maneuvers", "fin-deployed-mid-turn.toml"), "utf8");
  await page.evaluate((text) => {
    const data = new DataTransfer();
    data.items.add(new File([text], "fin-deployed-mid-turn.toml"));
    document.getElementById("dorsal-canvas").dispatchEvent(new DragEvent("drop", { dataTransfer: data }));
  }, dropped);
  await page.waitForTimeout(1000);
  const opened = await status();
  const droppedName = /^name = "(.*)"/m.exec(dropped)[1];
  if (opened.maneuver !== droppedName || !opened.status.includes("opened")) {
    fail(`the dropped maneuver file: running "${opened.maneuver}", status "${opened.status}"`);
  }

  // The canvas follows the page: at 1000×640 CSS px it has as many pixels, and the scene's viewport is in them.
  await page.setViewportSize({ width: 1000, height: 640 });
  await page.waitForTimeout(2000);
  const canvasSize = () => page.evaluate(() => {
    const c = document.getElementById("dorsal-canvas");
    return { width: c.width, height: c.height, css: [c.clientWidth, c.clientHeight], ratio: devicePixelRatio };
  });
  const inViewport = (v, c) => v[0] + v[2] <= c.width && v[1] + v[3] <= c.height && v[2] > c.width / 4 &&
    v[3] > c.height / 4;
  let canvas = await canvasSize();
  const resized = await status();
  if (canvas.width !== 1000 || canvas.height !== 640) fail(`canvas ${JSON.stringify(canvas)} at 1000×640 CSS px`);
  if (!inViewport(resized.viewport_px, canvas)) fail(`viewport ${resized.viewport_px} in ${JSON.stringify(canvas)}`);
  if (!(resized.frames_presented > zigzag.frames_presented)) fail("no frame after the resize");
  if (errors.length) fail(`console errors: ${errors.join(" | ")}`);
  // The present-only floor, measured as the lab was: in a browser of its own, started afresh as the lab's was (in
  // the lab's, the compiled program would be cached and its first frame come early), the lab's closed.
  await page.close();
  const floorBrowser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: browserArgs,
  });
  let floorInteractiveMs;
  try {
    const floor = await (await floorBrowser.newContext({ viewport: { width: 1280, height: 720 } })).newPage();
    floor.on("pageerror", (e) => errors.push(String(e)));
    await floor.goto(`${url}?floor`);
    floorInteractiveMs = await firstFrame(floor);
    if (!(await floor.evaluate(() => window.dorsal.status().floor))) fail("the page at ?floor is not the floor");
  } finally {
    await floorBrowser.close();
  }
  const frameRatio = framesPerS / floorFramesPerS;
  const firstFrameRatio = interactiveMs / floorInteractiveMs;
  if (!(frameRatio >= FRAME_RATIO_FLOOR)) {
    fail(`the lab's ${framesPerS.toFixed(1)} frames/s are ${frameRatio.toFixed(2)} of the floor's ` +
         `${floorFramesPerS.toFixed(1)} (at least ${FRAME_RATIO_FLOOR})`);
  }
  if (!(firstFrameRatio <= FIRST_FRAME_RATIO_LIMIT)) {
    fail(`the lab's first frame took ${Math.round(interactiveMs)} ms, ${firstFrameRatio.toFixed(2)} times the ` +
         `floor's ${Math.round(floorInteractiveMs)} ms (at most ${FIRST_FRAME_RATIO_LIMIT})`);
  }
  // A device pixel ratio of 2 (a real one: Chromium's forced scale factor, the window 800 px wide): the canvas has
  // twice its CSS size in pixels, and the panels are laid out in points.
  const hidpi = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: [...browserArgs, "--force-device-scale-factor=2", "--window-size=800,560"],
  });
  let sharp;
  try {
    const p2 = await (await hidpi.newContext({ viewport: null })).newPage();
    p2.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    p2.on("pageerror", (e) => errors.push(String(e)));
    await p2.goto(url);
    await firstFrame(p2);
    await p2.waitForTimeout(1500);
    sharp = await p2.evaluate(() => {
      const c = document.getElementById("dorsal-canvas");
      return { width: c.width, height: c.height, css: [c.clientWidth, c.clientHeight], ratio: devicePixelRatio,
               viewport_px: window.dorsal.status().viewport_px };
    });
  } finally {
    await hidpi.close();
  }
  if (sharp.ratio !== 2 || sharp.width !== 2 * sharp.css[0] || sharp.height !== 2 * sharp.css[1]) {
    fail(`at a ratio of 2: ${JSON.stringify(sharp)}`);
  }
  if (!inViewport(sharp.viewport_px, sharp)) fail(`viewport at a ratio of 2: ${JSON.stringify(sharp)}`);
  if (errors.length) fail(`console errors: ${errors.join(" | ")}`);
  result = {
    ok: true,
    backend: s.backend,
    surface: s.surface,
    interactive_ms: Math.round(interactiveMs),
    floor_interactive_ms: Math.round(floorInteractiveMs),
    first_frame_ratio: firstFrameRatio,
    test_s: (Date.now() - started) / 1000,
    wasm_bytes: (await stat(join(dist, "dorsal-web_bg.wasm"))).size,
    predicted_yaw_rate_deg_s: [before.predicted_yaw_rate_deg_s, s.predicted_yaw_rate_deg_s],
    heading_change_deg: bend,
    zigzag_switched_at_s: zigzag.time_s,
    frames_per_s: framesPerS,
    floor_frames_per_s: floorFramesPerS,
    frame_ratio: frameRatio,
    rate_windows: Object.fromEntries(Object.entries(rates.windows).map(([k, v]) => [k, v.map((f) => +f.toFixed(1))])),
    frame_work_ms: s.frame_work_ms,
    frame_phases_ms: s.frame_phases_ms,
    frames: resized.frames_presented,
    resized_viewport_px: resized.viewport_px,
    hidpi: sharp,
  };
  console.log(JSON.stringify(result));
} catch (e) {
  console.error(`browser test: ${e.message}\nthe page's console, last lines:\n${logs.slice(-40).join("\n")}`);
  process.exitCode = 1;
} finally {
  await context.close();
  server.close();
  await rm(profile, { recursive: true, force: true });
}
