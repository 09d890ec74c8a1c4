// GRBL 1.1 programs of `vepro pocket --post grbl` and `vepro gcode --post grbl --units inch`, read by the npm
// G-code parser gcode-parser (cncjs's, scripts/fetch-web.sh installs it): every letter of every block becomes a
// word, every word is one GRBL 1.1 accepts, arcs stay in the XY plane, each tool change stops the spindle and
// pauses with M0 after its (MSG, ...) comment.
// Usage: node grbl_parser_test.mjs VEPRO WEB_DIR SOURCE_DIR WORK_DIR
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const [vepro, webDir, source, work] = process.argv.slice(2);
const fail = (why) => { console.log(`grbl_parser: FAILED: ${why}`); process.exit(1); };
let parser;
try {
  parser = createRequire(path.resolve(webDir, 'package.json'))('gcode-parser');
} catch (e) {
  fail(`gcode-parser not found in ${webDir}/node_modules (run scripts/fetch-web.sh): ${e.message}`);
}
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const run = (...args) => execFileSync(vepro, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, XDG_CONFIG_HOME: work } });
const job = path.join(work, 'job');
// The flange: round holes and arcs, so the fitter writes G2/G3.
run('pocket', path.join(source, 'examples', 'parts', 'flange.svg'), '-o', job, '--sequence', '4:1,3:1.5', '--tool', '1,2', '--spindle', '12000',
    '--step-down', '0.5', '--post', 'grbl', '--line-numbers');
run('gcode', job, '-o', path.join(work, 'inch.nc'), '--units', 'inch');

// GRBL 1.1's documented set (gnea/grbl doc/markdown/commands.md; gcode.c): the G and M numbers and the letters.
const G = new Set(['0', '1', '2', '3', '4', '10', '17', '18', '19', '20', '21', '28', '28.1', '30', '30.1', '38.2', '38.3', '38.4',
  '38.5', '40', '43.1', '49', '53', '54', '55', '56', '57', '58', '59', '61', '80', '90', '91', '91.1', '92', '92.1', '93', '94']);
const M = new Set(['0', '1', '2', '30', '3', '4', '5', '7', '8', '9', '56']);
const letters = new Set('FGIJKLMNPRSTXYZ');

for (const [file, units] of [[path.join(job, 'job.ngc'), 'G21'], [path.join(work, 'inch.nc'), 'G20']]) {
  const text = fs.readFileSync(file, 'utf8');
  const blocks = parser.parseStringSync(text);
  if (blocks.length < 50) fail(`${file}: only ${blocks.length} blocks`);
  let arcs = 0, pauses = 0, spindle = 'off', message = false, sawUnits = false;
  blocks.forEach((b, i) => {
    const where = `${file}:${i + 1}: ${b.line}`;
    const stripped = b.line.replace(/\([^)]*\)/g, '').replace(/;.*$/, '').replace(/\s+/g, '');
    const words = b.words.map(([l, v]) => [l, String(v)]);
    // Every letter outside comments is a word the parser read (N is its own field).
    const letterCount = (stripped.match(/[A-Za-z]/g) || []).length;
    if (letterCount !== words.length + (b.ln !== undefined ? 1 : 0)) fail(`${where}: ${letterCount} letters, ${words.length} words parsed`);
    if (stripped.length >= 80) fail(`${where}: longer than GRBL's 80-character line buffer`);
    for (const [l, v] of words) {
      if (!letters.has(l)) fail(`${where}: ${l}${v} is no GRBL word`);
      if (l === 'G' && !G.has(v)) fail(`${where}: G${v} is not in GRBL 1.1`);
      if (l === 'M' && !M.has(v)) fail(`${where}: M${v} is not in GRBL 1.1`);
      if (l === 'G' && (v === '18' || v === '19')) fail(`${where}: arcs must stay in the XY plane`);
      if (l === 'K') fail(`${where}: K: an arc out of the XY plane`);
      if (['X', 'Y', 'Z', 'I', 'J', 'F'].includes(l) && !Number.isFinite(Number(v))) fail(`${where}: ${l}${v} is no number`);
      if (l === 'G' && v === units.slice(1)) sawUnits = true;
    }
    const has = (l, v) => words.some(([a, b2]) => a === l && b2 === v);
    if (has('G', '2') || has('G', '3')) {
      ++arcs;
      if (!words.some(([l]) => l === 'I') && !words.some(([l]) => l === 'J')) fail(`${where}: an arc without I J`);
    }
    if (has('M', '3')) spindle = 'on';
    if (has('M', '5')) spindle = 'off';
    if (b.comments && b.comments.some((c) => /^MSG, change to tool \d+$/.test(c))) message = true;
    if (has('M', '0')) {
      ++pauses;
      if (spindle !== 'off') fail(`${where}: M0 with the spindle running`);
      if (!message) fail(`${where}: M0 without a (MSG, change to tool n) before it`);
      message = false;
    }
  });
  if (!sawUnits) fail(`${file}: no ${units}`);
  if (pauses !== 2) fail(`${file}: ${pauses} tool-change pauses, expected 2 (tools 1 and 2)`);
  if (arcs === 0) fail(`${file}: no G2/G3 arc (the flange's round edges are arcs)`);
  console.log(`grbl_parser: ${path.basename(file)}: ${blocks.length} blocks, ${arcs} arcs, ${pauses} pauses, every word GRBL 1.1's`);
}
