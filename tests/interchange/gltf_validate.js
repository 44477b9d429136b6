// Validates glTF/glb files with the Khronos glTF Validator (npm's gltf-validator,
// installed into .tools/ by scripts/install-deps) and prints one JSON line per
// file: {file, errors, warnings, infos, messages: [{code, severity, pointer, message}]}.
// Exit status: 0 when every file has no error and no warning, 1 otherwise, 77
// when the validator is not installed (the tests skip with this message).
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(__dirname, '..', '..', '.tools', 'node_modules', 'gltf-validator'));
} catch (error) {
  console.error('gltf-validator is not installed (scripts/install-deps puts it in .tools/)');
  process.exit(77);
}

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)),
                  (error, data) => error ? reject(error) : resolve(new Uint8Array(data)));
    }),
  });
  const issues = report.issues;
  return {
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.map((m) => ({code: m.code, severity: m.severity,
                                           pointer: m.pointer, message: m.message})),
  };
}

(async () => {
  let clean = true;
  for (const file of process.argv.slice(2)) {
    const result = await validate(file);
    clean = clean && result.errors === 0 && result.warnings === 0;
    console.log(JSON.stringify(result));
  }
  process.exit(clean ? 0 : 1);
})().catch((error) => {
  console.error(String(error));
  process.exit(1);
});
