#!/usr/bin/env node
// Validates GLB/glTF files with the Khronos glTF validator; exits non-zero when any file has an
// error (or cannot be read). Usage: node validate.js FILE.glb [FILE...]
'use strict';

const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const severities = ['error', 'warning', 'info', 'hint'];

async function validateFile(file) {
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(file));
  } catch (e) {
    console.error(`${file}: cannot read: ${e.message}`);
    return false;
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    // A GLB is self-contained; any external reference is reported as an error by the loader.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
  });
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const message of issues.messages) {
    console.log(`  ${severities[message.severity] || message.severity} ${message.code}` +
                ` ${message.pointer || ''}: ${message.message}`);
  }
  return issues.numErrors === 0;
}

async function main() {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate.js FILE.glb [FILE...]');
    process.exit(2);
  }
  let ok = true;
  for (const file of files) ok = (await validateFile(file)) && ok;
  process.exit(ok ? 0 : 1);
}

main().catch((e) => {
  console.error(`validate.js: ${e.message}`);
  process.exit(1);
});
