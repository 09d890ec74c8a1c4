// Starts `vepro dap` for debug sessions of type "vepro" (the executable from the setting vepro.path, else the PATH).
'use strict';
const vscode = require('vscode');

function activate(context) {
  context.subscriptions.push(vscode.debug.registerDebugAdapterDescriptorFactory('vepro', {
    createDebugAdapterDescriptor() {
      const vepro = vscode.workspace.getConfiguration('vepro').get('path') || 'vepro';
      return new vscode.DebugAdapterExecutable(vepro, ['dap']);
    },
  }));
}

function deactivate() {}

module.exports = { activate, deactivate };
