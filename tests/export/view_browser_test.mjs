// Browser test of `vepro view`: opens view.html in headless Chromium (Debian chromium, driven by puppeteer-core),
// takes screenshots and checks that the path is drawn where its bounding box projects, that the slider moves the
// tool marker, and that the page logs no error.
// Usage: node view_browser_test.mjs PAGE.html WEB_DIR [NOT_CUT]   (WEB_DIR: scripts/fetch-web.sh's folder with
// node_modules; NOT_CUT: the outlines no tool could enter the page must draw, default 0)
import { createRequire } from "node:module";
import { existsSync } from "node:fs";
import { execFileSync } from "node:child_process";
import path from "node:path";

const [page_file, web_dir, not_cut_arg] = process.argv.slice(2);
const expected_not_cut = Number(not_cut_arg || 0);
function fail(message) {
  console.error("browser test: FAILED: " + message);
  process.exit(1);
}
if (!page_file || !web_dir) fail("usage: node view_browser_test.mjs PAGE.html WEB_DIR");
if (!existsSync(path.join(web_dir, "node_modules/puppeteer-core")))
  fail(`puppeteer-core not found in ${web_dir}/node_modules: run scripts/fetch-web.sh`);
let chromium = process.env.CHROMIUM;
if (!chromium) {
  try {
    chromium = execFileSync("sh", ["-c", "command -v chromium || command -v chromium-browser"]).toString().trim();
  } catch {
    fail("chromium not found: scripts/setup.sh installs Debian's chromium (or set CHROMIUM to a Chromium binary)");
  }
}
const puppeteer = createRequire(path.join(path.resolve(web_dir), "node_modules/"))("puppeteer-core");

