// The VS Code extension packages without a question: `vsce package` (pinned @vscode/vsce) in editors/vscode
// finds its LICENSE, is told that the project names no public repository, and ships the extension, its
// grammar and configuration but not the grammar's generator script (.vscodeignore).
'use strict';
const assert = require('node:assert');
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { test } = require('node:test');

const extension = path.resolve(__dirname, '../../editors/vscode');
const vsce = path.join(__dirname, 'node_modules', '.bin', 'vsce');

function run(args) {
  if (!fs.existsSync(vsce))
    assert.fail(`error: ${vsce} is missing: run scripts/fetch-node-tests.sh (scripts/test.sh does) to install the pinned test packages`);
  // stdin stays an open pipe: a question would wait for an answer until the timeout fails the test.
  return execFileSync(vsce, args, { cwd: extension, encoding: 'utf8', timeout: 120000, stdio: ['pipe', 'pipe', 'pipe'] });
}

test('vsce lists and packages the extension without asking', () => {
  const files = run(['ls']).split('\n').map(s => s.trim()).filter(Boolean).sort();
  assert.deepStrictEqual(files, ['LICENSE', 'extension.js', 'language-configuration.json', 'package.json',
                                 'syntaxes/vepro.tmLanguage.json']);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'vepro-vsix-'));
  try {
    const vsix = path.join(dir, 'vepro.vsix');
    const out = run(['package', '--allow-missing-repository', '-o', vsix]);
    assert.match(out, /DONE\s+Packaged:/);
    assert.doesNotMatch(out, /continue\?/i);
    assert.ok(fs.statSync(vsix).size > 1000, 'a .vsix was written');
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
