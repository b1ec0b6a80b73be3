// A stand-in for uavrecon-server's HTTP side, for working on the viewer without a build:
//   node tests/web/mock_server.mjs PORT RESULT_FOLDER
// RESULT_FOLDER is a `uavrecon run --out` folder. It serves web/ at / and a small API: one
// SUCCEEDED mission "done" with those files, and one RUNNING mission "live" that replays
// the folder's metrics as SSE events (one per 0.2 s) with a growing live cloud.
// The browser tests run against the real server; this file is only a development aid.
import { createServer } from 'node:http';
import { readFileSync, existsSync, statSync } from 'node:fs';
import { join, extname, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const [port = '8099', folder = '/tmp/ref900'] = process.argv.slice(2);
const web = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'web');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json' };
const file = (name) => readFileSync(join(folder, name));
const summary = JSON.parse(file('summary.json'));
const rows = file('metrics.csv').toString().trim().split('\n').slice(1).map((l) => l.split(','));
const spec = { display_name: 'mock', seed: '1', planner: { strategy: 'DENSITY_NBV' },
  scene: { object: { shape: 'CYLINDER', cylinder: { radius_m: 1, height_m: 4.5 } }, texture: { kind: 'SCRATCHED_METAL' } },
  limits: { max_sim_time_s: 1800 } };
const started = Date.now();
const missions = {
  done: { name: 'missions/done', spec, state: 'SUCCEEDED', create_time: new Date(started - 60000).toISOString(), summary },
  live: { name: 'missions/live', spec, state: 'RUNNING', create_time: new Date(started).toISOString() },
};
const liveIndex = () => Math.min(rows.length - 1, Math.floor((Date.now() - started) / 200));

function metricsEvent(i) {
  const r = rows[i];
  return { sequence: String(i + 1), sim_time_s: Number(r[0]), metrics: {
    sim_time_s: Number(r[0]), map_points: r[1], recall: Number(r[2]), precision: Number(r[3]), ate_rmse_m: Number(r[5]),
    phase: r[8], tracking_state: r[9], true_pose: { position_m: { x: +r[12], y: +r[13], z: +r[14] }, orientation: { w: 1 } },
    estimated_pose: { position_m: { x: +r[12] + 0.05, y: +r[13], z: +r[14] }, orientation: { w: 1 } } } };
}

function liveCloud() {
  const ply = file('cloud.ply');
  const headerEnd = ply.indexOf('end_header\n') + 11;
  const total = (ply.length - headerEnd) / 16;
  const n = Math.max(1, Math.floor((total * (liveIndex() + 1)) / rows.length));
  const header = ply.subarray(0, headerEnd).toString().replace(/element vertex \d+/, `element vertex ${n}`);
  return Buffer.concat([Buffer.from(header), ply.subarray(headerEnd, headerEnd + 16 * n)]);
}

const error = (res, status, code, message) => {
  res.writeHead(status, { 'Content-Type': 'application/json' });
  res.end(JSON.stringify({ code, message }));
};

createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const path = url.pathname;
  if (path === '/healthz') return res.end('ok');
  if (path === '/api/v1/missions' && req.method === 'GET') {
    res.writeHead(200, { 'Content-Type': 'application/json' });
    return res.end(JSON.stringify({ missions: Object.values(missions).reverse() }));
  }
  if (path === '/api/v1/missions' && req.method === 'POST') {
    let body = '';
    req.on('data', (c) => { body += c; });
    return req.on('end', () => {
      let parsed;
      try { parsed = JSON.parse(body); } catch (e) { return error(res, 400, 'INVALID_ARGUMENT', `bad JSON: ${e.message}`); }
      const id = url.searchParams.get('mission_id') || `m${Date.now()}`;
      missions[id] = { name: `missions/${id}`, spec: { ...spec, ...parsed }, state: 'PENDING', create_time: new Date().toISOString() };
      res.writeHead(200, { 'Content-Type': 'application/json' });
      res.end(JSON.stringify(missions[id]));
    });
  }
  const m = path.match(/^\/api\/v1\/missions\/([^/:]+)(.*)$/);
  if (m) {
    const [, id, rest] = m;
    if (!missions[id]) return error(res, 404, 'NOT_FOUND', `mission ${id} not found`);
    if (rest === '') { res.writeHead(200, { 'Content-Type': 'application/json' }); return res.end(JSON.stringify(missions[id])); }
    if (rest === '/cloud.ply' && id === 'done') return res.end(file('cloud.ply'));
    if (rest === '/live_cloud.ply' && id === 'live') return res.end(liveCloud());
    if (rest.startsWith('/artifacts/') && id === 'done') {
      const name = rest.slice(11);
      if (existsSync(join(folder, name))) return res.end(file(name));
    }
    if (rest === '/events' && id === 'live') {
      res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-store' });
      let next = Number(req.headers['last-event-id'] || 0);
      const timer = setInterval(() => {
        for (; next <= liveIndex(); next++) res.write(`id: ${next + 1}\ndata: ${JSON.stringify(metricsEvent(next))}\n\n`);
      }, 200);
      return req.on('close', () => clearInterval(timer));
    }
    return error(res, 404, 'NOT_FOUND', `${rest} not found for ${id}`);
  }
  const target = join(web, path === '/' ? 'index.html' : path);
  if (target.startsWith(web) && existsSync(target) && statSync(target).isFile()) {
    res.writeHead(200, { 'Content-Type': types[extname(target)] || 'application/octet-stream' });
    return res.end(readFileSync(target));
  }
  error(res, 404, 'NOT_FOUND', path);
}).listen(Number(port), '127.0.0.1', () => console.log(`mock on http://127.0.0.1:${port}/`));
