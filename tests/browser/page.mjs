// The page in a real browser: headless Debian chromium, driven by
// playwright-core, against a running `catcher serve`.
//
//   node tests/browser/page.mjs URL STUDY.toml OUT_DIR
//
// Opens the page, submits the study through the form, waits for the study
// to be listed as done (live, from the server's events), clicks a point of
// the Pareto front and checks that the design's runs and their orbit,
// contact-force and whirl plots appear. Writes OUT_DIR/page.png. Exit 0 on
// success; any failure prints its reason and exits 1.
import { readFileSync, mkdirSync } from "node:fs";
import { chromium } from "playwright-core";

const [url, studyFile, outDir] = process.argv.slice(2);
if (!url || !studyFile || !outDir) {
  console.error("usage: node page.mjs URL STUDY.toml OUT_DIR");
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });
const study = readFileSync(studyFile, "utf8");
const name = study.match(/^\s*name\s*=\s*"([^"]+)"/m)[1];

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"],
});
const step = (s) => console.log(`browser: ${s}`);
let failed = false;
const page = await browser.newPage({ viewport: { width: 1280, height: 1800 } });
const errors = [];
page.on("pageerror", (e) => errors.push(e.message));
try {
  await page.goto(url, { waitUntil: "load" });
  step("page loaded");
  await page.fill("#study-text", study);
  await page.click("#submit-button");
  await page.waitForFunction((n) => document.querySelector("#submit-status").textContent.includes(n), name, { timeout: 20000 });
  step(`submitted: ${await page.textContent("#submit-status")}`);
  const status = `#studies tr[data-study="${name}"] td[data-role="status"]`;
  await page.waitForSelector(status, { timeout: 20000 });
  await page.waitForFunction((sel) => document.querySelector(sel)?.textContent === "done", status, { timeout: 240000, polling: 250 });
  step("study done (seen through the server's events)");
  await page.waitForFunction(() => Number(document.querySelector("#pareto-chart").dataset.points || 0) > 0 && window.catcher.charts.pareto, null, { timeout: 20000 });
  // A real mouse click on the first point of the front.
  const box = await page.locator("#pareto-chart").boundingBox();
  const at = await page.evaluate(() => {
    const chart = window.catcher.charts.pareto;
    for (let d = 0; d < chart.data.datasets.length; d++) {
      const el = chart.getDatasetMeta(d).data[0];
      if (el) return { x: el.x, y: el.y };
    }
    return null;
  });
  if (!at) throw new Error("the Pareto chart has no point to click");
  await page.mouse.click(box.x + at.x, box.y + at.y);
  step("clicked a Pareto point");
  await page.waitForSelector("#design-panel:not([hidden])", { timeout: 20000 });
  await page.waitForSelector("#runs-table tbody tr", { timeout: 20000 });
  for (const id of ["orbit-chart", "force-chart", "whirl-chart"]) {
    await page.waitForFunction((i) => document.getElementById(i).dataset.ready === "true", id, { timeout: 20000 });
  }
  const runs = await page.locator("#runs-table tbody tr").count();
  const points = await page.evaluate(() => window.catcher.charts.force.data.datasets.reduce((n, d) => n + d.data.length, 0));
  if (points < 10) throw new Error(`the contact-force plot has ${points} points`);
  step(`design panel: ${runs} runs, contact-force plot with ${points} points`);
  await page.waitForFunction(() => document.getElementById("map-image").complete && document.getElementById("map-image").naturalWidth > 0, null, { timeout: 20000 });
  step("green-region map shown");
  if (errors.length) throw new Error(`script errors on the page: ${errors.join("; ")}`);
} catch (e) {
  failed = true;
  console.error(`browser test failed: ${e.message}`);
} finally {
  await page.screenshot({ path: `${outDir}/page.png`, fullPage: true });
  step(`screenshot: ${outDir}/page.png`);
  await browser.close();
}
process.exit(failed ? 1 : 0);
