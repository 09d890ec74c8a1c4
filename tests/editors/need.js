// Shared by the editor tests: the pinned npm packages must be installed (scripts/fetch-node-tests.sh), never skipped.
'use strict';
const path = require('path');

function need(name) {
  try {
    return require(name);
  } catch (e) {
    console.error(`error: the npm package ${name} is missing from ${path.join(__dirname, 'node_modules')}: ` +
                  'run scripts/fetch-node-tests.sh (scripts/test.sh does) to install the pinned test packages');
    process.exit(1);
  }
}

module.exports = { need };
