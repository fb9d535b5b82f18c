// Validates a .glb with the Khronos glTF validator; exits 1 on any error or warning.
const fs = require('fs');
const validator = require('gltf-validator');
const data = new Uint8Array(fs.readFileSync(process.argv[2]));
validator.validateBytes(data).then((report) => {
  const issues = report.issues;
  for (const m of issues.messages) console.log(`${m.severity === 0 ? 'error' : 'note'} ${m.code}: ${m.message} (${m.pointer || ''})`);
  console.log(`${process.argv[2]}: ${issues.numErrors} errors, ${issues.numWarnings} warnings`);
  process.exit(issues.numErrors + issues.numWarnings > 0 ? 1 : 0);
}).catch((e) => { console.error(e); process.exit(1); });
