// Validates glTF files with the Khronos glTF validator (npm gltf-validator).
//
//   node tests/gltf/validate.mjs FILE.glb [FILE.glb ...]
//
// Prints the issue counts and every message; exits non-zero when a file has
// any error or warning.

import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import validator from "gltf-validator";

let bad = 0;
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    maxIssues: 100,
    uri: file,
    // A .gltf's buffers and images beside it.
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(readFileSync(join(dirname(file), decodeURIComponent(uri))))),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  // Errors and warnings first.
  for (const m of [...i.messages].sort((a, b) => a.severity - b.severity).slice(0, 12)) {
    console.log(`  ${["error", "warning", "info", "hint"][m.severity]} ${m.code} ${m.pointer || ""}: ${m.message}`);
  }
  if (i.numErrors > 0 || i.numWarnings > 0) bad++;
}
process.exit(bad ? 1 : 0);