let checks = 0;
function check(ok, what) {
  ++checks;
  if (!ok) fail(what);
  console.log("ok: " + what);
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-gpu-sandbox"],
});
try {
  const page = await browser.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
  page.on("pageerror", (e) => errors.push("page error: " + e.message));
  page.on("requestfailed", (r) => errors.push("request failed: " + r.url().slice(0, 80)));
  await page.setViewport({ width: 1100, height: 700 });
  await page.goto("file://" + path.resolve(page_file), { waitUntil: "load" });
  await page.waitForFunction(() => window.veproView && window.veproView.frames() > 0, { timeout: 60000 }).catch(() => {});
  check(errors.length === 0, "the page logs no error" + (errors.length ? ": " + errors.join("; ") : ""));
  check(await page.evaluate(() => !!window.veproView), "the viewer started (window.veproView)");
  const canvas = await page.$("#view");
  const rect = await canvas.boundingBox();

  // Decodes a screenshot in the page itself (the browser's PNG decoder): RGBA bytes of the canvas area.
  async function shot() {
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const png = await canvas.screenshot({ encoding: "base64" });
    return page.evaluate(async (b64) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b64;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width, c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      return { w: img.width, h: img.height, data: Array.from(g.getImageData(0, 0, img.width, img.height).data) };
    }, png);
  }
  const ink = (s, x, y) => { const i = 4 * (y * s.w + x); return s.data[i] < 235 || s.data[i + 1] < 235 || s.data[i + 2] < 235; };
  // Path colours (cut red, rapid blue, plunge green): saturated, unlike the grey bounding box and base curves.
  const coloured = (s, x, y) => { const i = 4 * (y * s.w + x), d = s.data.slice(i, i + 3); return Math.max(...d) - Math.min(...d) > 60; };
  const magenta = (s, x, y) => { const i = 4 * (y * s.w + x); return s.data[i] > 200 && s.data[i + 1] < 80 && s.data[i + 2] > 200; };

  // The projected bounding box of the path (its eight corners), in canvas pixels.
  const box = await page.evaluate(() => {
    const b = window.veproView.bbox, pts = [];
    for (let k = 0; k < 8; ++k) pts.push(window.veproView.project(k & 1 ? b[3] : b[0], k & 2 ? b[4] : b[1], k & 4 ? b[5] : b[2]));
    return { x0: Math.min(...pts.map((p) => p[0])), x1: Math.max(...pts.map((p) => p[0])), y0: Math.min(...pts.map((p) => p[1])), y1: Math.max(...pts.map((p) => p[1])) };
  });
  const s = await shot();
  const tool = await page.evaluate(() => window.veproView.project(...window.veproView.current.position));
  check(s.w === Math.round(rect.width) && s.h === Math.round(rect.height), `screenshot is the canvas (${s.w}x${s.h})`);
  check(box.x0 >= 0 && box.y0 >= 0 && box.x1 <= s.w && box.y1 <= s.h && box.x1 - box.x0 > s.w / 4,
        `the bounding box projects inside the canvas, ${Math.round(box.x1 - box.x0)}x${Math.round(box.y1 - box.y0)} px`);
  let inside = 0, outside = 0, area = 0;
  const margin = 6;
  for (let y = 0; y < s.h; ++y)
    for (let x = 0; x < s.w; ++x) {
      const inBox = x >= box.x0 && x <= box.x1 && y >= box.y0 && y <= box.y1;
      if (inBox) ++area;
      if (!ink(s, x, y) || Math.hypot(x - tool[0], y - tool[1]) < 20) continue;  // the tool marker may overhang the box
      if (inBox && coloured(s, x, y)) ++inside;
      else if (x < box.x0 - margin || x > box.x1 + margin || y < box.y0 - margin || y > box.y1 + margin) ++outside;
    }
  check(inside > area * 0.02, `the path is drawn inside its projected bounding box (${inside} of ${area} pixels in path colours)`);
  check(outside === 0, `nothing is drawn far outside it (${outside} pixels)`);

  // The slider moves the tool marker to where its setpoint projects.
  async function markerAt(value) {
    await page.evaluate((v) => {
      const slider = document.getElementById("index");
      slider.value = String(v);
      slider.dispatchEvent(new Event("input", { bubbles: true }));
    }, value);
    const at = await page.evaluate(() => window.veproView.project(...window.veproView.current.position));
    const shot_ = await shot();
    let n = 0, sx = 0, sy = 0;
    for (let y = 0; y < shot_.h; ++y) for (let x = 0; x < shot_.w; ++x) if (magenta(shot_, x, y)) ++n, (sx += x), (sy += y);
    return { at, n, cx: sx / n, cy: sy / n, text: await page.$eval("#readout", (e) => e.textContent) };
  }
  const max = Number(await page.$eval("#index", (e) => e.max));
  const a = await markerAt(Math.round(max * 0.3)), b = await markerAt(Math.round(max * 0.7));
  for (const [m, name] of [[a, "30 %"], [b, "70 %"]])
    check(m.n > 10 && Math.hypot(m.cx - m.at[0], m.cy - m.at[1]) < 8,
          `at ${name} the marker is drawn where its setpoint projects (${m.n} px at ${m.cx.toFixed(0)},${m.cy.toFixed(0)} vs ${m.at[0].toFixed(0)},${m.at[1].toFixed(0)})`);
  check(Math.hypot(a.cx - b.cx, a.cy - b.cy) > 5, `moving the slider moves the marker (${Math.hypot(a.cx - b.cx, a.cy - b.cy).toFixed(0)} px)`);
  check(a.text !== b.text && /setpoint [\d,]+ of/.test(b.text) && /PLC 0x/.test(b.text), "the readout follows: " + b.text.split("\n")[0]);
  // Run by run: from the start, "run >" goes to run 1's first setpoint.
  await markerAt(0);
  await page.click("#next-pass");
  const first = await page.$eval("#readout", (e) => e.textContent);
  check(/run 1 of \d+/.test(first), "run > jumps to run 1: " + first.split("\n").pop());
  // The entries (ramps, helices) are one line object of their own, drawn after the cuts and through them, with
  // every entry move of the stream in it when the page is not decimated.
  const entries = await page.evaluate(() => ({ scene: window.veproView.entries(), setpoints: window.veproView.entrySetpoints,
                                               decimated: window.veproView.decimated }));
  if (entries.setpoints > 0) {
    check(entries.scene && entries.scene.renderOrder > 0 && entries.scene.depthTest === false,
          "the entries are drawn on top: " + JSON.stringify(entries.scene));
    check(entries.decimated ? entries.scene.segments > 0 : entries.scene.segments === entries.setpoints,
          `the entries object holds the stream's ${entries.setpoints} entry moves (${entries.scene.segments} segments)`);
  } else check(entries.scene === null, "a stream without entries has no entries object");
  // Every outline no tool could enter is a line object of the scene (the caller says how many the page has).
  const notCut = await page.evaluate(() => [window.veproView.notCut(), window.veproView.notCutInData]);
  check(notCut[0] === notCut[1] && notCut[1] === expected_not_cut,
        `the scene holds the page's outlines not cut: ${notCut[0]} line objects, ${notCut[1]} in the data, ${expected_not_cut} expected`);
  // Every toggle off (levels, rapids, base curves): no path colour is left but the tool marker.
  const toggles = await page.$$("#toggles input");
  for (const t of toggles) await t.click();
  const bare = await shot();
  const marker = await page.evaluate(() => window.veproView.project(...window.veproView.current.position));
  let left = 0;
  for (let y = 0; y < bare.h; ++y)
    for (let x = 0; x < bare.w; ++x) if (coloured(bare, x, y) && !magenta(bare, x, y) && Math.hypot(x - marker[0], y - marker[1]) > 20) ++left;
  check(toggles.length >= 2 && left === 0, `with its ${toggles.length} toggles off the path is hidden (${left} path pixels left)`);
  check(errors.length === 0, "still no error after scrubbing" + (errors.length ? ": " + errors.join("; ") : ""));
  console.log(`browser test: ${checks} checks passed`);
} finally {
  await browser.close();
}
