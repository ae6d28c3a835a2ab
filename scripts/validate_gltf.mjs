#!/usr/bin/env node
// Runs the Khronos glTF validator (npm gltf-validator, installed in scripts/node_modules by
// scripts/setup.sh) on .gltf / .glb files and prints one JSON summary line per file:
//   {"file", "numErrors", "numWarnings", "numInfos", "numHints", "messages": [{code, severity,
//    pointer, message}], "resources": n}
// Exits 1 when any file has errors or warnings (or with --strict, infos), 2 on bad usage or when
// a file cannot be read or recognised.
//
//   node scripts/validate_gltf.mjs [--strict] [--ignore CODE[,CODE...]] FILE...
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

const severityName = ['error', 'warning', 'info', 'hint'];

function usage(message) {
  if (message) console.error(`validate_gltf: ${message}`);
  console.error('usage: node validate_gltf.mjs [--strict] [--ignore CODE[,CODE...]] FILE...');
  process.exit(2);
}

const files = [];
let strict = false;
const ignored = [];
const args = process.argv.slice(2);
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--strict') strict = true;
  else if (args[i] === '--ignore') {
    if (i + 1 >= args.length) usage('--ignore needs a list of issue codes');
    ignored.push(...args[++i].split(',').filter(Boolean));
  } else if (args[i] === '--help' || args[i] === '-h') usage();
  else if (args[i].startsWith('--')) usage(`unknown option ${args[i]}`);
  else files.push(args[i]);
}
if (files.length === 0) usage('no files given');

async function validate(file) {
  const bytes = await readFile(file);
  const dir = path.dirname(path.resolve(file));
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,  // unlimited
    writeTimestamp: false,
    ignoredIssues: ignored,
    // External buffers and images are read from beside the file.
    externalResourceFunction: (uri) =>
      readFile(path.resolve(dir, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const issues = report.issues;
  return {
    file,
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
    messages: issues.messages.map((m) => ({
      code: m.code,
      severity: severityName[m.severity] ?? String(m.severity),
      pointer: m.pointer ?? null,
      message: m.message,
    })),
    resources: (report.info?.resources ?? []).length,
    generator: report.info?.generator ?? null,
  };
}

let failed = false;
let broken = false;
for (const file of files) {
  try {
    const summary = await validate(file);
    console.log(JSON.stringify(summary));
    if (summary.numErrors > 0 || summary.numWarnings > 0 || (strict && summary.numInfos > 0)) failed = true;
  } catch (error) {
    console.log(JSON.stringify({ file, error: String(error?.message ?? error) }));
    broken = true;
  }
}
process.exit(broken ? 2 : failed ? 1 : 0);
