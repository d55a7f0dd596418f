// The FSP extension: starts `fsmlang lsp` as the language client's server, and offers
// "Check target", "Draw target" and "Animate target", which run the fsmlang command on the
// active file and show what it says (an output channel, a picture, a terminal).
"use strict";

const vscode = require("vscode");
const cp = require("child_process");
const fs = require("fs");
const os = require("os");
const path = require("path");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;
let output;

function settings() {
  const c = vscode.workspace.getConfiguration("fsmlang");
  return {
    command: c.get("path", "fsmlang"),
    maxStates: c.get("maxStates", 100000),
    explore: c.get("explore", true),
    exploreDelay: c.get("exploreDelay", 0.6),
  };
}

function startClient(context) {
  const s = settings();
  const server = { command: s.command, args: ["lsp", "--stdio"], transport: TransportKind.stdio };
  client = new LanguageClient("fsmlang", "FSP (fsmlang)", server, {
    documentSelector: [{ scheme: "file", language: "fsp" }, { scheme: "untitled", language: "fsp" }],
    initializationOptions: { maxStates: s.maxStates, explore: s.explore, exploreDelay: s.exploreDelay },
    synchronize: { configurationSection: "fsmlang" },
    outputChannel: output,
  });
  context.subscriptions.push(client);
  return client.start();
}

// The active FSP file, saved (the commands read it from disk as `fsmlang` does).
async function activeSpec() {
  const editor = vscode.window.activeTextEditor;
  if (!editor || editor.document.languageId !== "fsp" || editor.document.uri.scheme !== "file") {
    vscode.window.showErrorMessage("Open an .fsp or .lts file first.");
    return undefined;
  }
  if (editor.document.isDirty) {
    await editor.document.save();
  }
  return editor.document;
}

// A target picked from the server's list of the file's processes and composites.
async function pickTarget(document) {
  let targets = [];
  try {
    targets = await client.sendRequest("workspace/executeCommand", {
      command: "fsmlang.targets",
      arguments: [document.uri.toString()],
    });
  } catch (e) {
    output.appendLine(`fsmlang.targets failed: ${e}`);
  }
  const items = [{ label: "(LTSA's choice)", target: undefined }].concat(
    (targets || []).map((t) => ({ label: t, target: t })));
  const picked = await vscode.window.showQuickPick(items, { placeHolder: "Target" });
  return picked;
}

function run(args, cwd) {
  return new Promise((resolve) => {
    cp.execFile(settings().command, args, { cwd, maxBuffer: 64 * 1024 * 1024 }, (err, stdout, stderr) => {
      const code = err && typeof err.code === "number" ? err.code : (err ? -1 : 0);
      resolve({ code, stdout, stderr, error: err && typeof err.code !== "number" ? err : undefined });
    });
  });
}

async function checkTarget() {
  const doc = await activeSpec();
  if (!doc) return;
  const picked = await pickTarget(doc);
  if (!picked) return;
  const args = ["check", doc.uri.fsPath].concat(picked.target ? ["--target", picked.target] : []);
  output.show(true);
  output.appendLine(`$ fsmlang ${args.join(" ")}`);
  const r = await run(args, path.dirname(doc.uri.fsPath));
  if (r.error) {
    output.appendLine(`cannot run ${settings().command}: ${r.error.message}`);
    return;
  }
  output.append(r.stdout + r.stderr);
  output.appendLine(`(exit ${r.code})`);
}

async function draw() {
  const doc = await activeSpec();
  if (!doc) return;
  const picked = await pickTarget(doc);
  if (!picked) return;
  const name = picked.target || path.basename(doc.uri.fsPath);
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), "fsmlang-draw-")), `${name}.svg`);
  const args = ["draw", doc.uri.fsPath, "-o", out].concat(picked.target ? ["--target", picked.target] : []);
  const r = await run(args, path.dirname(doc.uri.fsPath));
  if (r.code !== 0 || !fs.existsSync(out)) {
    output.show(true);
    output.appendLine(`$ fsmlang ${args.join(" ")}`);
    output.append(r.stdout + r.stderr + (r.error ? r.error.message + "\n" : ""));
    return;
  }
  const panel = vscode.window.createWebviewPanel("fsmlangDraw", `LTS ${name}`, vscode.ViewColumn.Beside, {});
  const svg = fs.readFileSync(out, "utf8");
  panel.webview.html = `<!DOCTYPE html><html><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; style-src 'unsafe-inline'; img-src data:;">
</head><body style="background:#fff">${svg}</body></html>`;
}

async function animate() {
  const doc = await activeSpec();
  if (!doc) return;
  const picked = await pickTarget(doc);
  if (!picked) return;
  const terminal = vscode.window.createTerminal({
    name: `animate ${picked.target || path.basename(doc.uri.fsPath)}`,
    cwd: path.dirname(doc.uri.fsPath),
    shellPath: settings().command,
    shellArgs: ["animate", doc.uri.fsPath].concat(picked.target ? ["--target", picked.target] : []),
  });
  terminal.show();
}

async function activate(context) {
  output = vscode.window.createOutputChannel("FSP (fsmlang)");
  context.subscriptions.push(
    output,
    vscode.commands.registerCommand("fsmlang.checkTarget", checkTarget),
    vscode.commands.registerCommand("fsmlang.draw", draw),
    vscode.commands.registerCommand("fsmlang.animate", animate),
    vscode.commands.registerCommand("fsmlang.restartServer", async () => {
      if (client) await client.stop();
      await startClient(context);
    }),
  );
  try {
    await startClient(context);
  } catch (e) {
    vscode.window.showErrorMessage(
      `Cannot start "${settings().command} lsp" (set fsmlang.path to your fsmlang): ${e.message || e}`);
  }
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
