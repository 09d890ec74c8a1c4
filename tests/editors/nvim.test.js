// The nvim-dap snippet of docs/reference/debugger.md, as a Neovim user's init.lua on the Neovim installed here
// (Debian's; nvim-dap itself is not packaged, so a stand-in `dap` module records what the snippet registers):
// a .vasm file gets the filetype `vepro`, and the adapter and configuration it registers launch `vepro dap`,
// which stops on entry, through a DAP client.
'use strict';
const { need } = require('./need');
const { DebugClient } = need('@vscode/debugadapter-testsupport');
const assert = require('node:assert');
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { test } = require('node:test');

const root = path.resolve(__dirname, '../..');
const program = path.join(root, 'tests/debugger/programs/forever.vasm');

// The Lua block after "nvim-dap (" in the debugger's reference page.
function snippet() {
  const page = fs.readFileSync(path.join(root, 'docs/reference/debugger.md'), 'utf8');
  const m = page.match(/\nnvim-dap \([\s\S]*?```lua\n([\s\S]*?)```/);
  assert.ok(m, 'docs/reference/debugger.md has no nvim-dap Lua snippet');
  return m[1];
}

// Runs Neovim headless with `init` as its init.lua, opening forever.vasm: what the snippet registered with
// nvim-dap, and the file's filetype.
function neovim(init) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'vepro-nvim-'));
  fs.mkdirSync(path.join(dir, 'lua'));
  fs.writeFileSync(path.join(dir, 'lua', 'dap.lua'), 'return { adapters = {}, configurations = {} }\n');
  fs.writeFileSync(path.join(dir, 'init.lua'), `vim.opt.runtimepath:prepend(${JSON.stringify(dir)})\n${init}`);
  const out = path.join(dir, 'out.json');
  const dump = `local dap = require('dap'); local f = io.open(${JSON.stringify(out)}, 'w'); ` +
               `f:write(vim.json.encode({ adapter = dap.adapters.vepro, configurations = dap.configurations.vepro, ` +
               `filetype = vim.bo.filetype })); f:close()`;
  try {
    execFileSync('nvim', ['--headless', '-i', 'NONE', '-u', path.join(dir, 'init.lua'), program, '-c', `lua ${dump}`, '-c', 'qa!'],
                 { stdio: ['ignore', 'pipe', 'pipe'], timeout: 60000, env: { ...process.env, XDG_CONFIG_HOME: dir, XDG_DATA_HOME: dir } });
    return JSON.parse(fs.readFileSync(out, 'utf8'));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

function nvimVersion() {
  try {
    return execFileSync('nvim', ['--version'], { encoding: 'utf8' }).match(/NVIM v(\d+)\.(\d+)/).slice(1).map(Number);
  } catch (e) {
    assert.fail('nvim not found: scripts/setup.sh installs Debian\'s neovim');
  }
}

test('the nvim-dap snippet registers a working adapter', async () => {
  const vepro = process.env.VEPRO;
  assert.ok(vepro, 'set VEPRO to the vepro executable (ctest does)');
  const [major, minor] = nvimVersion();
  const lua = snippet();
  const got = neovim(lua);
  assert.strictEqual(got.filetype, 'vepro', 'a .vasm file gets the filetype vepro');
  if (major === 0 && minor === 7) {  // what the note says: 0.7 detects nothing without do_filetype_lua
    const without = neovim(lua.split('\n').filter(l => !l.includes('do_filetype_lua')).join('\n'));
    assert.notStrictEqual(without.filetype, 'vepro', 'Neovim 0.7 needs vim.g.do_filetype_lua = 1');
  }
  assert.deepStrictEqual(got.adapter, { type: 'executable', command: 'vepro', args: ['dap'] });
  assert.strictEqual(got.configurations.length, 1);
  const config = got.configurations[0];
  assert.strictEqual(config.type, 'vepro');
  assert.strictEqual(config.request, 'launch');

  // nvim-dap replaces ${file} with the open buffer's path and sends the rest as the launch arguments.
  const launch = JSON.parse(JSON.stringify(config).replaceAll('${file}', program.replaceAll('\\', '\\\\')));
  const dc = new DebugClient(vepro, got.adapter.args[0], 'vepro');
  dc.defaultTimeout = 120000;  // a guard against a hang, not a speed check
  await dc.start();
  try {
    await dc.initializeRequest();
    const stopped = dc.waitForEvent('stopped');
    await dc.launchRequest(launch);
    await dc.configurationDoneRequest();
    assert.strictEqual((await stopped).body.reason, 'entry');
    const frame = (await dc.stackTraceRequest({ threadId: 0 })).body.stackFrames[0];
    assert.strictEqual(frame.source.path, program);
    assert.strictEqual(frame.line, 3);
  } finally {
    await dc.stop();
  }
});
