// Validate a .glb or .gltf with Khronos' glTF validator; print its report as JSON.
// Usage: node tools/node/validate-gltf.mjs FILE
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const validator = require("gltf-validator");
const file = process.argv[2];
const bytes = new Uint8Array(await readFile(file));
const report = await validator.validateBytes(bytes, { uri: file, maxIssues: 1000 });
process.stdout.write(JSON.stringify(report, null, 1) + "\n");
