// The Khronos glTF validator on one file (scripts/validator_compare.sh): its error and warning
// codes as one JSON line.
const validator = require('gltf-validator');
const fs = require('fs');
const path = require('path');
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {
  uri: file, maxIssues: 200,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    const p = path.resolve(path.dirname(file), decodeURIComponent(uri));
    fs.readFile(p, (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
  })
}).then((r) => {
  const codes = {};
  for (const m of r.issues.messages) if (m.severity <= 1) codes[(m.severity == 0 ? 'E:' : 'W:') + m.code] = 1;
  console.log(JSON.stringify({errors: r.issues.numErrors, warnings: r.issues.numWarnings, codes: Object.keys(codes)}));
}).catch((e) => console.log(JSON.stringify({errors: -1, fatal: String(e).slice(0, 200)})));
