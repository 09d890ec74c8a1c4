// `vepro dap` driven by a DAP client nobody here wrote (@vscode/debugadapter-testsupport's DebugClient): a
// breakpoint on a source line of Table 5-5 stops in kernel 2, registers and flags read by name, step back and
// forward reach the same state, reverse continue, an expression, and the run to the end.
'use strict';
const { need } = require('./need');
const { DebugClient } = need('@vscode/debugadapter-testsupport');
const assert = require('node:assert');
const path = require('node:path');
const { test } = require('node:test');

const vepro = process.env.VEPRO;
const root = path.resolve(__dirname, '../..');
const program = path.join(root, 'examples/thesis/table5-5.vasm');
const kernel2Line = 94;  // MOV r,K0.C(1.1),i-2 in kernel 2's block

// The registers and flags of a frame by name.
async function state(dc, frameId) {
  const scopes = (await dc.scopesRequest({ frameId })).body.scopes;
  const values = {};
  for (const name of ['Registers', 'Flags']) {
    const scope = scopes.find(s => s.name === name);
    assert.ok(scope, `no ${name} scope`);
    for (const v of (await dc.variablesRequest({ variablesReference: scope.variablesReference })).body.variables)
      values[`${name}.${v.name}`] = v.value;
  }
  return values;
}

async function top(dc, threadId) {
  return (await dc.stackTraceRequest({ threadId })).body.stackFrames[0];
}

// Sends a run request and waits for the stop it causes.
async function stops(dc, request) {
  const stopped = dc.waitForEvent('stopped');
  await request();
  return (await stopped).body;
}

test('Table 5-5 in a DAP client', async () => {
  assert.ok(vepro, 'set VEPRO to the vepro executable (ctest does)');
  const dc = new DebugClient(vepro, 'dap', 'vepro');
  dc.defaultTimeout = 120000;  // a guard against a hang, not a speed check
  await dc.start();
  try {
    let stop;
    dc.on('stopped', e => { stop = e.body; });
    await dc.hitBreakpoint({ program, include: [path.dirname(program)] }, { path: program, line: kernel2Line });
    assert.strictEqual(stop.threadId, 2, 'the breakpoint is in kernel 2\'s block');
    const threads = (await dc.threadsRequest()).body.threads.map(t => t.id);
    assert.deepStrictEqual(threads, [0, 1, 2, 3, 4]);

    let frame = await top(dc, 2);
    assert.strictEqual(frame.line, kernel2Line);
    const first = await state(dc, frame.id);
    assert.strictEqual(first['Registers.i'], '4', 'i of the first pass');
    assert.deepStrictEqual(Object.keys(first).filter(k => k.startsWith('Flags.')).map(k => k.slice(6)),
                           ['EF', 'LT', 'ZF', 'GT', 'OF', 'UF', 'LI', 'OE']);
    for (const name of ['X', 'Y', 'Z', 'r', 'Zup']) assert.ok(`Registers.${name}` in first, `register ${name} by its DEF name`);
    const y = (await dc.evaluateRequest({ expression: 'Y', frameId: frame.id, context: 'watch' })).body.result;
    assert.strictEqual(first['Registers.Y'], y);
    assert.strictEqual((await dc.evaluateRequest({ expression: 'i * 2 + 1', frameId: frame.id, context: 'hover' })).body.result, '9');

    // Forward two steps, back two, forward one: the same lines and the same state each time.
    const seen = [first];
    for (const line of [95, 96]) {
      assert.strictEqual((await stops(dc, () => dc.nextRequest({ threadId: 2 }))).threadId, 2);
      frame = await top(dc, 2);
      assert.strictEqual(frame.line, line);
      seen.push(await state(dc, frame.id));
    }
    assert.notDeepStrictEqual(seen[2], seen[0], 'the steps changed something');
    for (const [line, expected] of [[95, seen[1]], [94, seen[0]]]) {
      await stops(dc, () => dc.stepBackRequest({ threadId: 2 }));
      frame = await top(dc, 2);
      assert.strictEqual(frame.line, line);
      assert.deepStrictEqual(await state(dc, frame.id), expected, `the state after stepping back to line ${line}`);
    }
    await stops(dc, () => dc.nextRequest({ threadId: 2 }));
    frame = await top(dc, 2);
    assert.deepStrictEqual(await state(dc, frame.id), seen[1]);

    // The next pass stops at the breakpoint again; reverse continue goes back to the first pass.
    assert.strictEqual((await stops(dc, () => dc.continueRequest({ threadId: 2 }))).reason, 'breakpoint');
    frame = await top(dc, 2);
    assert.strictEqual((await state(dc, frame.id))['Registers.i'], '9');
    assert.strictEqual((await stops(dc, () => dc.reverseContinueRequest({ threadId: 2 }))).reason, 'breakpoint');
    frame = await top(dc, 2);
    assert.strictEqual(frame.line, kernel2Line);
    assert.deepStrictEqual(await state(dc, frame.id), seen[0]);

    // No breakpoints: the program runs to its end.
    await dc.setBreakpointsRequest({ source: { path: program }, breakpoints: [] });
    const exited = dc.waitForEvent('exited');
    const terminated = dc.waitForEvent('terminated');
    await dc.continueRequest({ threadId: 2 });
    assert.strictEqual((await exited).body.exitCode, 0);
    await terminated;
  } finally {
    await dc.stop();
  }
});

// Over TCP (vepro dap --port 0): pause stops an endless loop where it is, and stepping goes on from there.
test('pause over a TCP connection', async () => {
  const { spawn } = require('node:child_process');
  const server = spawn(vepro, ['dap', '--port', '0'], { stdio: ['ignore', 'ignore', 'pipe'] });
  const port = await new Promise((resolve, reject) => {
    let text = '';
    server.stderr.on('data', d => {
      text += d;
      const m = text.match(/listening on 127\.0\.0\.1:(\d+)/);
      if (m) resolve(Number(m[1]));
    });
    server.on('exit', code => reject(new Error(`vepro dap --port 0 exited with ${code}: ${text}`)));
  });
  const dc = new DebugClient(vepro, 'dap', 'vepro');
  await dc.start(port);
  try {
    const forever = path.join(root, 'tests/debugger/programs/forever.vasm');
    await Promise.all([dc.configurationSequence(), dc.launch({ program: forever })]);
    const stopped = dc.waitForEvent('stopped');
    await dc.pauseRequest({ threadId: 0 });
    const body = (await stopped).body;
    assert.strictEqual(body.reason, 'pause');
    assert.strictEqual(body.threadId, 0);
    assert.ok([3, 4].includes((await top(dc, 0)).line), 'paused inside the loop');
    // However far it got (the pause may even come first), one pass of the loop adds 1.
    const count = async () => Number((await dc.evaluateRequest({ expression: 'R(4)', context: 'watch' })).body.result);
    const before = await count();
    for (let i = 0; i < 2; i++) await stops(dc, () => dc.stepInRequest({ threadId: 0 }));
    assert.strictEqual(await count(), before + 1);
  } finally {
    await dc.stop();
    server.kill();
  }
});
