// Validates glTF files with the Khronos glTF Validator: `node web/validate.mjs FILE...`. Prints
// one JSON line per file ({"file", "errors", "warnings", "infos", "messages"}); exits 1 when any
// file has an error or a warning.
import fs from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';

let bad = 0;
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri))))),
  });
  const i = report.issues;
  const messages = i.messages.filter((m) => m.severity <= 2).slice(0, 5).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`);
  console.log(JSON.stringify({ file, errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos, messages }));
  if (i.numErrors > 0 || i.numWarnings > 0) bad = 1;
}
process.exit(bad);
