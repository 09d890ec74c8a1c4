// The VS Code grammar (editors/vscode) against the assembler: generated from the ISA table, and every
// examples/**/*.vasm tokenized with vscode-textmate + vscode-oniguruma gives mnemonics, labels, comments and
// numbers their scopes and leaves no text unscoped.
'use strict';
const { need } = require('./need');
const vsctm = need('vscode-textmate');
const oniguruma = need('vscode-oniguruma');
const assert = require('node:assert');
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const path = require('node:path');
const { test } = require('node:test');

const root = path.resolve(__dirname, '../..');
const generator = path.join(root, 'editors/vscode/scripts/generate-grammar.js');
const grammarPath = path.join(root, 'editors/vscode/syntaxes/vepro.tmLanguage.json');

async function loadGrammar() {
  const wasm = fs.readFileSync(path.join(path.dirname(require.resolve('vscode-oniguruma')), 'onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: patterns => new oniguruma.OnigScanner(patterns),
      createOnigString: s => new oniguruma.OnigString(s),
    }),
    loadGrammar: async scope =>
      scope === 'source.vepro' ? vsctm.parseRawGrammar(fs.readFileSync(grammarPath, 'utf8'), grammarPath) : null,
  });
  return registry.loadGrammar('source.vepro');
}

// [{text, scopes}] of one line.
function tokens(grammar, line) {
  return grammar.tokenizeLine(line, vsctm.INITIAL).tokens.map(t => ({ text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes }));
}

function vasmFiles(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap(e => {
    const p = path.join(dir, e.name);
    return e.isDirectory() ? vasmFiles(p) : e.name.endsWith('.vasm') ? [p] : [];
  });
}

const has = (token, scope) => token.scopes.some(s => s.startsWith(scope));

test('the grammar is the one the ISA table generates', () => {
  execFileSync(process.execPath, [generator, '--check'], { stdio: 'inherit' });
});

test('every mnemonic, alias, directive and flag of the table has its scope', async () => {
  const grammar = await loadGrammar();
  const isa = fs.readFileSync(path.join(root, 'isa/isa.h'), 'utf8');
  const def = fs.readFileSync(path.join(root, 'isa/instructions.def'), 'utf8');
  const mnemonics = [...def.matchAll(/^X\(\w+, "(\w+)"/gm)].map(m => m[1]).concat(['CLR']);
  const directives = [...isa.match(/kDirectives\[\] = \{([\s\S]*?)\n\};/)[1].matchAll(/^\s*\{"(\w+)",/gm)].map(m => m[1]);
  assert.ok(mnemonics.length > 40 && directives.length > 15);
  for (const [words, scope] of [[mnemonics, 'keyword.control.mnemonic'], [directives, 'keyword.other.directive'],
                                [['EF', 'LT', 'ZF', 'GT', 'OF', 'UF', 'LI', 'OE'], 'constant.language.flag']])
    for (const w of words)
      for (const spelled of [w, w.toLowerCase()]) {
        const t = tokens(grammar, `        ${spelled} 1`).find(t => t.text === spelled);
        assert.ok(t && has(t, scope), `${spelled} is not ${scope}: ${JSON.stringify(t)}`);
      }
});

test('every example tokenizes with the expected scopes', async () => {
  const grammar = await loadGrammar();
  const def = fs.readFileSync(path.join(root, 'isa/instructions.def'), 'utf8');
  const mnemonics = new Set([...def.matchAll(/^X\(\w+, "(\w+)"/gm)].map(m => m[1]).concat(['CLR']));
  const files = vasmFiles(path.join(root, 'examples'));
  assert.ok(files.length >= 10, `only ${files.length} examples found`);
  const count = { mnemonic: 0, label: 0, comment: 0, number: 0 };
  const problems = [];
  for (const file of files) {
    fs.readFileSync(file, 'utf8').split(/\r?\n/).forEach((line, i) => {
      const where = `${path.relative(root, file)}:${i + 1}`;
      const list = tokens(grammar, line);
      let column = 1;
      for (const t of list) {
        const at = `${where}:${column}`;
        column += t.text.length;
        if (!t.text.trim()) continue;
        if (t.scopes.length < 2) problems.push(`${at}: '${t.text}' has no scope`);
        if (has(t, 'comment') || has(t, 'string')) continue;
        if (mnemonics.has(t.text.toUpperCase()) && /^[A-Za-z]+$/.test(t.text)) {
          count.mnemonic++;
          if (!has(t, 'keyword.control.mnemonic')) problems.push(`${at}: mnemonic '${t.text}' is ${t.scopes.join(' ')}`);
        }
        if (/^(0[xX][0-9A-Fa-f]+|[0-9]+)$/.test(t.text)) {
          count.number++;
          if (!has(t, 'constant.numeric')) problems.push(`${at}: number '${t.text}' is ${t.scopes.join(' ')}`);
        }
      }
      const label = line.match(/^\s*([A-Za-z_]\w*):/);
      if (label) {
        count.label++;
        const t = list.find(t => t.text === label[1]);
        if (!t || !has(t, 'entity.name.label')) problems.push(`${where}: label '${label[1]}' is not entity.name.label`);
      }
      const semicolon = line.replace(/"[^"]*"/g, s => ' '.repeat(s.length)).indexOf(';');
      if (semicolon >= 0) {
        count.comment++;
        let start = 0;
        const t = list.find(t => (start += t.text.length) > semicolon);
        if (!t || !has(t, 'comment.line.semicolon')) problems.push(`${where}:${semicolon + 1}: the comment is not comment.line.semicolon`);
      }
    });
  }
  assert.deepStrictEqual(problems.slice(0, 20), []);
  for (const [what, n] of Object.entries(count)) assert.ok(n > 5, `only ${n} ${what}s seen`);
});

test('the extension manifest: the language, its grammar, and the launch attributes vepro dap reads', () => {
  const manifest = JSON.parse(fs.readFileSync(path.join(root, 'editors/vscode/package.json'), 'utf8'));
  const language = manifest.contributes.languages.find(l => l.id === 'vepro');
  assert.deepStrictEqual(language.extensions, ['.vasm']);
  const grammar = manifest.contributes.grammars.find(g => g.language === 'vepro');
  const tm = JSON.parse(fs.readFileSync(path.join(root, 'editors/vscode', grammar.path), 'utf8'));
  assert.strictEqual(tm.scopeName, grammar.scopeName);
  const config = JSON.parse(fs.readFileSync(path.join(root, 'editors/vscode', language.configuration), 'utf8'));
  assert.strictEqual(config.comments.lineComment, ';');  // docs/reference/assembler.md: "[; comment]"
  const debuggerType = manifest.contributes.debuggers.find(d => d.type === 'vepro');
  const declared = Object.keys(debuggerType.configurationAttributes.launch.properties).sort();
  const adapter = fs.readFileSync(path.join(root, 'debugger/dap/adapter.cpp'), 'utf8');
  const launch = adapter.slice(adapter.indexOf('json Adapter::launch('), adapter.indexOf('json Adapter::configuration_done('));
  const read = [...launch.matchAll(/(?:string|integer|strings|boolean)\(a, "(\w+)"/g)].map(m => m[1]);
  const start = adapter.slice(adapter.indexOf('void Adapter::start('));
  read.push(...[...start.matchAll(/boolean\(launch_arguments_, "(\w+)"/g)].map(m => m[1]));
  assert.deepStrictEqual([...new Set(read)].sort(), declared);
});
