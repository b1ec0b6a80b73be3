// Copies the three.js files the viewer imports from node_modules into web/vendor/ (served as
// static files; no CDN). Run after `npm ci --prefix web`; `make web` does both.
import { copyFileSync, mkdirSync, rmSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const three = join(web, 'node_modules', 'three');
const out = join(web, 'vendor', 'three');

const files = [
  ['build/three.module.js', 'three.module.js'],
  ['build/three.core.js', 'three.core.js'],
  ['examples/jsm/controls/OrbitControls.js', 'addons/controls/OrbitControls.js'],
  ['LICENSE', 'LICENSE'],
];

rmSync(out, { recursive: true, force: true });
for (const [from, to] of files) {
  const target = join(out, to);
  mkdirSync(dirname(target), { recursive: true });
  copyFileSync(join(three, from), target);
}
console.log(`vendored ${files.length} three.js files into ${out}`);
